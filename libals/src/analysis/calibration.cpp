#include "als/analysis/calibration.hpp"

#include <cmath>
#include <stdexcept>

#include <nlopt.hpp>

#include "als/analysis/frequency_response.hpp"
#include "als/analysis/step_metrics.hpp"

namespace als {
namespace {

// A figure that does not exist (an unstable loop) as a finite misfit the
// least-squares search can step away from.
constexpr double kMissingFigurePenalty = 1e6;

// Every figure of one loop, NaN where it does not exist.
std::vector<double> figures_of(const ClosedLoop::Params& p, const std::vector<std::size_t>& wanted) {
  std::vector<double> out(wanted.size(), std::nan(""));
  if (!is_stable(p)) return out;
  const auto f = loop_figures(p, 1000);
  ScenarioParams sp;
  sp.step_height_m = 1.0;
  ClosedLoop loop(make_scenario(Scenario::kStep, p, sp));
  std::vector<double> z;
  loop.run(1201, [&](const ClosedLoop::Sample& s) { z.push_back(s.altitude_m); });
  const auto m = step_metrics(z, p.ground.dt_s, 1.0);
  const double all[] = {f.gain_margin_db,    f.phase_margin_deg,    f.gain_crossover_rad_s, f.phase_crossover_rad_s,
                        f.cl_gain_margin_db, f.cl_phase_margin_deg, f.bandwidth_rad_s,      f.peak_db,
                        f.peak_rad_s,        m.overshoot_pct,       m.rise_10_90_s,         m.settling_s};
  for (std::size_t i = 0; i < wanted.size(); ++i) out[i] = all[wanted[i]];
  return out;
}

}  // namespace

const std::vector<std::string>& calibration_figures() {
  static const std::vector<std::string> names = {
      "gain_margin_db",    "phase_margin_deg",    "gain_crossover_rad_s", "phase_crossover_rad_s",
      "cl_gain_margin_db", "cl_phase_margin_deg", "bandwidth_rad_s",      "peak_db",
      "peak_rad_s",        "overshoot_pct",       "rise_10_90_s",         "settling_s"};
  return names;
}

CalibrationResult calibrate(const ClosedLoop::Params& start, const std::vector<Gain>& variables,
                            const std::vector<CalibrationTarget>& targets, int max_evaluations,
                            const std::function<void(int, double)>& progress) {
  if (targets.empty()) throw std::invalid_argument("calibrate: no targets");
  if (variables.empty()) throw std::invalid_argument("calibrate: no variables");
  const auto& names = calibration_figures();
  std::vector<std::size_t> wanted;
  for (const auto& t : targets) {
    std::size_t k = 0;
    while (k < names.size() && names[k] != t.figure) ++k;
    if (k == names.size()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("calibrate: unknown figure '" + t.figure + "': expected one of " + list);
    }
    wanted.push_back(k);
  }
  const std::size_t n = variables.size();
  std::vector<double> x(n), lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = gain_value(start, variables[i]);
    lo[i] = 0.01 * x[i];
    hi[i] = 100.0 * x[i];
  }
  auto params_at = [&](const std::vector<double>& v) {
    ClosedLoop::Params p = start;
    for (std::size_t i = 0; i < n; ++i) gain_ref(p, variables[i]) = v[i];
    return p;
  };
  struct Ctx {
    const decltype(params_at)* at;
    const std::vector<std::size_t>* wanted;
    const std::vector<CalibrationTarget>* targets;
    const std::function<void(int, double)>* progress;
    int evaluations;
    double best;
  } ctx{&params_at, &wanted, &targets, &progress, 0, kMissingFigurePenalty};
  auto objective = [](const std::vector<double>& v, std::vector<double>&, void* d) {
    auto* c = static_cast<Ctx*>(d);
    ++c->evaluations;
    const auto got = figures_of((*c->at)(v), *c->wanted);
    double sum = 0.0;
    for (std::size_t k = 0; k < got.size(); ++k) {
      if (!std::isfinite(got[k])) {  // unstable, or the figure does not exist here
        sum = kMissingFigurePenalty;
        break;
      }
      const double t = (*c->targets)[k].value;
      const double r = (got[k] - t) / (t != 0.0 ? std::abs(t) : 1.0);
      sum += r * r;
    }
    c->best = std::min(c->best, sum);
    if (c->progress != nullptr && *c->progress) (*c->progress)(c->evaluations, c->best);
    return sum;
  };
  nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, static_cast<unsigned>(n));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(objective, &ctx);
  opt.set_xtol_rel(1e-5);
  opt.set_ftol_abs(1e-12);
  opt.set_maxeval(max_evaluations);
  CalibrationResult r;
  double f = 0.0;
  try {
    const auto code = opt.optimize(x, f);
    r.status = code == nlopt::MAXEVAL_REACHED ? "max evaluations" : "converged";
  } catch (const std::exception& e) {
    r.status = std::string("nlopt stopped: ") + e.what();
  }
  r.params = params_at(x);
  r.values = x;
  r.achieved = figures_of(r.params, wanted);
  for (std::size_t k = 0; k < targets.size(); ++k) r.residuals.push_back(r.achieved[k] - targets[k].value);
  std::vector<double> unused;
  ctx.progress = nullptr;
  r.objective = objective(x, unused, &ctx);
  r.evaluations = ctx.evaluations;
  return r;
}

}  // namespace als
