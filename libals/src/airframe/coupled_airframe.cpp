#include "als/airframe/coupled_airframe.hpp"

#include <algorithm>
#include <cmath>

#include "als/airframe/inner_loop_laws.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/blocks/rk4.hpp"

namespace als {

double trim_thrust_n(const LongitudinalAirframeParams& p) {
  const auto& f = p.flight;
  const double qS = 0.5 * f.density_kg_m3 * f.airspeed_m_s * f.airspeed_m_s * f.wing_area_m2;
  return p.derivatives.cd * qS + f.mass_kg * kStandardGravity_m_s2 * std::sin(f.flight_path_rad);
}

void CoupledAirframeParams::validate() const {
  airframe.validate();
  require_open_closed("pitch_cmd_limit_rad", pitch_cmd_limit_rad, 0.0, 0.7853981633974483);
  require_open_closed("pitch_cmd_rate_limit_rad_s", pitch_cmd_rate_limit_rad_s, 0.0, 1.0);
  require_open_closed("pitch_cmd_lag_s", pitch_cmd_lag_s, 0.0, 2.0);
  require_closed("pitch_gain", pitch_gain, 0.0, 20.0);
  require_closed("pitch_rate_gain_s", pitch_rate_gain_s, 0.0, 20.0);
  require_closed("pitch_integral_gain_1_s", pitch_integral_gain_1_s, 0.0, 20.0);
  require_open_closed("elevator_lag_s", elevator_lag_s, 0.0, 2.0);
  require_open_closed("elevator_limit_rad", elevator_limit_rad, 0.0, 0.7853981633974483);
  require_open_closed("elevator_rate_limit_rad_s", elevator_rate_limit_rad_s, 0.0, 10.0);
  require_closed("speed_gain_1_s", speed_gain_1_s, 0.0, 10.0);
  require_closed("speed_integral_gain_1_s2", speed_integral_gain_1_s2, 0.0, 10.0);
  require_open_closed("engine_lag_s", engine_lag_s, 0.0, 20.0);
  const double trim = trim_thrust_n(airframe);
  require_closed("thrust_idle_n", thrust_idle_n, 0.0, trim);
  require_open_closed("thrust_max_n", thrust_max_n, trim, 1e8);
}

StateSpace with_gust_inputs(const StateSpace& airframe, const LongitudinalAirframeParams& p) {
  const auto u = static_cast<Eigen::Index>(airframe.state_index("u_m_s"));
  const auto w = static_cast<Eigen::Index>(airframe.state_index("w_m_s"));
  const auto h = static_cast<Eigen::Index>(airframe.state_index("h_m"));
  StateSpace s = airframe;
  const auto n = s.a.rows(), m = s.b.cols();
  s.b.conservativeResize(n, m + 2);
  // The aerodynamic terms see u − ug and w − wg; the kinematics (h) the
  // inertial velocity: the gust columns are −A's u and w columns without h.
  s.b.col(m) = -s.a.col(u);
  s.b.col(m + 1) = -s.a.col(w);
  s.b(h, m) = 0.0;
  s.b(h, m + 1) = 0.0;
  s.inputs.push_back("gust_u_m_s");
  s.inputs.push_back("gust_w_m_s");
  s.d.conservativeResize(s.d.rows(), m + 2);
  s.d.col(m).setZero();
  s.d.col(m + 1).setZero();
  // α is the air-relative angle: (w − wg) / U; γ stays inertial; ḣ follows h.
  const auto alpha = static_cast<Eigen::Index>(s.output_index("alpha_rad"));
  s.d(alpha, m + 1) = -1.0 / p.flight.airspeed_m_s;
  const auto hdot = static_cast<Eigen::Index>(s.output_index("hdot_m_s"));
  s.d.row(hdot) = s.b.row(h);
  s.validate();
  return s;
}

CoupledAirframe::CoupledAirframe(const Params& params, double dt_s)
    : params_((params.validate(), params)),
      dt_s_(dt_s),
      airframe_(with_gust_inputs(longitudinal_model(params.airframe), params.airframe)) {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  const double trim = trim_thrust_n(params.airframe);
  thrust_low_n_ = params.thrust_idle_n - trim;
  thrust_high_n_ = params.thrust_max_n - trim;
  // Reciprocals: the step multiplies (a division costs as much as the row sums).
  inv_cmd_band_ = 1.0 / (params.pitch_cmd_rate_limit_rad_s * params.pitch_cmd_lag_s);
  inv_elevator_lag_ = 1.0 / params.elevator_lag_s;
  inv_engine_lag_ = 1.0 / params.engine_lag_s;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) ab_[j][i] = airframe_.a(i, j);
    for (int j = 0; j < 4; ++j) ab_[5 + j][i] = airframe_.b(i, j);
  }
  hdot_row_ = airframe_.c.row(static_cast<Eigen::Index>(airframe_.output_index("hdot_m_s")));
}

double CoupledAirframe::climb_rate_m_s() const noexcept { return (hdot_row_ * x_.head<5>())(0); }

double CoupledAirframe::vertical_acc_m_s2() const noexcept {
  return (hdot_row_ * derivative(x_, last_).head<5>())(0);
}

CoupledAirframe::State CoupledAirframe::derivative(const State& x, const Input& in) const noexcept {
  const auto& p = params_;
  State dx;
  // The coupler: the ground's command bounded, the attitude command rate-limited.
  dx[kPitchCommand] = inner_loop::coupler_rate(in.pitch_cmd_rad, p.pitch_cmd_limit_rad, x[kPitchCommand],
                                   p.pitch_cmd_rate_limit_rad_s, inv_cmd_band_);
  // Pitch-attitude hold into the actuator.
  const double pitch_error = x[kTheta] - x[kPitchCommand];
  const double elevator_cmd =
      p.pitch_gain * pitch_error + p.pitch_rate_gain_s * x[kQ] + p.pitch_integral_gain_1_s * x[kPitchIntegral];
  const double lim = p.elevator_limit_rad;
  dx[kElevator] = inner_loop::actuator_rate(elevator_cmd, lim, x[kElevator], inv_elevator_lag_, p.elevator_rate_limit_rad_s);
  dx[kPitchIntegral] = inner_loop::anti_windup(pitch_error, elevator_cmd, -lim, lim, 1.0);
  // Autothrottle on the airspeed into the engines.
  dx[kThrust] = dx[kSpeedIntegral] = 0.0;
  if (p.autothrottle) {
    const double airspeed = x[kU] - in.gust_u_m_s;
    const double m = p.airframe.flight.mass_kg;
    const double thrust_cmd = -m * (p.speed_gain_1_s * airspeed + p.speed_integral_gain_1_s2 * x[kSpeedIntegral]);
    dx[kThrust] = (inner_loop::clamp(thrust_cmd, thrust_low_n_, thrust_high_n_) - x[kThrust]) * inv_engine_lag_;
    dx[kSpeedIntegral] = inner_loop::anti_windup(airspeed, thrust_cmd, thrust_low_n_, thrust_high_n_, -1.0);
  }
  // The airframe, ẋ = [A B] [x; δe, T, ug, wg], column by column over the
  // flat (column-major) coefficients: each row still sums its terms in
  // order, and the five rows go side by side in vector registers (RK4 calls
  // this four times a step).
  const double v[kAirframeInputs] = {x[kU], x[kW], x[kQ], x[kTheta], x[kH], x[kElevator], x[kThrust],
                                     in.gust_u_m_s, in.gust_w_m_s};
  double sum[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  for (int j = 0; j < kAirframeInputs; ++j)
    for (int i = 0; i < 5; ++i) sum[i] += ab_[j][i] * v[j];
  for (int i = 0; i < 5; ++i) dx[i] = sum[i];
  return dx;
}

const CoupledAirframe::State& CoupledAirframe::advance(const Input& in, double h_s) noexcept {
  last_ = in;
  x_ = rk4_step(x_, h_s, [&](const State& x) { return derivative(x, in); });
  return x_;
}

StateSpace CoupledAirframe::linearize() const {
  // derivative() is linear where no limit acts: probe it with small steps
  // about trim (the probe keeps every command far inside its limits).
  constexpr double kProbe = 1e-6;
  StateSpace s;
  probe_linear<State, Input>(
      s, [this](const State& x, const Input& in) { return derivative(x, in); },
      {{kProbe, 0.0, 0.0}, {0.0, kProbe, 0.0}, {0.0, 0.0, kProbe}}, kProbe);
  s.states = {"u_m_s",     "w_m_s",    "q_rad_s", "theta_rad", "h_m", "elevator_rad", "pitch_error_integral_rad_s",
              "thrust_n", "airspeed_error_integral_m", "pitch_attitude_cmd_rad"};
  s.inputs = {"pitch_cmd_rad", "gust_u_m_s", "gust_w_m_s"};
  s.outputs = {"h_m", "theta_rad", "airspeed_m_s", "elevator_rad", "thrust_n", "alpha_rad", "gamma_rad", "hdot_m_s"};
  s.c = Eigen::MatrixXd::Zero(8, kStates);
  s.d = Eigen::MatrixXd::Zero(8, 3);
  s.c(0, kH) = 1.0;
  s.c(1, kTheta) = 1.0;
  s.c(2, kU) = 1.0, s.d(2, 1) = -1.0;  // airspeed u − ug
  s.c(3, kElevator) = 1.0;
  s.c(4, kThrust) = 1.0;
  // α, γ and ḣ as the airframe's outputs give them (its D has the gust terms).
  const auto af_out = [&](const char* name) { return static_cast<Eigen::Index>(airframe_.output_index(name)); };
  for (const auto& [row, name] : {std::pair{5, "alpha_rad"}, std::pair{6, "gamma_rad"}, std::pair{7, "hdot_m_s"}}) {
    const auto r = af_out(name);
    s.c.row(row).head<5>() = airframe_.c.row(r);
    s.c(row, kElevator) += airframe_.d(r, 0);  // the airframe's inputs are these states here
    s.c(row, kThrust) += airframe_.d(r, 1);
    s.d(row, 1) = airframe_.d(r, 2);
    s.d(row, 2) = airframe_.d(r, 3);
  }
  s.validate();
  return s;
}

}  // namespace als
