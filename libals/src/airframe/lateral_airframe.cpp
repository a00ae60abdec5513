#include "als/airframe/lateral_airframe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

struct Inertias {
  double ix, iz, izx;
};

// Etkin & Reid eq 4.9,10: the body-axis inertias in axes turned by ε about y.
Inertias stability_inertias(const LateralAirframeParams& p) {
  const double e = p.body_alpha_rad;
  const double c2 = std::cos(e) * std::cos(e), s2 = std::sin(e) * std::sin(e), s2e = std::sin(2.0 * e);
  const double ixb = p.roll_inertia_body_kg_m2, izb = p.yaw_inertia_body_kg_m2, izxb = p.product_inertia_body_kg_m2;
  return {ixb * c2 + izb * s2 - izxb * s2e, ixb * s2 + izb * c2 + izxb * s2e,
          0.5 * (ixb - izb) * s2e + izxb * std::cos(2.0 * e)};
}

}  // namespace

void LateralAirframeParams::validate() const {
  const auto& f = flight;
  require_open_closed("flight.airspeed_m_s", f.airspeed_m_s, 0.0, 1000.0);
  require_open_closed("flight.density_kg_m3", f.density_kg_m3, 0.0, 2.0);
  require_open_closed("flight.mass_kg", f.mass_kg, 0.0, 1e7);
  require_open_closed("flight.wing_area_m2", f.wing_area_m2, 0.0, 1e4);
  require_open("flight.flight_path_rad", f.flight_path_rad, -30.0 * kDegree_rad, 30.0 * kDegree_rad);
  require_open_closed("span_m", span_m, 0.0, 200.0);
  require_open_closed("roll_inertia_body_kg_m2", roll_inertia_body_kg_m2, 0.0, 1e10);
  require_open_closed("yaw_inertia_body_kg_m2", yaw_inertia_body_kg_m2, 0.0, 1e10);
  require_finite("product_inertia_body_kg_m2", product_inertia_body_kg_m2);
  require_open("body_alpha_rad", body_alpha_rad, -30.0 * kDegree_rad, 30.0 * kDegree_rad);
  const auto in = stability_inertias(*this);
  if (!(in.ix > 0.0 && in.iz > 0.0 && in.ix * in.iz > in.izx * in.izx))
    throw ParameterError("product_inertia_body_kg_m2", product_inertia_body_kg_m2,
                         "|Izx| below √(Ix Iz) (a physical inertia tensor)");
  const auto& d = derivatives;
  require_finite("derivatives.cy_beta", d.cy_beta);
  require_finite("derivatives.cy_p", d.cy_p);
  require_finite("derivatives.cy_r", d.cy_r);
  require_finite("derivatives.cy_aileron", d.cy_aileron);
  require_finite("derivatives.cy_rudder", d.cy_rudder);
  require_finite("derivatives.cl_beta", d.cl_beta);
  require_finite("derivatives.cl_p", d.cl_p);
  require_finite("derivatives.cl_r", d.cl_r);
  require_finite("derivatives.cl_aileron", d.cl_aileron);
  require_finite("derivatives.cl_rudder", d.cl_rudder);
  require_finite("derivatives.cn_beta", d.cn_beta);
  require_finite("derivatives.cn_p", d.cn_p);
  require_finite("derivatives.cn_r", d.cn_r);
  require_finite("derivatives.cn_aileron", d.cn_aileron);
  require_finite("derivatives.cn_rudder", d.cn_rudder);
}

LateralDimensional dimensional_derivatives(const LateralAirframeParams& p) {
  p.validate();
  const auto& f = p.flight;
  const auto& c = p.derivatives;
  const auto in = stability_inertias(p);
  const double U = f.airspeed_m_s, m = f.mass_kg, b = p.span_m;
  const double qS = 0.5 * f.density_kg_m3 * U * U * f.wing_area_m2;
  LateralDimensional d{};
  d.yv = c.cy_beta * qS / (m * U);
  d.yp = c.cy_p * qS * b / (2.0 * m * U);
  d.yr = c.cy_r * qS * b / (2.0 * m * U);
  d.y_aileron = c.cy_aileron * qS / m;
  d.y_rudder = c.cy_rudder * qS / m;
  d.lv = c.cl_beta * qS * b / (in.ix * U);
  d.lp = c.cl_p * qS * b * b / (2.0 * in.ix * U);
  d.lr = c.cl_r * qS * b * b / (2.0 * in.ix * U);
  d.l_aileron = c.cl_aileron * qS * b / in.ix;
  d.l_rudder = c.cl_rudder * qS * b / in.ix;
  d.nv = c.cn_beta * qS * b / (in.iz * U);
  d.np = c.cn_p * qS * b * b / (2.0 * in.iz * U);
  d.nr = c.cn_r * qS * b * b / (2.0 * in.iz * U);
  d.n_aileron = c.cn_aileron * qS * b / in.iz;
  d.n_rudder = c.cn_rudder * qS * b / in.iz;
  d.ix = in.ix, d.iz = in.iz, d.izx = in.izx;
  return d;
}

StateSpace lateral_model(const LateralAirframeParams& p) {
  const auto d = dimensional_derivatives(p);
  const double U = p.flight.airspeed_m_s, g = kStandardGravity_m_s2;
  const double c0 = std::cos(p.flight.flight_path_rad), t0 = std::tan(p.flight.flight_path_rad);
  enum { v, pr, r, phi, psi, y };
  enum { da, dr, vg };
  // E ẋ = F x + G u: the product of inertia couples ṗ and ṙ on the left.
  Eigen::Matrix<double, 6, 6> E = Eigen::Matrix<double, 6, 6>::Identity(), F = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 3> G = Eigen::Matrix<double, 6, 3>::Zero();
  F(v, v) = d.yv, F(v, pr) = d.yp, F(v, r) = d.yr - U, F(v, phi) = g * c0;
  G(v, da) = d.y_aileron, G(v, dr) = d.y_rudder, G(v, vg) = -d.yv;
  E(pr, r) = -d.izx / d.ix;
  F(pr, v) = d.lv, F(pr, pr) = d.lp, F(pr, r) = d.lr;
  G(pr, da) = d.l_aileron, G(pr, dr) = d.l_rudder, G(pr, vg) = -d.lv;
  E(r, pr) = -d.izx / d.iz;
  F(r, v) = d.nv, F(r, pr) = d.np, F(r, r) = d.nr;
  G(r, da) = d.n_aileron, G(r, dr) = d.n_rudder, G(r, vg) = -d.nv;
  F(phi, pr) = 1.0, F(phi, r) = t0;
  F(psi, r) = 1.0 / c0;
  F(y, v) = 1.0, F(y, psi) = U * c0;
  const auto lu = E.partialPivLu();
  StateSpace ss;
  ss.a = lu.solve(F);
  ss.b = lu.solve(G);
  ss.states = {"v_m_s", "p_rad_s", "r_rad_s", "phi_rad", "psi_rad", "y_m"};
  ss.inputs = {"aileron_rad", "rudder_rad", "gust_v_m_s"};
  ss.outputs = {"v_m_s", "p_rad_s", "r_rad_s", "phi_rad", "psi_rad", "y_m", "beta_rad", "track_rad", "ydot_m_s"};
  ss.c = Eigen::MatrixXd::Zero(9, 6);
  ss.c.topLeftCorner(6, 6).setIdentity();
  ss.d = Eigen::MatrixXd::Zero(9, 3);
  ss.c(6, v) = 1.0 / U, ss.d(6, vg) = -1.0 / U;  // β = (v − vg) / U
  ss.c.row(8) = ss.a.row(y);                      // ẏ
  ss.c.row(7) = ss.a.row(y) / (U * c0);           // χ = ẏ / (U cos θ0)
  ss.validate();
  return ss;
}

std::vector<Mode> lateral_modes(const StateSpace& airframe) {
  airframe.validate();
  if (airframe.states.size() < 4 || airframe.states[0].rfind("v_", 0) != 0 || airframe.states[1].rfind("p_", 0) != 0 ||
      airframe.states[2].rfind("r_", 0) != 0 || airframe.states[3].rfind("phi_", 0) != 0)
    throw std::invalid_argument("lateral modes: the airframe's states must begin v, p, r, phi");
  const Eigen::MatrixXd a4 = airframe.a.topLeftCorner(4, 4);
  Eigen::EigenSolver<Eigen::MatrixXd> es(a4, false);
  std::vector<std::complex<double>> up, real;
  for (const auto& r : es.eigenvalues()) {
    if (r.imag() > 0.0) up.push_back(r);
    else if (r.imag() == 0.0) real.push_back(r);
  }
  if (up.size() != 1 || real.size() != 2)
    throw std::invalid_argument("lateral modes: the four roots are not one oscillatory pair and two real roots");
  std::sort(real.begin(), real.end(), [](auto a, auto b) { return std::abs(a.real()) > std::abs(b.real()); });
  std::vector<Mode> out = modes_of({up[0], std::conj(up[0]), real[0], real[1]});
  // modes_of sorts by ωn: name each by what it is made of.
  for (auto& m : out) {
    if (m.roots.size() == 2) m.name = "dutch-roll";
    else if (m.roots[0] == real[0]) m.name = "roll";
    else m.name = "spiral";
  }
  return out;
}

}  // namespace als
