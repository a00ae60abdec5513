#include "als/analysis/cost_functions.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "als/analysis/costs.hpp"
#include "als/analysis/linear_loop.hpp"
#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::string_view kNames[] = {"k0", "kp", "ki", "kd", "kdd", "alpha", "beta", "gamma", "omega_c"};

std::vector<double> altitude(const ClosedLoop::Params& base, Scenario sc, const CostSettings& s) {
  ScenarioParams sp;
  sp.seed = s.seed;
  sp.step_height_m = 1.0;
  sp.duration_s = s.horizon_s;
  ClosedLoop loop(make_scenario(sc, base, sp));
  const auto n = static_cast<std::uint64_t>(std::llround(s.horizon_s / base.ground.dt_s)) + 1;
  std::vector<double> z;
  z.reserve(n);
  loop.run(n, [&](const ClosedLoop::Sample& x) { z.push_back(x.altitude_m); });
  return z;
}

}  // namespace

void CostSettings::validate() const {
  require_open_closed("horizon_s", horizon_s, 0.0, 1e5);
  require_closed("weight", weight, 0.0, 1.0);
  require_open_closed("turbulence_norm", turbulence_norm, 0.0, 1e300);
  require_open_closed("step_norm", step_norm, 0.0, 1e300);
}

bool is_stable(const ClosedLoop::Params& p) {
  try {
    p.validate();
  } catch (const ParameterError&) {
    return false;  // outside the blocks' ranges: not a loop we can fly
  }
  return linearize(p, LoopCut::kClosed).stable();
}

double turbulence_cost(const ClosedLoop::Params& p, const CostSettings& s) {
  if (!is_stable(p)) return kInf;
  return integral_square_error(altitude(p, Scenario::kTurbulence, s), p.ground.dt_s, 0.0);  // eq 12
}

double step_cost(const ClosedLoop::Params& p, const CostSettings& s) {
  if (!is_stable(p)) return kInf;
  return integral_square_error(altitude(p, Scenario::kStep, s), p.ground.dt_s, 1.0);  // eq 13
}

double combined_cost(const ClosedLoop::Params& p, const CostSettings& s) {
  if (!is_stable(p)) return kInf;
  double j = 0.0;
  if (s.weight > 0.0) j += s.weight * turbulence_cost(p, s) / s.turbulence_norm;
  if (s.weight < 1.0) j += (1.0 - s.weight) * step_cost(p, s) / s.step_norm;
  return j;
}

Gain parse_gain(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kNames); ++i)
    if (name == kNames[i]) return static_cast<Gain>(i);
  std::string list;
  for (auto n : kNames) list += (list.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown parameter '" + std::string(name) + "': expected one of " + list);
}

std::string_view to_string(Gain g) noexcept { return kNames[static_cast<std::size_t>(g)]; }

double& gain_ref(ClosedLoop::Params& p, Gain g) noexcept {
  auto& c = p.ground.controller;
  auto& t = p.ground.tracker;
  switch (g) {
    case Gain::kK0: return c.k0_rad_per_m;
    case Gain::kKP: return c.kp;
    case Gain::kKI: return c.ki_s;
    case Gain::kKD: return c.kd_s;
    case Gain::kKDD: return c.kdd_s2;
    case Gain::kAlpha: return t.alpha;
    case Gain::kBeta: return t.beta;
    case Gain::kGamma: return t.gamma;
    case Gain::kOmegaC: return c.low_pass.corner_rad_s;
  }
  return c.kd_s;
}

double gain_value(const ClosedLoop::Params& p, Gain g) noexcept {
  return gain_ref(const_cast<ClosedLoop::Params&>(p), g);
}

}  // namespace als
