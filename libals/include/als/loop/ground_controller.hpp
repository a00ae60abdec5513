#pragma once
// The ground station's control law for one aircraft: the optional
// noise-rejection filter, the α-β-γ tracking filter and the PIDDD controller
// behind one call (model.md, "One sample, in order", steps 2–5):
//
//   p(n)  = y(n) = NRF(x(n)) with the noise-rejection filter, else x(n)
//                                                  (eqs 10–11)
//   e(n)  = r(n) − p(n)
//   ze, że, z̈e = α-β-γ(e(n))                     (eqs 2–6)
//   δc(n) = PIDDD + low-pass(ze, że, z̈e)          (eqs 7–9)
//   then the filter's onboard model flies δc(n) over [t_n, t_n + Δt]
//
// This one object runs per aircraft in als-tracker, inside ClosedLoop in
// als-study, and so in every lockstep run of als-sim. Its whole state is the
// plain value State, so it can be snapshotted, compared and restored.

#include "als/blocks/aircraft_model.hpp"
#include "als/blocks/alpha_beta_gamma_filter.hpp"
#include "als/blocks/noise_rejection_filter.hpp"
#include "als/blocks/piddd_controller.hpp"

namespace als {

class GroundController {
 public:
  struct Params {
    double dt_s{0.05};  //!< Δt, the sample period [s], in (0, 10]
    AlphaBetaGammaFilter::Params tracker{};
    PidddController::Params controller{};
    bool noise_filter_enabled{false};
    NoiseRejectionFilter::Params noise_filter{};
    //! The onboard model of the noise-rejection filter [the aircraft's eq 1].
    AircraftModel::Params onboard_model{};
    void validate() const;
  };

  struct State {
    AlphaBetaGammaFilter::State tracker{};
    PidddController::State controller{};
    NoiseRejectionFilter::State noise_filter{};
    bool operator==(const State&) const = default;
  };

  //! What one sample produced: the command and the estimates it acted on.
  struct Command {
    double pitch_cmd_rad{0.0};     //!< δc(n) [rad]
    double position_m{0.0};        //!< p(n), the position the error used [m]
    double error_m{0.0};           //!< e(n) = r(n) − p(n) [m]
    double ze_m{0.0};              //!< filtered error ze(n) [m]
    double ze_rate_m_s{0.0};       //!< że(n) [m/s]
    double ze_acc_m_s2{0.0};       //!< z̈e(n) [m/s²]
  };

  GroundController() : GroundController(Params{}) {}
  explicit GroundController(const Params& params);

  //! Back to the paper's start: every state zero; the noise-rejection filter's
  //! position (and its onboard model's altitude) at initial_altitude_m, so a
  //! track that starts on an aircraft in flight does not see a false step.
  void reset(double initial_altitude_m = 0.0) noexcept;
  void reset(const State& state) noexcept;

  //! One sample: the radar's x(n) [m] and the command trajectory r(n) [m].
  Command step(double measured_altitude_m, double reference_m) noexcept {
    const double p = position(measured_altitude_m);
    return act(p, reference_m - p);
  }

  //! The two halves of step(), for analysis that breaks the loop at e:
  //! p(n) from x(n) (the noise-rejection filter, or x itself) ...
  double position(double measured_altitude_m) noexcept {
    return noise_filter_enabled_ ? noise_filter_.step(measured_altitude_m) : measured_altitude_m;  // eqs 10–11
  }
  //! ... and the control law on the error e(n), given the position p(n) it came from.
  Command act(double position_m, double error_m) noexcept {
    const auto& track = tracker_.step(error_m);                                           // eqs 2–6
    const double cmd = controller_.step(track.ze_m, track.ze_rate_m_s, track.ze_acc_m_s2);  // eqs 7–9
    if (noise_filter_enabled_) noise_filter_.drive_model(cmd);
    return Command{cmd, position_m, error_m, track.ze_m, track.ze_rate_m_s, track.ze_acc_m_s2};
  }

  //! A tick without a radar sample: the α-β-γ filter's prediction zp(n) of
  //! eq 2 stands in for the error, i.e. the position r(n) − zp(n) stands in
  //! for x(n), so the same equations run (and the noise-rejection filter
  //! blends that predicted position with its model).
  Command coast(double reference_m) noexcept {
    return step(reference_m - tracker_.predicted_error_m(), reference_m);
  }

  State state() const noexcept;
  const Params& params() const noexcept { return params_; }
  const AlphaBetaGammaFilter& tracker() const noexcept { return tracker_; }
  const PidddController& controller() const noexcept { return controller_; }
  const NoiseRejectionFilter& noise_filter() const noexcept { return noise_filter_; }

 private:
  Params params_;
  bool noise_filter_enabled_;
  AlphaBetaGammaFilter tracker_;
  PidddController controller_;
  NoiseRejectionFilter noise_filter_;
};

}  // namespace als
