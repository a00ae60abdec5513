#pragma once
// The paper's costs as functions of the loop's parameters, with the horizon
// and the disturbances explicit:
//
//   J_turb = ∫₀ᵀ z(t)² dt        zero command, turbulence and radar noise on   (eq 12)
//   J_step = ∫₀ᵀ (1 − z(t))² dt  unit step, no disturbances                    (eq 13)
//   J(w)   = w J_turb / J_turb,0 + (1 − w) J_step / J_step,0                   (combined)
//
// normalised by their values at the original gains. An unstable loop has no
// cost: the functions return +inf so that no optimiser can step into it.
//
// batch_costs() computes many parameter sets at once, kBatchLanes loops per
// step (ClosedLoopT<BatchScalar>): the same loop, each lane equal bit for bit
// to the one-set functions, for the analyses that need many costs (surfaces,
// gradients).

#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "als/analysis/linear_loop.hpp"
#include "als/loop/closed_loop.hpp"

namespace als {

struct CostSettings {
  double horizon_s{60.0};     //!< T of eqs 12–13 [s]
  std::uint64_t seed{1};      //!< disturbance seed of eq 12 (the same for every evaluation)
  double weight{0.5};         //!< w of the combined cost, in [0, 1]
  double turbulence_norm{1.0};  //!< J_turb,0 [m²·s]
  double step_norm{1.0};        //!< J_step,0 [m²·s]
  void validate() const;
};

//! Any cost of a loop's parameters, minimised by the optimisers.
using CostFunction = std::function<double(const ClosedLoop::Params&)>;

//! +inf when the loop is unstable (a pole on or outside the unit circle).
double turbulence_cost(const ClosedLoop::Params& params, const CostSettings& s);
double step_cost(const ClosedLoop::Params& params, const CostSettings& s);
double combined_cost(const ClosedLoop::Params& params, const CostSettings& s);

enum class CostKind { kTurbulence, kStep, kCombined };
//! "turbulence", "step", "combined"; throws std::invalid_argument naming them.
CostKind parse_cost_kind(std::string_view name);
std::string_view to_string(CostKind kind) noexcept;
//! turbulence_cost, step_cost or combined_cost.
double cost_of(CostKind kind, const ClosedLoop::Params& params, const CostSettings& s);

//! out[i] = cost_of(kind, sets[i], s), equal bit for bit, computed
//! kBatchLanes sets per loop step. The sets may differ only in the ground's
//! gains (ClosedLoopT's lane rule); std::invalid_argument otherwise.
//! known_stable: the caller has found every set stable (is_stable), so the
//! check is not repeated.
std::vector<double> batch_costs(CostKind kind, std::span<const ClosedLoop::Params> sets, const CostSettings& s,
                                bool known_stable = false);

//! Many costs at once: out[i] is the cost of sets[i] (out.size() == sets.size()),
//! +inf for an unstable set, like a CostFunction.
using BatchCostFunction = std::function<void(std::span<const ClosedLoop::Params> sets, std::span<double> out)>;
//! batch_costs(kind, sets, s, known_stable) as a BatchCostFunction.
BatchCostFunction batched(CostKind kind, const CostSettings& s, bool known_stable = false);
//! A one-set cost as a BatchCostFunction, one call per set.
BatchCostFunction batched(CostFunction cost);

//! The parameters an optimiser, a surface or a calibration may vary.
enum class Gain { kK0, kKP, kKI, kKD, kKDD, kAlpha, kBeta, kGamma, kOmegaC };
//! "k0", "kp", "ki", "kd", "kdd", "alpha", "beta", "gamma", "omega_c";
//! throws std::invalid_argument naming the accepted names.
Gain parse_gain(std::string_view name);
std::string_view to_string(Gain g) noexcept;
//! The gain in the pitch axis's ground law, or the lateral one's.
double& gain_ref(ClosedLoop::Params& p, Gain g, LoopAxis axis = LoopAxis::kPitch) noexcept;
double gain_value(const ClosedLoop::Params& p, Gain g, LoopAxis axis = LoopAxis::kPitch) noexcept;
//! Whether the loop (of that axis) with these parameters is stable (probes
//! the linearised loop).
bool is_stable(const ClosedLoop::Params& p, LoopAxis axis = LoopAxis::kPitch);

//! The lateral axis's cost [m²·s]: eq 13's form for a unit step of the
//! course, ∫₀ᵀ (1 − y)² dt, plus the deviation's ∫₀ᵀ y² dt after a 1 m/s
//! crosswind sets in (the blocks as they run: step_response(),
//! crosswind_response()). The second term holds the course against the
//! wind: a law that tracks a step by its derivative kick alone, with no
//! position stiffness (KP → 0 on this double integrator), drifts downwind.
//! +inf when the lateral loop is unstable.
double lateral_cost(const ClosedLoop::Params& p, const CostSettings& s);

}  // namespace als
