#pragma once
// The closed loop as a discrete linear system, obtained by probing the
// blocks' own step functions (no equation is written a second time):
//
//   x(n+1) = A x(n) + B u(n),   y(n) = C x(n) + D u(n)
//   H(z) = C (zI − A)⁻¹ B + D  at z = e^(jωΔt)
//
// x is the loop's whole state (α-β-γ, PIDDD and low-pass, noise-rejection
// filter and its onboard model when on, the aircraft). Two cuts (model.md):
//
//   closed: u = r, y = z: T(z), the closed loop, altitude per command;
//   open:   u = e, y = p: L(z), the loop broken at the error, from e(n) back
//           to the position the error uses (x, or y with the filter, whose
//           onboard model stays inside the loop). T = L / (1 + L) for e = r − p.
//
// The blocks are linear when the command limit is off and no disturbance
// acts; linearize() checks the first and clears the second. An airframe
// (airframe.model not "paper") takes the place of eq 1's three states with
// its inner loops' ten; its coupler and actuators have limits, so it is
// probed with steps of 1e-6 instead of 1 (linear inside its limits).
//
// Each axis is its own loop: LoopAxis::kPitch the altitude per pitch command
// (ground, and the aircraft: eq 1 or the airframe's pitch axis),
// LoopAxis::kLateral the lateral deviation per bank command (lateral_ground,
// and the paper plant's lateral counterpart or the airframe's lateral
// axis), probed with steps of 1e-6 as well.

#include <complex>
#include <functional>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "als/loop/closed_loop.hpp"

namespace als {

enum class LoopCut { kClosed, kOpen };
enum class LoopAxis { kPitch, kLateral };

//! One sample of the loop with its state packed in a vector: the single
//! mechanism behind both the linearisation and the sinusoid sweeps.
class LoopStepper {
 public:
  LoopStepper(const ClosedLoop::Params& params, LoopCut cut, LoopAxis axis = LoopAxis::kPitch);

  Eigen::Index state_size() const noexcept { return size_; }
  void set_state(const Eigen::VectorXd& x);
  Eigen::VectorXd state() const;
  //! Runs one sample with input u (r or e); returns the output y(n) (z or p)
  //! taken at t_n, and leaves the state at t_n + Δt.
  double step(double u) noexcept;
  //! p(n) of the last step: the position the error used [m].
  double position_m() const noexcept { return position_m_; }
  //! The lateral plant's air mass to the right from the next step on [m/s]
  //! (a crosswind; the pitch axis's plants ignore it).
  void set_crosswind(double gust_v_m_s) noexcept { crosswind_m_s_ = gust_v_m_s; }
  //! The probe that keeps this loop linear: 1 for eq 1's, 1e-6 inside an
  //! airframe's limits and for the lateral axis.
  double linear_probe() const noexcept { return probe_; }

 private:
  // The plant the ground's command flies, whose output the radar measures.
  using Plant = std::variant<AircraftModel, CoupledAirframe, LateralPlant, CoupledLateralAirframe>;
  static Plant make_plant(const ClosedLoop::Params& params, LoopAxis axis);

  LoopCut cut_;
  bool nrf_;
  bool integral_;
  Eigen::Index ground_size_;
  Eigen::Index plant_size_;
  Eigen::Index size_;
  double gamma_;
  double probe_;
  double position_m_{0.0};
  double crosswind_m_s_{0.0};
  GroundController ground_;
  Plant plant_;
};

struct LinearLoop {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D{0.0};
  double dt_s{0.05};

  //! H(e^(jωΔt)).
  std::complex<double> response(double omega_rad_s) const;
  Eigen::VectorXcd poles() const;
  //! Largest |pole|: below 1 for a stable loop.
  double spectral_radius() const;
  bool stable() const { return spectral_radius() < 1.0; }
};

//! Throws std::invalid_argument when the loop is not linear (command limit on).
LinearLoop linearize(const ClosedLoop::Params& params, LoopCut cut, LoopAxis axis = LoopAxis::kPitch);

//! The loop's response from rest to a step of its reference of `height`
//! (metres of altitude, or of lateral deviation), samples y(n) at n Δt from
//! n = 0, no disturbance: the blocks as they run, limits and all (LoopStepper).
std::vector<double> step_response(const ClosedLoop::Params& params, LoopAxis axis, double height, std::size_t samples);
//! The lateral loop's deviation y(n) from rest, the reference 0, after a
//! crosswind of gust_v_m_s (the air mass to the right) sets in at t = 0.
std::vector<double> crosswind_response(const ClosedLoop::Params& params, double gust_v_m_s, std::size_t samples);

//! The paper's way: drive the closed loop from rest with r = sin(ω t), let it
//! settle for settle_s, then fit amplitude and phase over whole periods (least
//! squares on sin, cos and a constant). Returns T from the altitude, or for
//! the open cut L = T_p / (1 − T_p) from the position p the error uses.
std::complex<double> sweep_response(const ClosedLoop::Params& params, LoopCut cut, double omega_rad_s,
                                    double settle_s = 120.0, int periods = 10, LoopAxis axis = LoopAxis::kPitch);

}  // namespace als
