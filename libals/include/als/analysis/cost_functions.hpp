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

#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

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

//! The parameters an optimiser, a surface or a calibration may vary.
enum class Gain { kK0, kKP, kKI, kKD, kKDD, kAlpha, kBeta, kGamma, kOmegaC };
//! "k0", "kp", "ki", "kd", "kdd", "alpha", "beta", "gamma", "omega_c";
//! throws std::invalid_argument naming the accepted names.
Gain parse_gain(std::string_view name);
std::string_view to_string(Gain g) noexcept;
double& gain_ref(ClosedLoop::Params& p, Gain g) noexcept;
double gain_value(const ClosedLoop::Params& p, Gain g) noexcept;
//! Whether the loop with these parameters is stable (probes the linearised loop).
bool is_stable(const ClosedLoop::Params& p);

}  // namespace als
