#include "als/analysis/constrained_optimum.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include <nlopt.hpp>

#include "als/analysis/step_metrics.hpp"

namespace als {
namespace {

// What one point costs to know (margins, step figures): computed once per x,
// for the objective and the constraints alike.
struct Evaluation {
  double cost;
  LoopFigures figures;
  StepMetrics step;
};

StepMetrics unit_step(const ClosedLoop::Params& p, LoopAxis axis) {
  if (axis == LoopAxis::kLateral) return step_metrics(step_response(p, axis, 1.0, 1201), p.ground.dt_s, 1.0);
  ScenarioParams sp;
  sp.step_height_m = 1.0;
  ClosedLoop loop(make_scenario(Scenario::kStep, p, sp));
  std::vector<double> z;
  loop.run(1201, [&](const ClosedLoop::Sample& s) { z.push_back(s.altitude_m); });
  return step_metrics(z, p.ground.dt_s, 1.0);
}

// A violated constraint, or an unstable loop's objective, as a finite number
// COBYLA can step away from.
constexpr double kPenalty = 1e6;

// No crossing (no margin) or no settling in the record: as far from holding
// as COBYLA can be told.
double finite_or(double v, double otherwise) { return std::isfinite(v) ? v : otherwise; }

}  // namespace

std::vector<std::pair<std::string, double>> constraint_values(const ConstraintSettings& s, const LoopFigures& f,
                                                              const StepMetrics& step) {
  const bool ok = f.stable;
  std::vector<std::pair<std::string, double>> g = {
      {"gain_margin", ok ? s.min_gain_margin_db - finite_or(f.gain_margin_db, -kPenalty) : kPenalty},
      {"phase_margin", ok ? s.min_phase_margin_deg - finite_or(f.phase_margin_deg, -kPenalty) : kPenalty},
      {"overshoot", ok ? step.overshoot_pct - s.max_overshoot_pct : kPenalty}};
  if (s.min_bandwidth_rad_s > 0.0) g.emplace_back("bandwidth", ok ? s.min_bandwidth_rad_s - f.bandwidth_rad_s : kPenalty);
  if (std::isfinite(s.max_settling_s))
    g.emplace_back("settling", ok ? finite_or(step.settling_s, kPenalty) - s.max_settling_s : kPenalty);
  return g;
}

ConstrainedResult constrained_optimum(const ClosedLoop::Params& start, const CostFunction& cost,
                                      const ConstraintSettings& s) {
  const std::size_t n = s.variables.size();
  if (n == 0) throw std::invalid_argument("constrained_optimum: no variables");
  std::vector<double> x0(n), lo = s.lower, hi = s.upper;
  for (std::size_t i = 0; i < n; ++i) x0[i] = gain_value(start, s.variables[i], s.axis);
  if (lo.empty()) for (double v : x0) lo.push_back(0.01 * v);
  if (hi.empty()) for (double v : x0) hi.push_back(100.0 * v);

  auto params_at = [&](const std::vector<double>& x) {
    ClosedLoop::Params p = start;
    for (std::size_t i = 0; i < n; ++i) gain_ref(p, s.variables[i], s.axis) = x[i];
    return p;
  };
  std::map<std::vector<double>, Evaluation> cache;
  int evaluations = 0;
  auto evaluate = [&](const std::vector<double>& x) -> const Evaluation& {
    auto it = cache.find(x);
    if (it != cache.end()) return it->second;
    ++evaluations;
    const auto p = params_at(x);
    Evaluation e{kPenalty, {}, {}};
    e.step.overshoot_pct = kPenalty;
    if (is_stable(p, s.axis)) {
      e.figures = loop_figures(p, 1000, s.axis);
      e.cost = cost(p);
      e.step = unit_step(p, s.axis);
    }
    return cache.emplace(x, e).first->second;
  };

  struct Ctx {
    decltype(evaluate)* eval;
    const ConstraintSettings* s;
    int which;
  };
  auto objective = [](const std::vector<double>& x, std::vector<double>&, void* d) {
    auto* c = static_cast<Ctx*>(d);
    return (*c->eval)(x).cost;
  };
  auto constraint = [](const std::vector<double>& x, std::vector<double>&, void* d) {
    auto* c = static_cast<Ctx*>(d);
    const auto& e = (*c->eval)(x);
    return constraint_values(*c->s, e.figures, e.step)[static_cast<std::size_t>(c->which)].second;
  };

  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(n));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  Ctx obj{&evaluate, &s, -1};
  opt.set_min_objective(objective, &obj);
  std::vector<Ctx> held(constraint_values(s, {}, {}).size());
  for (std::size_t k = 0; k < held.size(); ++k) {
    held[k] = {&evaluate, &s, static_cast<int>(k)};
    opt.add_inequality_constraint(constraint, &held[k], 1e-6);
  }
  opt.set_xtol_rel(s.xtol_rel);
  opt.set_maxeval(s.max_evaluations);
  std::vector<double> initial_step(n);
  for (std::size_t i = 0; i < n; ++i) initial_step[i] = 0.2 * x0[i];
  opt.set_initial_step(initial_step);

  ConstrainedResult r;
  std::vector<double> x = x0;
  double f = 0.0;
  try {
    const auto code = opt.optimize(x, f);
    r.status = code == nlopt::MAXEVAL_REACHED ? "max evaluations" : code == nlopt::XTOL_REACHED ? "xtol reached"
               : code == nlopt::FTOL_REACHED ? "ftol reached" : "success";
  } catch (const std::exception& e) {
    r.status = std::string("nlopt stopped: ") + e.what();
  }
  const auto& e = evaluate(x);
  r.params = params_at(x);
  r.values = x;
  r.cost = e.cost;
  r.figures = e.figures;
  r.overshoot_pct = e.step.overshoot_pct;
  r.step = e.step;
  r.feasible = e.figures.stable;
  for (const auto& [name, g] : constraint_values(s, e.figures, e.step)) r.feasible = r.feasible && g <= 1e-3;
  r.evaluations = evaluations;
  return r;
}

std::vector<ParetoPoint> pareto_front(const ClosedLoop::Params& start, CostSettings cs, const ConstraintSettings& s,
                                      int points, const std::function<void(int, int)>& progress) {
  if (points < 2) throw std::invalid_argument("pareto_front: at least 2 points");
  cs.turbulence_norm = turbulence_cost(start, cs);
  cs.step_norm = step_cost(start, cs);
  std::vector<ParetoPoint> front;
  for (int k = 0; k < points; ++k) {
    cs.weight = static_cast<double>(k) / (points - 1);
    const CostFunction j = [&](const ClosedLoop::Params& p) { return combined_cost(p, cs); };
    // Each weight from the original gains: warm starts from the step optimum
    // (KI in the hundreds) trap COBYLA far from the turbulence optimum.
    auto r = constrained_optimum(start, j, s);
    front.push_back({cs.weight, turbulence_cost(r.params, cs), step_cost(r.params, cs), r});
    if (progress) progress(k + 1, points);
  }
  return front;
}

}  // namespace als
