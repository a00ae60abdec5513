#include "als/airframe/longitudinal_airframe.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "als/blocks/parameter_error.hpp"

namespace als {

void LongitudinalAirframeParams::validate() const {
  const auto& f = flight;
  require_open_closed("flight.airspeed_m_s", f.airspeed_m_s, 0.0, 1000.0);
  require_open_closed("flight.density_kg_m3", f.density_kg_m3, 0.0, 2.0);
  require_open_closed("flight.mass_kg", f.mass_kg, 0.0, 1e7);
  require_open_closed("flight.pitch_inertia_kg_m2", f.pitch_inertia_kg_m2, 0.0, 1e10);
  require_open_closed("flight.wing_area_m2", f.wing_area_m2, 0.0, 1e4);
  require_open_closed("flight.chord_m", f.chord_m, 0.0, 100.0);
  require_open("flight.flight_path_rad", f.flight_path_rad, -30.0 * kDegree_rad, 30.0 * kDegree_rad);
  require_closed("flight.thrust_arm_m", f.thrust_arm_m, -50.0, 50.0);
  const auto& d = derivatives;
  require_finite("derivatives.cl", d.cl);
  require_finite("derivatives.cd", d.cd);
  require_finite("derivatives.cl_u", d.cl_u);
  require_finite("derivatives.cd_u", d.cd_u);
  require_finite("derivatives.cm_u", d.cm_u);
  require_finite("derivatives.cl_alpha", d.cl_alpha);
  require_finite("derivatives.cd_alpha", d.cd_alpha);
  require_finite("derivatives.cm_alpha", d.cm_alpha);
  require_finite("derivatives.cl_alpha_dot", d.cl_alpha_dot);
  require_finite("derivatives.cm_alpha_dot", d.cm_alpha_dot);
  require_finite("derivatives.cl_q", d.cl_q);
  require_finite("derivatives.cm_q", d.cm_q);
  require_finite("derivatives.cl_elevator", d.cl_elevator);
  require_finite("derivatives.cm_elevator", d.cm_elevator);
}

LongitudinalDimensional dimensional_derivatives(const LongitudinalAirframeParams& p) {
  p.validate();
  const auto& f = p.flight;
  const auto& c = p.derivatives;
  const double U = f.airspeed_m_s, m = f.mass_kg, Iy = f.pitch_inertia_kg_m2, cbar = f.chord_m;
  const double qS = 0.5 * f.density_kg_m3 * U * U * f.wing_area_m2;
  LongitudinalDimensional d{};
  d.xu = -(c.cd_u + 2.0 * c.cd) * qS / (m * U);
  d.xw = (c.cl - c.cd_alpha) * qS / (m * U);
  d.zu = -(c.cl_u + 2.0 * c.cl) * qS / (m * U);
  d.zw = -(c.cl_alpha + c.cd) * qS / (m * U);
  d.zw_dot = -c.cl_alpha_dot * cbar * qS / (2.0 * m * U * U);
  d.zq = -c.cl_q * cbar * qS / (2.0 * m * U);
  d.mu = c.cm_u * qS * cbar / (Iy * U);
  d.mw = c.cm_alpha * qS * cbar / (Iy * U);
  d.mw_dot = c.cm_alpha_dot * cbar * qS * cbar / (2.0 * Iy * U * U);
  d.mq = c.cm_q * cbar * qS * cbar / (2.0 * Iy * U);
  d.z_elevator = -c.cl_elevator * qS / m;
  d.m_elevator = c.cm_elevator * qS * cbar / Iy;
  d.x_thrust = 1.0 / m;
  d.m_thrust = f.thrust_arm_m / Iy;
  return d;
}

StateSpace longitudinal_model(const LongitudinalAirframeParams& p) {
  const auto d = dimensional_derivatives(p);
  const double U = p.flight.airspeed_m_s, g = kStandardGravity_m_s2;
  const double c0 = std::cos(p.flight.flight_path_rad), s0 = std::sin(p.flight.flight_path_rad);
  enum { u, w, q, th, h };
  enum { de, dt };
  // E ẋ = F x + G v: the ẇ terms (Zẇ, Mẇ) on the left, solved out below.
  Eigen::Matrix<double, 5, 5> E = Eigen::Matrix<double, 5, 5>::Identity(), F = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 2> G = Eigen::Matrix<double, 5, 2>::Zero();
  F(u, u) = d.xu, F(u, w) = d.xw, F(u, th) = -g * c0, G(u, dt) = d.x_thrust;
  E(w, w) = 1.0 - d.zw_dot;
  F(w, u) = d.zu, F(w, w) = d.zw, F(w, q) = U + d.zq, F(w, th) = -g * s0, G(w, de) = d.z_elevator;
  E(q, w) = -d.mw_dot;
  F(q, u) = d.mu, F(q, w) = d.mw, F(q, q) = d.mq, G(q, de) = d.m_elevator, G(q, dt) = d.m_thrust;
  F(th, q) = 1.0;
  F(h, u) = s0, F(h, w) = -c0, F(h, th) = U * c0;
  const auto lu = E.partialPivLu();
  StateSpace ss;
  ss.a = lu.solve(F);
  ss.b = lu.solve(G);
  ss.states = {"u_m_s", "w_m_s", "q_rad_s", "theta_rad", "h_m"};
  ss.inputs = {"elevator_rad", "thrust_n"};
  ss.outputs = {"u_m_s", "w_m_s", "q_rad_s", "theta_rad", "h_m", "alpha_rad", "gamma_rad", "hdot_m_s"};
  ss.c = Eigen::MatrixXd::Zero(8, 5);
  ss.c.topLeftCorner(5, 5).setIdentity();
  ss.c(5, w) = 1.0 / U;                 // α = w / U
  ss.c(6, th) = 1.0, ss.c(6, w) = -1.0 / U;  // γ = θ − α
  ss.c.row(7) = ss.a.row(h);            // ḣ
  ss.d = Eigen::MatrixXd::Zero(8, 2);
  ss.d.row(7) = ss.b.row(h);
  ss.validate();
  return ss;
}

}  // namespace als
