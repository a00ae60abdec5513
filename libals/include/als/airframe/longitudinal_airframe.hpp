#pragma once
// A rigid airframe's longitudinal small-perturbation motion about a trimmed
// straight flight, built from its nondimensional stability derivatives
// (stability axes; Etkin & Reid, Dynamics of Flight, §4.9; Nelson, Flight
// Stability and Automatic Control, Table 3.5 for the dimensional forms):
//
//   q̄ = ½ ρ U²
//   Xu = −(CDu + 2 CD) q̄S / (m U)     Xw = (CL − CDα) q̄S / (m U)
//   Zu = −(CLu + 2 CL) q̄S / (m U)     Zw = −(CLα + CD) q̄S / (m U)
//   Zẇ = −CLα̇ c̄ q̄S / (2 m U²)        Zq = −CLq c̄ q̄S / (2 m U)
//   Mu = Cmu q̄Sc̄ / (Iy U)             Mw = Cmα q̄Sc̄ / (Iy U)
//   Mẇ = Cmα̇ c̄ q̄Sc̄ / (2 Iy U²)       Mq = Cmq c̄ q̄Sc̄ / (2 Iy U)
//   Zδe = −CLδe q̄S / m                 Mδe = Cmδe q̄Sc̄ / Iy
//   Xδt = 1 / m                        Mδt = z_T / Iy   (thrust perturbation δT [N])
//
// (a jet's thrust taken independent of speed: its CTxu = −2 CTx1 cancels
// from Xu). The equations of motion, θ0 the trim flight path in stability
// axes:
//
//   u̇ = Xu u + Xw w − g cos θ0 θ + Xδt δT
//   (1 − Zẇ) ẇ = Zu u + Zw w + (U + Zq) q − g sin θ0 θ + Zδe δe
//   q̇ = Mu u + Mw w + Mẇ ẇ + Mq q + Mδe δe + Mδt δT
//   θ̇ = q
//   ḣ = u sin θ0 − w cos θ0 + U cos θ0 θ       (h up; ḣ = U (θ − α) level)
//
// states x = [u, w, q, θ, h], inputs [δe, δT]; outputs the states and
// α = w / U, γ = θ − α, ḣ. δe positive trailing edge down (nose down: Cmδe
// < 0). Units SI; the coefficients per radian, the rate derivatives per
// nondimensional rate (q c̄ / 2U, α̇ c̄ / 2U).

#include <string>

#include "als/airframe/state_space.hpp"
#include "als/units.hpp"

namespace als {

//! The trimmed flight the derivatives belong to (SI). The defaults: the 747
//! in power approach (airframe_data.hpp, boeing747_approach()).
struct FlightCondition {
  double airspeed_m_s{221.0 * kFoot_m};                                      //!< U, true airspeed [m/s]
  double density_kg_m3{0.002389 * kSlug_kg / (kFoot_m * kFoot_m * kFoot_m)};  //!< ρ [kg/m³]
  double mass_kg{564'000.0 * kPoundMass_kg};                                 //!< m [kg]
  double pitch_inertia_kg_m2{30.5e6 * kSlug_kg * kFoot_m * kFoot_m};         //!< Iy, stability axes [kg m²]
  double wing_area_m2{5500.0 * kFoot_m * kFoot_m};                           //!< S [m²]
  double chord_m{27.3 * kFoot_m};                                            //!< c̄, mean aerodynamic chord [m]
  double flight_path_rad{0.0};  //!< θ0, the trim's flight path (stability axes) [rad], |θ0| < 30°
  double thrust_arm_m{0.0};     //!< z_T, the thrust line's distance below the c.g. [m]
  bool operator==(const FlightCondition&) const = default;
};

//! Nondimensional longitudinal derivatives, stability axes [1/rad; per
//! nondimensional rate for the q and α̇ ones].
struct LongitudinalDerivatives {
  double cl{1.76};            //!< CL, trim lift coefficient
  double cd{0.263};           //!< CD, trim drag coefficient
  double cl_u{-0.22};         //!< CLu = U ∂CL/∂u
  double cd_u{0.0};           //!< CDu = U ∂CD/∂u
  double cm_u{0.071};         //!< Cmu = U ∂Cm/∂u
  double cl_alpha{5.67};      //!< CLα
  double cd_alpha{0.0};       //!< CDα
  double cm_alpha{-1.45};     //!< Cmα
  double cl_alpha_dot{6.7};   //!< CLα̇
  double cm_alpha_dot{-3.3};  //!< Cmα̇
  double cl_q{5.65};          //!< CLq
  double cm_q{-21.4};         //!< Cmq
  double cl_elevator{0.36};   //!< CLδe
  double cm_elevator{-1.40};  //!< Cmδe
  bool operator==(const LongitudinalDerivatives&) const = default;
};

struct LongitudinalAirframeParams {
  FlightCondition flight{};
  LongitudinalDerivatives derivatives{};
  //! Throws ParameterError naming the field unless the flight condition is
  //! physical (U, ρ, m, Iy, S, c̄ > 0; |θ0| < 30°) and every derivative finite.
  void validate() const;
  bool operator==(const LongitudinalAirframeParams&) const = default;
};

//! The dimensional derivatives of the header (SI: Xu [1/s], Zẇ [-], Mw
//! [1/(m s)], Zδe [m/(s² rad)], Xδt [1/kg], ...).
struct LongitudinalDimensional {
  double xu, xw, zu, zw, zw_dot, zq, mu, mw, mw_dot, mq, z_elevator, m_elevator, x_thrust, m_thrust;
};
LongitudinalDimensional dimensional_derivatives(const LongitudinalAirframeParams& p);

//! The state space of the header: states u_m_s, w_m_s, q_rad_s, theta_rad,
//! h_m; inputs elevator_rad, thrust_n; outputs the states, alpha_rad,
//! gamma_rad, hdot_m_s. Validates p.
StateSpace longitudinal_model(const LongitudinalAirframeParams& p);

}  // namespace als
