#pragma once
// The offline closed loop of Figure 4 (Figure 8 with the noise-rejection
// filter): a GroundController, an AircraftModel and the disturbances, stepped
// in the order of model.md ("One sample, in order"):
//
//   1. x(n) = z(n) + noise(n)                      the radar
//   2–5. δc(n) = GroundController(x(n), r(n))       filters and control law
//   6. z over [t_n, t_n + Δt] by RK4 with δc(n) + w(n) held
//
// A zero-delay loop: sample n's command acts from sample n's instant. The
// open-loop scenario bypasses the controller and drives the aircraft with
// δc(n) = r(n) read in radians.

// A template on the value type T (lanes.hpp): ClosedLoop is the double one.
// ClosedLoopT<BatchScalar> flies kBatchLanes loops at once that differ only
// in their ground gains (the cost surfaces and gradients of the analysis):
// one aircraft model, one turbulence and radar-noise draw per sample shared
// by every lane, and lane l equal bit for bit to ClosedLoop on lane l's
// Params.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string_view>

#include "als/loop/ground_controller.hpp"
#include "als/loop/reference.hpp"
#include "als/loop/simulated_aircraft.hpp"

namespace als {

struct ClosedLoopParams {
  GroundControllerParams ground{};
  //! The lateral axis (analysis: LoopAxis::kLateral); its dt_s is ground's
  //! (one radar period): lateral() sets it.
  GroundControllerParams lateral_ground{default_lateral_ground()};
  AircraftModelParams aircraft{};
  AirframeChoice airframe{};   //!< the paper's plant (the default) or an airframe, and its air
  Turbulence::Params turbulence{};
  RadarNoise::Params radar_noise{};
  bool turbulence_enabled{false};
  bool radar_noise_enabled{false};
  bool open_loop{false};       //!< no controller: δc(n) = r(n) [rad]
  Reference reference{};
  double initial_altitude_m{0.0};  //!< z(0) [m]
  std::uint64_t seed{1};       //!< master seed of the disturbance streams
  void validate() const;
  //! lateral_ground with ground's Δt.
  GroundControllerParams lateral() const;
  //! The world side's parameters (Δt from ground.dt_s).
  SimulatedAircraftParams world() const;
};

//! One row of the loop: everything at t_n, before the integration.
template <class T>
struct ClosedLoopSample {
  std::uint64_t n{0};
  double t_s{0.0};               //!< t_n = n Δt [s]
  double reference_m{0.0};       //!< r(n) [m]
  T altitude_m{0.0};             //!< z(n), the true altitude [m]
  T measured_m{0.0};             //!< x(n) = z(n) + noise(n) [m]
  T position_m{0.0};             //!< p(n), x(n) or y(n) with the noise filter [m]
  T error_m{0.0};                //!< e(n) = r(n) − p(n) [m]
  T ze_m{0.0};                   //!< filtered error ze(n) [m]
  T error_rate_m_s{0.0};         //!< że(n) [m/s]
  T error_acc_m_s2{0.0};         //!< z̈e(n) [m/s²]
  T pitch_cmd_rad{0.0};          //!< δc(n) [rad]
  double turbulence_rad{0.0};    //!< w(n) [rad]
  double noise_m{0.0};           //!< noise(n) [m]
};

template <class T>
class ClosedLoopT {
 public:
  using Params = ClosedLoopParams;
  using Sample = ClosedLoopSample<T>;
  static constexpr std::size_t kLanes = lane_count_v<T>;

  ClosedLoopT() : ClosedLoopT(Params{}) {}
  explicit ClosedLoopT(const Params& params) : ClosedLoopT(std::span<const Params>(&params, 1)) {}
  //! One Params per lane (lane_count_v<T> of them). They may differ only in
  //! ground's tracker and controller gains: the world (aircraft,
  //! disturbances, reference, seed) is shared.
  explicit ClosedLoopT(std::span<const Params> lanes)
      : params_((validate_lanes(lanes), lanes[0])),
        dt_s_(params_.ground.dt_s),
        ground_(project_lanes<kLanes>(lanes, &Params::ground)),
        world_(params_.world()) {
    reset();
  }

  //! Back to t = 0 with every state zero and the streams reseeded.
  void reset() noexcept {
    ground_.reset(T(params_.initial_altitude_m));
    world_.reset();
  }

  //! Runs sample n and advances to n + 1.
  Sample step() noexcept {
    const auto m = world_.measure();                                  // 1
    Sample s;
    s.n = m.n;
    s.t_s = m.t_s;
    s.reference_m = m.reference_m;
    s.altitude_m = m.altitude_m;
    s.noise_m = m.noise_m;
    s.measured_m = m.measured_m;
    if (params_.open_loop) {
      s.pitch_cmd_rad = s.reference_m;
      s.position_m = s.measured_m;
      s.error_m = s.reference_m - s.measured_m;
    } else {
      // A track starts at its first measurement, as in als-tracker.
      if (m.n == 0) ground_.reset(m.measured_m);
      const auto c = ground_.step(s.measured_m, s.reference_m);       // 2–5
      s.pitch_cmd_rad = c.pitch_cmd_rad;
      s.position_m = c.position_m;
      s.error_m = c.error_m;
      s.ze_m = c.ze_m;
      s.error_rate_m_s = c.ze_rate_m_s;
      s.error_acc_m_s2 = c.ze_acc_m_s2;
    }
    s.turbulence_rad = world_.fly(s.pitch_cmd_rad);                   // 6
    return s;
  }

  //! Runs `count` samples, handing each to sink(const Sample&).
  template <class Sink>
  void run(std::uint64_t count, Sink&& sink) {
    for (std::uint64_t i = 0; i < count; ++i) sink(step());
  }

  std::uint64_t sample_index() const noexcept { return world_.sample_index(); }
  double dt_s() const noexcept { return dt_s_; }
  //! The parameters (of lane 0).
  const Params& params() const noexcept { return params_; }
  const GroundControllerT<T>& ground() const noexcept { return ground_; }
  const AircraftModelT<T>& aircraft() const noexcept { return world_.aircraft(); }
  //! The world: the plant that flies (the paper's, or an airframe) and its air.
  const SimulatedAircraftT<T>& world() const noexcept { return world_; }

 private:
  static void validate_lanes(std::span<const Params> lanes) {
    first_lane<T>(lanes, "ClosedLoop");
    for (const auto& p : lanes) {
      p.validate();
      if (!(p.world() == lanes[0].world()) || p.open_loop != lanes[0].open_loop)
        throw std::invalid_argument("ClosedLoop: the lanes may differ only in the ground's gains");
    }
  }

  Params params_;
  double dt_s_;
  GroundControllerT<T> ground_;
  SimulatedAircraftT<T> world_;
};

using ClosedLoop = ClosedLoopT<double>;

//! The scenarios of als-study simulate.
enum class Scenario { kStep, kTurbulence, kSine, kRamp, kOpenLoopStep, kGlide };

//! Parses "step", "turbulence", "sine", "ramp", "open-loop-step", "glide"; throws
//! std::invalid_argument naming the accepted names.
Scenario parse_scenario(std::string_view name);
std::string_view to_string(Scenario scenario) noexcept;

//! The settings a scenario takes from the configuration.
struct ScenarioParams {
  double step_height_m{1.0};         //!< step and open-loop-step size [m] ([rad] open loop)
  double sine_amplitude_m{1.0};      //!< sine command amplitude [m]
  double sine_frequency_rad_s{0.5};  //!< sine command frequency [rad/s]
  double ramp_rate_m_s{-1.0};        //!< ramp command rate [m/s]
  double glide_start_m{60.0};        //!< glide: altitude at the start of the approach [m]
  double glide_hold_s{5.0};          //!< glide: level flight before the descent [s]
  //! glide: descent rate [m/s]; −3 m/s is a 3° glide slope at 57 m/s (111 kt).
  double glide_rate_m_s{-3.0};
  double duration_s{60.0};           //!< default run length [s]
  std::uint64_t seed{1};             //!< master seed of the disturbances
  void validate() const;
};

//! The loop for a scenario: the reference, and which disturbances act
//! (turbulence and radar noise in the turbulence and glide scenarios, none
//! elsewhere, unless forced on or off). glide: level at glide_start_m for
//! glide_hold_s, then down at glide_rate_m_s to touchdown at 0 m.
struct DisturbanceOverride {
  enum class Mode { kScenario, kOn, kOff };
  Mode turbulence{Mode::kScenario};
  Mode radar_noise{Mode::kScenario};
};
//! "scenario", "on" or "off"; throws std::invalid_argument naming the others.
DisturbanceOverride::Mode parse_disturbance_mode(std::string_view name);

ClosedLoop::Params make_scenario(Scenario scenario, const ClosedLoop::Params& base,
                                 const ScenarioParams& settings,
                                 DisturbanceOverride disturbances = {});

}  // namespace als
