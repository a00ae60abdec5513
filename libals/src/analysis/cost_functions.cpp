#include "als/analysis/cost_functions.hpp"

#include <algorithm>
#include <array>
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
constexpr std::string_view kCostNames[] = {"turbulence", "step", "combined"};

// z(n) of the scenario's loop for each of the lane_count_v<T> sets, one
// vector per set: with T = double the one-set costs, with lanes the batch.
template <class T>
std::vector<std::vector<double>> altitudes(std::span<const ClosedLoop::Params> sets, Scenario sc,
                                           const CostSettings& s) {
  ScenarioParams sp;
  sp.seed = s.seed;
  sp.step_height_m = 1.0;
  sp.duration_s = s.horizon_s;
  constexpr std::size_t kLanes = lane_count_v<T>;
  std::array<ClosedLoop::Params, kLanes> lanes;
  for (std::size_t l = 0; l < kLanes; ++l) lanes[l] = make_scenario(sc, sets[l], sp);
  ClosedLoopT<T> loop(lanes);
  const auto n = static_cast<std::uint64_t>(std::llround(s.horizon_s / sets[0].ground.dt_s)) + 1;
  std::vector<std::vector<double>> z(kLanes);
  for (auto& v : z) v.reserve(n);
  loop.run(n, [&](const auto& x) {
    for (std::size_t l = 0; l < kLanes; ++l) z[l].push_back(lane(x.altitude_m, l));
  });
  return z;
}

// eqs 12 and 13 on the altitudes of lane_count_v<T> sets, all stable.
template <class T>
void turbulence_and_step(std::span<const ClosedLoop::Params> sets, const CostSettings& s, bool turbulence, bool step,
                         std::span<double> j_turb, std::span<double> j_step) {
  if (turbulence) {
    const auto z = altitudes<T>(sets, Scenario::kTurbulence, s);
    for (std::size_t l = 0; l < z.size(); ++l)
      j_turb[l] = integral_square_error(z[l], sets[l].ground.dt_s, 0.0);  // eq 12
  }
  if (step) {
    const auto z = altitudes<T>(sets, Scenario::kStep, s);
    for (std::size_t l = 0; l < z.size(); ++l)
      j_step[l] = integral_square_error(z[l], sets[l].ground.dt_s, 1.0);  // eq 13
  }
}

double combine(double j_turb, double j_step, const CostSettings& s) {
  double j = 0.0;
  if (s.weight > 0.0) j += s.weight * j_turb / s.turbulence_norm;
  if (s.weight < 1.0) j += (1.0 - s.weight) * j_step / s.step_norm;
  return j;
}

bool wants_turbulence(CostKind k, const CostSettings& s) {
  return k == CostKind::kTurbulence || (k == CostKind::kCombined && s.weight > 0.0);
}
bool wants_step(CostKind k, const CostSettings& s) {
  return k == CostKind::kStep || (k == CostKind::kCombined && s.weight < 1.0);
}

double pick(CostKind k, double j_turb, double j_step, const CostSettings& s) {
  switch (k) {
    case CostKind::kTurbulence: return j_turb;
    case CostKind::kStep: return j_step;
    case CostKind::kCombined: return combine(j_turb, j_step, s);
  }
  return kInf;
}

}  // namespace

void CostSettings::validate() const {
  require_open_closed("horizon_s", horizon_s, 0.0, 1e5);
  require_closed("weight", weight, 0.0, 1.0);
  require_open_closed("turbulence_norm", turbulence_norm, 0.0, 1e300);
  require_open_closed("step_norm", step_norm, 0.0, 1e300);
}

bool is_stable(const ClosedLoop::Params& p, LoopAxis axis) {
  try {
    p.validate();
  } catch (const ParameterError&) {
    return false;  // outside the blocks' ranges: not a loop we can fly
  }
  return linearize(p, LoopCut::kClosed, axis).stable();
}

double lateral_cost(const ClosedLoop::Params& p, const CostSettings& s) {
  if (!is_stable(p, LoopAxis::kLateral)) return kInf;
  const auto n = static_cast<std::size_t>(std::llround(s.horizon_s / p.ground.dt_s)) + 1;
  return integral_square_error(step_response(p, LoopAxis::kLateral, 1.0, n), p.ground.dt_s, 1.0) +
         integral_square_error(crosswind_response(p, 1.0, n), p.ground.dt_s, 0.0);
}

double cost_of(CostKind kind, const ClosedLoop::Params& p, const CostSettings& s) {
  if (!is_stable(p)) return kInf;
  double j_turb = 0.0, j_step = 0.0;
  turbulence_and_step<double>(std::span(&p, 1), s, wants_turbulence(kind, s), wants_step(kind, s),
                              std::span(&j_turb, 1), std::span(&j_step, 1));
  return pick(kind, j_turb, j_step, s);
}

double turbulence_cost(const ClosedLoop::Params& p, const CostSettings& s) {
  return cost_of(CostKind::kTurbulence, p, s);
}

double step_cost(const ClosedLoop::Params& p, const CostSettings& s) { return cost_of(CostKind::kStep, p, s); }

double combined_cost(const ClosedLoop::Params& p, const CostSettings& s) {
  return cost_of(CostKind::kCombined, p, s);
}

std::vector<double> batch_costs(CostKind kind, std::span<const ClosedLoop::Params> sets, const CostSettings& s,
                                bool known_stable) {
  std::vector<double> out(sets.size(), kInf);
  // The stable sets, kBatchLanes to a loop; the last group is padded with
  // copies of its first set, whose lanes are thrown away.
  std::vector<std::size_t> stable;
  for (std::size_t i = 0; i < sets.size(); ++i)
    if (known_stable || is_stable(sets[i])) stable.push_back(i);
  const bool turb = wants_turbulence(kind, s), step = wants_step(kind, s);
  // Eight lanes cost about 2.2 scalar loops (als_surface_bench: 525 vs 1889 ms
  // for 6536 points): a group of one or two flies as scalar loops. So does
  // every set with an airframe (the lanes fly eq 1's plant only).
  constexpr std::size_t kSmallestBatch = 3;
  const bool scalar_only = !sets.empty() && !sets[0].airframe.paper();
  for (std::size_t g = 0; g < stable.size(); g += kBatchLanes) {
    if (scalar_only || stable.size() - g < kSmallestBatch) {
      for (std::size_t k = g; k < stable.size(); ++k) {
        double j_turb = 0.0, j_step = 0.0;
        turbulence_and_step<double>(std::span(&sets[stable[k]], 1), s, turb, step, std::span(&j_turb, 1),
                                    std::span(&j_step, 1));
        out[stable[k]] = pick(kind, j_turb, j_step, s);
      }
      break;
    }
    std::array<ClosedLoop::Params, kBatchLanes> lanes;
    for (std::size_t l = 0; l < kBatchLanes; ++l)
      lanes[l] = sets[stable[g + l < stable.size() ? g + l : g]];
    std::array<double, kBatchLanes> j_turb{}, j_step{};
    turbulence_and_step<BatchScalar>(lanes, s, turb, step, j_turb, j_step);
    for (std::size_t l = 0; l < kBatchLanes && g + l < stable.size(); ++l)
      out[stable[g + l]] = pick(kind, j_turb[l], j_step[l], s);
  }
  return out;
}

BatchCostFunction batched(CostKind kind, const CostSettings& s, bool known_stable) {
  return [kind, s, known_stable](std::span<const ClosedLoop::Params> sets, std::span<double> out) {
    const auto j = batch_costs(kind, sets, s, known_stable);
    std::copy(j.begin(), j.end(), out.begin());
  };
}

BatchCostFunction batched(CostFunction cost) {
  return [cost = std::move(cost)](std::span<const ClosedLoop::Params> sets, std::span<double> out) {
    for (std::size_t i = 0; i < sets.size(); ++i) out[i] = cost(sets[i]);
  };
}

CostKind parse_cost_kind(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kCostNames); ++i)
    if (name == kCostNames[i]) return static_cast<CostKind>(i);
  throw std::invalid_argument("unknown cost '" + std::string(name) + "': expected one of turbulence, step, combined");
}

std::string_view to_string(CostKind kind) noexcept { return kCostNames[static_cast<std::size_t>(kind)]; }

Gain parse_gain(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kNames); ++i)
    if (name == kNames[i]) return static_cast<Gain>(i);
  std::string list;
  for (auto n : kNames) list += (list.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown parameter '" + std::string(name) + "': expected one of " + list);
}

std::string_view to_string(Gain g) noexcept { return kNames[static_cast<std::size_t>(g)]; }

double& gain_ref(ClosedLoop::Params& p, Gain g, LoopAxis axis) noexcept {
  auto& ground = axis == LoopAxis::kPitch ? p.ground : p.lateral_ground;
  auto& c = ground.controller;
  auto& t = ground.tracker;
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

double gain_value(const ClosedLoop::Params& p, Gain g, LoopAxis axis) noexcept {
  return gain_ref(const_cast<ClosedLoop::Params&>(p), g, axis);
}

}  // namespace als
