#include "als/airframe/coupled_lateral_airframe.hpp"

#include <cmath>

#include "als/airframe/inner_loop_laws.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/blocks/rk4.hpp"

namespace als {

void CoupledLateralAirframeParams::validate() const {
  airframe.validate();
  require_open_closed("bank_cmd_limit_rad", bank_cmd_limit_rad, 0.0, 1.0471975511965976);
  require_open_closed("bank_cmd_rate_limit_rad_s", bank_cmd_rate_limit_rad_s, 0.0, 1.0);
  require_open_closed("bank_cmd_lag_s", bank_cmd_lag_s, 0.0, 2.0);
  require_closed("bank_gain", bank_gain, 0.0, 20.0);
  require_closed("roll_rate_gain_s", roll_rate_gain_s, 0.0, 20.0);
  require_open_closed("aileron_lag_s", aileron_lag_s, 0.0, 2.0);
  require_open_closed("aileron_limit_rad", aileron_limit_rad, 0.0, 0.7853981633974483);
  require_open_closed("aileron_rate_limit_rad_s", aileron_rate_limit_rad_s, 0.0, 10.0);
  require_closed("yaw_damper_gain_s", yaw_damper_gain_s, 0.0, 20.0);
  require_open_closed("yaw_damper_washout_s", yaw_damper_washout_s, 0.0, 60.0);
  require_open_closed("rudder_lag_s", rudder_lag_s, 0.0, 2.0);
  require_open_closed("rudder_limit_rad", rudder_limit_rad, 0.0, 0.7853981633974483);
  require_open_closed("rudder_rate_limit_rad_s", rudder_rate_limit_rad_s, 0.0, 10.0);
}

CoupledLateralAirframe::CoupledLateralAirframe(const Params& params, double dt_s)
    : params_((params.validate(), params)),
      dt_s_(dt_s),
      airspeed_m_s_(params.airframe.flight.airspeed_m_s),
      ground_speed_m_s_(params.airframe.flight.airspeed_m_s * std::cos(params.airframe.flight.flight_path_rad)),
      airframe_(lateral_model(params.airframe)) {
  require_open_closed("dt_s", dt_s, 0.0, 10.0);
  inv_cmd_band_ = 1.0 / (params.bank_cmd_rate_limit_rad_s * params.bank_cmd_lag_s);
  inv_aileron_lag_ = 1.0 / params.aileron_lag_s;
  inv_rudder_lag_ = 1.0 / params.rudder_lag_s;
  inv_washout_ = 1.0 / params.yaw_damper_washout_s;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) ab_[j][i] = airframe_.a(i, j);
    for (int j = 0; j < 3; ++j) ab_[6 + j][i] = airframe_.b(i, j);
  }
}

CoupledLateralAirframe::State CoupledLateralAirframe::derivative(const State& x, const Input& in) const noexcept {
  const auto& p = params_;
  State dx;
  dx[kBankCommand] = inner_loop::coupler_rate(in.bank_cmd_rad, p.bank_cmd_limit_rad, x[kBankCommand],
                                              p.bank_cmd_rate_limit_rad_s, inv_cmd_band_);
  const double aileron_cmd = p.bank_gain * (x[kBankCommand] - x[kPhi]) - p.roll_rate_gain_s * x[kP];
  dx[kAileron] = inner_loop::actuator_rate(aileron_cmd, p.aileron_limit_rad, x[kAileron], inv_aileron_lag_,
                                           p.aileron_rate_limit_rad_s);
  const double yaw_rate_washed = x[kR] - x[kYawWashout];
  dx[kYawWashout] = yaw_rate_washed * inv_washout_;
  dx[kRudder] = inner_loop::actuator_rate(p.yaw_damper_gain_s * yaw_rate_washed, p.rudder_limit_rad, x[kRudder],
                                          inv_rudder_lag_, p.rudder_rate_limit_rad_s);
  const double v[kAirframeInputs] = {x[kV], x[kP], x[kR], x[kPhi], x[kPsi], x[kY], x[kAileron], x[kRudder],
                                     in.gust_v_m_s};
  double sum[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int j = 0; j < kAirframeInputs; ++j)
    for (int i = 0; i < 6; ++i) sum[i] += ab_[j][i] * v[j];
  for (int i = 0; i < 6; ++i) dx[i] = sum[i];
  return dx;
}

const CoupledLateralAirframe::State& CoupledLateralAirframe::advance(const Input& in, double h_s) noexcept {
  last_ = in;
  x_ = rk4_step(x_, h_s, [&](const State& x) { return derivative(x, in); });
  return x_;
}

StateSpace CoupledLateralAirframe::linearize() const {
  // Linear where no limit acts: probed with small steps about trim.
  constexpr double kProbe = 1e-6;
  StateSpace s;
  probe_linear<State, Input>(
      s, [this](const State& x, const Input& in) { return derivative(x, in); }, {{kProbe, 0.0}, {0.0, kProbe}},
      kProbe);
  s.states = {"v_m_s",       "p_rad_s",    "r_rad_s",           "phi_rad",     "psi_rad",
              "y_m",         "aileron_rad", "rudder_rad",       "yaw_rate_washout_rad_s", "bank_attitude_cmd_rad"};
  s.inputs = {"bank_cmd_rad", "gust_v_m_s"};
  s.outputs = {"y_m", "phi_rad", "psi_rad", "beta_rad", "aileron_rad", "rudder_rad", "ydot_m_s"};
  s.c = Eigen::MatrixXd::Zero(7, kStates);
  s.d = Eigen::MatrixXd::Zero(7, 2);
  s.c(0, kY) = 1.0;
  s.c(1, kPhi) = 1.0;
  s.c(2, kPsi) = 1.0;
  s.c(3, kV) = 1.0 / airspeed_m_s_, s.d(3, 1) = -1.0 / airspeed_m_s_;
  s.c(4, kAileron) = 1.0;
  s.c(5, kRudder) = 1.0;
  s.c(6, kV) = 1.0, s.c(6, kPsi) = ground_speed_m_s_;
  s.validate();
  return s;
}

}  // namespace als
