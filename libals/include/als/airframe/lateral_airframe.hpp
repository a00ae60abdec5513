#pragma once
// A rigid airframe's lateral-directional small-perturbation motion about a
// trimmed straight flight, built from its nondimensional stability
// derivatives (stability axes; Etkin & Reid, Dynamics of Flight, §4.9 and
// Table 4.5; Nelson, Flight Stability and Automatic Control, Table 5.1):
//
//   q̄ = ½ ρ U²
//   Yv = Cyβ q̄S / (m U)          Yp = Cyp q̄Sb / (2 m U)      Yr = Cyr q̄Sb / (2 m U)
//   Lv = Clβ q̄Sb / (Ix U)        Lp = Clp q̄Sb² / (2 Ix U)    Lr = Clr q̄Sb² / (2 Ix U)
//   Nv = Cnβ q̄Sb / (Iz U)        Np = Cnp q̄Sb² / (2 Iz U)    Nr = Cnr q̄Sb² / (2 Iz U)
//   Yδ = Cyδ q̄S / m              Lδ = Clδ q̄Sb / Ix            Nδ = Cnδ q̄Sb / Iz
//
// Ix, Iz, Izx the stability-axis inertias: the body-axis ones turned by the
// trim's angle of attack ε (Etkin & Reid eq 4.9,10):
//
//   Ix = Ixb cos²ε + Izb sin²ε − Izxb sin 2ε
//   Iz = Ixb sin²ε + Izb cos²ε + Izxb sin 2ε
//   Izx = ½ (Ixb − Izb) sin 2ε + Izxb cos 2ε
//
// The equations of motion, θ0 the trim flight path in stability axes, v the
// inertial side velocity and va = v − vg the air-relative one (vg: the air
// mass's velocity along y, to the right; the aerodynamic terms see va, the
// kinematics v):
//
//   v̇ = Yv va + Yp p + (Yr − U) r + g cos θ0 φ + Yδa δa + Yδr δr
//   Ix ṗ − Izx ṙ = Ix (Lv va + Lp p + Lr r + Lδa δa + Lδr δr)
//   Iz ṙ − Izx ṗ = Iz (Nv va + Np p + Nr r + Nδa δa + Nδr δr)
//   φ̇ = p + tan θ0 r
//   ψ̇ = r / cos θ0
//   ẏ = v + U cos θ0 ψ        (y: right of the approach course; ψ: heading
//                             right of the course)
//
// states x = [v, p, r, φ, ψ, y], inputs [δa, δr]; outputs the states and
// β = va / U and the track angle χ = ẏ / (U cos θ0). δa positive: right
// aileron up, rolling right (Clδa > 0); δr positive: trailing edge left,
// yawing left (Cnδr < 0). Units SI; the coefficients per radian, the rate
// derivatives per nondimensional rate (p b / 2U, r b / 2U).

#include <vector>

#include "als/airframe/longitudinal_airframe.hpp"
#include "als/airframe/state_space.hpp"

namespace als {

//! Nondimensional lateral-directional derivatives, stability axes [1/rad;
//! per nondimensional rate for the p and r ones]. Defaults: the 747 in power
//! approach (airframe_data.hpp).
struct LateralDerivatives {
  double cy_beta{-1.08};     //!< Cyβ
  double cy_p{0.0};          //!< Cyp
  double cy_r{0.0};          //!< Cyr
  double cy_aileron{0.0};    //!< Cyδa
  double cy_rudder{0.179};   //!< Cyδr
  double cl_beta{-0.281};    //!< Clβ, the dihedral effect
  double cl_p{-0.502};       //!< Clp, roll damping
  double cl_r{0.195};        //!< Clr
  double cl_aileron{0.053};  //!< Clδa
  double cl_rudder{0.0};     //!< Clδr
  double cn_beta{0.184};     //!< Cnβ, the weathercock stability
  double cn_p{-0.222};       //!< Cnp
  double cn_r{-0.36};        //!< Cnr, yaw damping
  double cn_aileron{0.0083}; //!< Cnδa
  double cn_rudder{-0.113};  //!< Cnδr
  bool operator==(const LateralDerivatives&) const = default;
};

struct LateralAirframeParams {
  //! U, ρ, m, S, θ0 (its chord, pitch inertia and thrust arm unused).
  FlightCondition flight{};
  double span_m{196.0 * kFoot_m};  //!< b [m]
  //! Body-axis inertias [kg m²] and the angle from the body x axis to the
  //! stability x axis (the trim's angle of attack) [rad].
  double roll_inertia_body_kg_m2{13.7e6 * kSlug_kg * kFoot_m * kFoot_m};     //!< Ixb
  double yaw_inertia_body_kg_m2{43.1e6 * kSlug_kg * kFoot_m * kFoot_m};      //!< Izb
  double product_inertia_body_kg_m2{0.83e6 * kSlug_kg * kFoot_m * kFoot_m};  //!< Izxb = ∫ z x dm
  double body_alpha_rad{8.5 * kDegree_rad};                                  //!< ε
  LateralDerivatives derivatives{};
  //! Throws ParameterError naming the field unless the flight condition is
  //! physical (U, ρ, m, S, b, Ixb, Izb > 0; |θ0| < 30°; |ε| < 30°; Ix Iz >
  //! Izx²) and every derivative finite.
  void validate() const;
  bool operator==(const LateralAirframeParams&) const = default;
};

//! The dimensional derivatives of the header (SI) and the stability-axis
//! inertias.
struct LateralDimensional {
  double yv, yp, yr, y_aileron, y_rudder;
  double lv, lp, lr, l_aileron, l_rudder;
  double nv, np, nr, n_aileron, n_rudder;
  double ix, iz, izx;  //!< [kg m²]
};
LateralDimensional dimensional_derivatives(const LateralAirframeParams& p);

//! The state space of the header: states v_m_s, p_rad_s, r_rad_s, phi_rad,
//! psi_rad, y_m; inputs aileron_rad, rudder_rad, gust_v_m_s; outputs the
//! states, beta_rad, track_rad, ydot_m_s. Validates p.
StateSpace lateral_model(const LateralAirframeParams& p);

//! The lateral-directional modes of an airframe whose states begin v, p, r,
//! φ: "roll" (the fast real root), "dutch-roll" (the complex pair) and
//! "spiral" (the slow real root; ζ is −1 when it diverges). Throws
//! std::invalid_argument if the four roots are not one pair and two reals
//! (a "lateral phugoid").
std::vector<Mode> lateral_modes(const StateSpace& airframe);

}  // namespace als
