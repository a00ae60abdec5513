#include "als/analysis/linear_loop.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace als {
namespace {

// Packed layout: α-β-γ (ze, że, z*), PIDDD (δINT, ze(n−1), δc), the plant
// (eq 1's z, ż, z̈, or an airframe axis's states), then, with the filter,
// (y, ẏ) and the onboard model's (ż, z̈). Two states are left out because
// each would add a pole at exactly 1 that no input or output ever sees: z̈e,
// since eq 6 keeps z̈e − γ z* constant (zero from the paper's start,
// model.md), so z̈e = γ z*; and the onboard model's altitude, which
// integrates its ż but feeds nothing (eqs 10–11 use ż, z̈). Likewise δINT
// when the integral is off (it stays 0).
constexpr Eigen::Index kFilter = 2 + 2;

ClosedLoop::Params quiet(ClosedLoop::Params p) {
  p.turbulence_enabled = false;
  p.radar_noise_enabled = false;
  return p;
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;  // (clang 14 deduces no aggregate's arguments by itself)

}  // namespace

LoopStepper::Plant LoopStepper::make_plant(const ClosedLoop::Params& params, LoopAxis axis) {
  const double dt = params.ground.dt_s;
  if (axis == LoopAxis::kLateral) {
    if (params.airframe.paper()) return LateralPlant(params.airframe.lateral_plant, dt);
    return CoupledLateralAirframe(params.airframe.coupled_lateral(), dt);
  }
  if (params.airframe.paper()) return AircraftModel(params.aircraft, dt);
  return CoupledAirframe(params.airframe.coupled(), dt);
}

LoopStepper::LoopStepper(const ClosedLoop::Params& params, LoopCut cut, LoopAxis axis)
    : cut_(cut),
      nrf_(axis == LoopAxis::kPitch && params.ground.noise_filter_enabled),
      integral_(axis == LoopAxis::kPitch ? params.ground.controller.integral_enabled
                                         : params.lateral_ground.controller.integral_enabled),
      ground_size_(integral_ ? 6 : 5),
      gamma_(axis == LoopAxis::kPitch ? params.ground.tracker.gamma : params.lateral_ground.tracker.gamma),
      ground_(axis == LoopAxis::kPitch ? params.ground : params.lateral()),
      plant_(make_plant(params, axis)) {
  const bool paper_pitch = axis == LoopAxis::kPitch && params.airframe.paper();
  // Eq 1's loop is probed with unit steps, which a limit would clip; an
  // airframe's, and the lateral axis, with steps of 1e-6, inside every limit
  // (its own and the ground's).
  if (paper_pitch && params.ground.controller.limit_enabled)
    throw std::invalid_argument("the loop is linear only without the command limit (controller.limit_enabled)");
  probe_ = paper_pitch ? 1.0 : 1e-6;
  plant_size_ = std::visit([](const auto& p) -> Eigen::Index { return std::decay_t<decltype(p.state())>::RowsAtCompileTime; }, plant_);
  size_ = ground_size_ + plant_size_ + (nrf_ ? kFilter : 0);
}

void LoopStepper::set_state(const Eigen::VectorXd& x) {
  GroundController::State g;
  g.tracker = {x[0], x[1], gamma_ * x[2], x[2]};
  const Eigen::Index c = integral_ ? 4 : 3;
  g.controller.integral_rad = integral_ ? x[3] : 0.0;
  g.controller.prev_ze_m = x[c];
  g.controller.pitch_cmd_rad = x[c + 1];
  // The filter's states follow the plant's.
  const Eigen::Index f = ground_size_ + plant_size_;
  if (nrf_) {
    g.noise_filter.filter = x.segment<2>(f);
    g.noise_filter.onboard_model = AircraftModel::State(0.0, x[f + 2], x[f + 3]);
  }
  ground_.reset(g);
  std::visit([&](auto& p) {
    using State = std::decay_t<decltype(p.state())>;
    p.reset(State(x.segment(ground_size_, plant_size_)));
  }, plant_);
}

Eigen::VectorXd LoopStepper::state() const {
  Eigen::VectorXd x(size_);
  const auto g = ground_.state();
  x.head<3>() << g.tracker.ze_m, g.tracker.ze_rate_m_s, g.tracker.zstar_m_s2;
  if (integral_) x[3] = g.controller.integral_rad;
  x.segment<2>(ground_size_ - 2) << g.controller.prev_ze_m, g.controller.pitch_cmd_rad;
  std::visit([&](const auto& p) { x.segment(ground_size_, plant_size_) = p.state(); }, plant_);
  if (nrf_) {
    const Eigen::Index f = ground_size_ + plant_size_;
    x.segment<2>(f) = Eigen::Map<const Eigen::Vector2d>(g.noise_filter.filter.data());
    x.segment<2>(f + 2) = Eigen::Map<const Eigen::Vector2d>(g.noise_filter.onboard_model.data() + 1);
  }
  return x;
}

double LoopStepper::step(double u) noexcept {
  const double z = std::visit(Overloaded{[](const AircraftModel& p) { return p.altitude_m(); },
                                         [](const CoupledAirframe& p) { return p.altitude_m(); },
                                         [](const LateralPlant& p) { return p.lateral_m(); },
                                         [](const CoupledLateralAirframe& p) { return p.lateral_m(); }},
                              plant_);
  double y = z;
  double cmd = 0.0;
  if (cut_ == LoopCut::kClosed) {
    const auto c = ground_.step(z, u);  // the loop as it runs: e = r − p
    cmd = c.pitch_cmd_rad;
    position_m_ = c.position_m;
  } else {
    y = ground_.position(z);                 // p(n)
    cmd = ground_.act(y, u).pitch_cmd_rad;   // e(n) = u, the loop broken
    position_m_ = y;
  }
  std::visit(Overloaded{[&](AircraftModel& p) { p.step(cmd); },
                        [&](CoupledAirframe& p) { p.step({cmd, 0.0, 0.0}); },
                        [&](LateralPlant& p) { p.step(cmd, crosswind_m_s_); },
                        [&](CoupledLateralAirframe& p) { p.step({cmd, crosswind_m_s_}); }},
             plant_);
  return y;
}

LinearLoop linearize(const ClosedLoop::Params& params, LoopCut cut, LoopAxis axis) {
  LoopStepper s(quiet(params), cut, axis);
  const Eigen::Index n = s.state_size();
  LinearLoop m;
  m.dt_s = params.ground.dt_s;
  m.A.resize(n, n);
  m.B.resize(n);
  m.C.resize(n);
  // Linear with no offset: column i of A and C is the response to unit state
  // i with zero input; B and D to a unit input from the zero state. An
  // airframe's limits keep the probe small (exact for eq 1's plant: 1).
  const double probe = s.linear_probe();
  for (Eigen::Index i = 0; i < n; ++i) {
    s.set_state(probe * Eigen::VectorXd::Unit(n, i));
    m.C[i] = s.step(0.0) / probe;
    m.A.col(i) = s.state() / probe;
  }
  s.set_state(Eigen::VectorXd::Zero(n));
  m.D = s.step(probe) / probe;
  m.B = s.state() / probe;
  return m;
}

std::vector<double> step_response(const ClosedLoop::Params& params, LoopAxis axis, double height, std::size_t samples) {
  LoopStepper s(quiet(params), LoopCut::kClosed, axis);
  std::vector<double> y(samples);
  for (auto& v : y) v = s.step(height);
  return y;
}

std::vector<double> crosswind_response(const ClosedLoop::Params& params, double gust_v_m_s, std::size_t samples) {
  LoopStepper s(quiet(params), LoopCut::kClosed, LoopAxis::kLateral);
  s.set_crosswind(gust_v_m_s);
  std::vector<double> y(samples);
  for (auto& v : y) v = s.step(0.0);
  return y;
}

std::complex<double> LinearLoop::response(double omega_rad_s) const {
  const std::complex<double> z = std::polar(1.0, omega_rad_s * dt_s);
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXcd M = z * Eigen::MatrixXcd::Identity(n, n) - A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(B.cast<std::complex<double>>());
  return (C.cast<std::complex<double>>() * x)(0) + D;
}

Eigen::VectorXcd LinearLoop::poles() const { return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues(); }

double LinearLoop::spectral_radius() const { return poles().cwiseAbs().maxCoeff(); }

std::complex<double> sweep_response(const ClosedLoop::Params& params, LoopCut cut, double omega_rad_s, double settle_s,
                                    int periods, LoopAxis axis) {
  // Always the closed loop, as the paper swept it: an open type-2 loop driven
  // by a sine drifts without bound. L is read from the position p the error
  // uses: p / r = L / (1 + L), so L = T_p / (1 − T_p).
  LoopStepper s(quiet(params), LoopCut::kClosed, axis);
  // A unit sine for the pitch axis, as the paper swept it; the lateral one
  // with the linear probe, inside the coupler's bank-rate limit at every ω.
  const double amplitude = axis == LoopAxis::kPitch ? 1.0 : s.linear_probe();
  const double dt = params.ground.dt_s;
  const double period_s = 2.0 * std::numbers::pi / omega_rad_s;
  const auto n0 = static_cast<Eigen::Index>(std::ceil(settle_s / dt));
  const auto nfit = static_cast<Eigen::Index>(std::llround(periods * period_s / dt));
  Eigen::MatrixXd X(nfit, 3);
  Eigen::VectorXd Y(nfit);
  for (Eigen::Index n = 0; n < n0 + nfit; ++n) {
    const double t = static_cast<double>(n) * dt;
    const double z = s.step(amplitude * std::sin(omega_rad_s * t)) / amplitude;
    if (n >= n0) {
      X.row(n - n0) << std::sin(omega_rad_s * t), std::cos(omega_rad_s * t), 1.0;
      Y[n - n0] = cut == LoopCut::kClosed ? z : s.position_m() / amplitude;
    }
  }
  const Eigen::Vector3d c = X.colPivHouseholderQr().solve(Y);
  // y ≈ |H| sin(ωt + φ) = |H| cos φ sin ωt + |H| sin φ cos ωt
  const std::complex<double> h(c[0], c[1]);
  return cut == LoopCut::kClosed ? h : h / (1.0 - h);
}

}  // namespace als
