#pragma once
// The ground station's side of one approach, around the GroundController:
// the reference altitude from the radar's range, and the approach's phases
// with the automatic wave-off (after the US Navy's ACLS, AN/SPN-42/46).
//
// reference(), before the control law, per radar sample n:
//
//   d̂, V̂  α-β on the range:  d_p = d̂ − V̂ Δt,  ν = d(n) − d_p,
//          d̂ = d_p + α ν,  V̂ = V̂ − (β / Δt) ν     (V̂ > 0 closing)
//   t_go = d̂ / V̂                                  time to the aim point
//   r(n) = min(h_gs(d̂), h_intercept)               level (if set), then the glide slope
//        | (h_f + h0) e^(−(t − t_f)/τ) − h0         in the flare (runway)
//        + w(t_go) k z_deck(t + t_lead)              deck-motion compensation
//        | p_wo + v_climb (t − t_wo)                 after a wave-off
//
// with the flare entered, and its τ and h0 fixed, at the sample where h_gs
// first falls to h_f (t_f interpolated to the crossing; approach_geometry.hpp),
// and w rising from 0 to 1 over dmc_fade_s from t_go = dmc_start_s (carrier);
// the heave is the ship's prediction t_lead ahead, against the loop's lag,
// and k the share of it followed.
//
// monitor(), after it, on the sample's command:
//
//   acquired → ready            the track is tracking
//   ready → coupled             the aircraft reports coupled
//   coupled → command control   the aircraft reports flying a command made after it coupled
//   command control → 10-second t_go ≤ dmc_start_s (deck-motion compensation starts)
//   any → wave-off              window_end_s < t_go ≤ window_start_s and |e| or the
//                               sink rate −(ṙ − że) out of limits, or an uncouple
//   any → touchdown             the aircraft reports weight on wheels (or the hook down)
//
// An uncouple outside the window returns to ready. Before the window opens
// and after it closes (1.5 s out: committed) nothing waves off. Wave-off
// and touchdown are final.
//
// Scalar only: its state is a handful of values and flags; the batched
// campaign holds one per lane, so lane l is the scalar approach bit for bit.

#include <cstdint>
#include <string_view>

#include "als/approach/approach_geometry.hpp"

namespace als {

enum class ApproachPhase : std::uint8_t {
  kAcquired,        //!< lock-on (ACLS "landing check")
  kReady,           //!< the track holds: the aircraft may couple ("ACL ready")
  kCoupled,         //!< the aircraft's autopilot is coupled
  kCommandControl,  //!< the aircraft flies the ground's commands
  kTenSecond,       //!< 12.5 s to go: deck-motion compensation on ("10 seconds")
  kWaveOff,         //!< go around
  kTouchdown,       //!< on the runway or the deck
};
inline constexpr std::size_t kApproachPhases = 7;
std::string_view to_string(ApproachPhase p) noexcept;

enum class WaveOffReason : std::uint8_t {
  kNone,
  kAltitudeHigh,  //!< e < −max_altitude_error_m: above the reference
  kAltitudeLow,   //!< e > max_altitude_error_m: below it
  kSinkRate,      //!< sinking faster than max_sink_rate_m_s
  kUncoupled,     //!< the aircraft uncoupled inside the window
  kTrackLost,     //!< the tracker lost the track (lost_policy = wave-off)
  //! |lateral deviation| beyond max_lateral_error_m (the lateral axis's
  //! track). On the wire PHASE_WAVE_OFF with WAVEOFF_NONE: the deployed enum
  //! has no enumerator for it (runtime/wire_plan.hpp).
  kLateral,
};
inline constexpr std::size_t kWaveOffReasons = 7;
std::string_view to_string(WaveOffReason r) noexcept;

struct ApproachGuidanceParams {
  ApproachGeometryParams geometry{};
  double dt_s{0.05};                      //!< Δt, the radar's period [s]
  //! the level segment before the glide slope [m]; 0: none, the aircraft
  //! locks on at the glide slope's height
  double intercept_altitude_m{150.0};
  double nominal_ground_speed_m_s{70.0};  //!< V̂ before the range has shown it [m/s]
  double range_alpha{0.5};                //!< α of the range filter, in (0, 1]
  double range_beta{0.1};                 //!< β of the range filter, in (0, 1]
  double dmc_start_s{12.5};               //!< t_go of the 10-second signal and of deck-motion compensation [s]
  double dmc_fade_s{1.0};                 //!< deck-motion compensation rises to full over this [s]
  double dmc_gain{1.0};                   //!< the share of the predicted heave followed [-], in [0, 2]
  //! the heave is predicted this far ahead (the ship's deck-motion predictor),
  //! against the loop's lag [s]
  double dmc_lead_s{3.0};
  double window_start_s{12.5};            //!< the wave-off window opens at this t_go [s]
  double window_end_s{1.5};               //!< ... and closes at this one [s]
  double max_altitude_error_m{4.0};       //!< |e| beyond this in the window: wave-off [m]
  double max_sink_rate_m_s{6.0};          //!< sinking faster in the window: wave-off [m/s]
  //! the lateral track's filtered deviation beyond this in the window:
  //! wave-off [m] (20 m: a setting, no published wave-off limit); 0: no lateral limit
  double max_lateral_error_m{20.0};
  double waveoff_climb_rate_m_s{3.0};     //!< the go-around's climb [m/s]
  void validate() const;
  bool operator==(const ApproachGuidanceParams&) const = default;
};

//! The reference of sample n and what it came from.
struct GuidanceReference {
  double reference_m{0.0};         //!< r(n) [m]
  double reference_rate_m_s{0.0};  //!< ṙ(n) [m/s]
  double to_aim_m{0.0};            //!< d̂ [m]
  double ground_speed_m_s{0.0};    //!< V̂ [m/s]
  double time_to_go_s{0.0};        //!< t_go [s]
  double deck_compensation_m{0.0}; //!< w z_deck [m]
  bool operator==(const GuidanceReference&) const = default;
};

//! What monitor() is told after the sample's command.
struct ApproachObservation {
  bool tracking{false};        //!< the track is tracking (or coasting through a gap)
  bool coupled{false};         //!< the aircraft's last report: coupled
  bool flying_commands{false}; //!< ... and flying a command made after it coupled
  bool on_ground{false};       //!< ... weight on wheels
  double error_m{0.0};         //!< e(n) = r(n) − p(n) [m]
  double position_m{0.0};      //!< p(n) [m]
  double error_rate_m_s{0.0};  //!< że(n) [m/s]
  //! The lateral axis, when tracked: its filtered error of the previous
  //! sample, n − 1 (the two axes' samples of one slot come in either order;
  //! the previous slot's is known to both the tracker and the offline flight).
  bool lateral_known{false};
  double lateral_error_m{0.0};  //!< ze of the lateral track [m] (− the deviation right of the course)
};

struct ApproachGuidanceState {
  std::uint64_t n{0};                //!< samples seen
  double t_s{0.0};                   //!< plan time of the last sample [s]
  double to_aim_m{0.0};              //!< d̂ [m]
  double ground_speed_m_s{0.0};      //!< V̂ [m/s]
  bool flaring{false};
  double flare_start_s{0.0};         //!< t_f [s]
  double flare_tau_s{0.0};           //!< τ [s]
  double flare_height_m{0.0};        //!< h_f [m]
  double flare_offset_m{0.0};        //!< h0 [m]
  ApproachPhase phase{ApproachPhase::kAcquired};
  double phase_since_s{0.0};         //!< plan time of the last phase change [s]
  std::uint64_t transitions{0};
  WaveOffReason waveoff_reason{WaveOffReason::kNone};
  double waveoff_s{0.0};             //!< plan time of the wave-off [s]
  double waveoff_time_to_go_s{0.0};  //!< t_go at the wave-off [s]
  double waveoff_position_m{0.0};    //!< p at the wave-off [m]
  std::uint64_t uncouples{0};
  GuidanceReference last{};
  bool operator==(const ApproachGuidanceState&) const = default;
};

class ApproachGuidance {
 public:
  using Params = ApproachGuidanceParams;
  using State = ApproachGuidanceState;

  ApproachGuidance() : ApproachGuidance(Params{}) {}
  explicit ApproachGuidance(const Params& params);

  void reset() noexcept { state_ = State{}; }

  //! r(n) from the radar's range [m] at plan time t [s], with the deck's
  //! heave [m] and its rate [m/s] predicted for t + dmc_lead_s (0 on a runway).
  GuidanceReference reference(double range_m, double t_s, double deck_m, double deck_rate_m_s) noexcept;
  //! r(n) for a slot without a usable sample: the range filter predicts
  //! (d̂ = d̂ − V̂ Δt), the law is the same.
  GuidanceReference coast_reference(double t_s, double deck_m, double deck_rate_m_s) noexcept;

  //! The phase after sample n's command; returns true when it changed.
  bool monitor(const ApproachObservation& o) noexcept;

  //! A wave-off from outside (the track lost): final, with its reason.
  void wave_off(WaveOffReason reason, double position_m) noexcept;

  //! The reference's altitude at the distance d [m] before any flare: the
  //! intercept altitude or the glide slope, whichever is lower.
  double lock_on_altitude_m(double to_aim_m) const noexcept;

  const State& state() const noexcept { return state_; }
  ApproachPhase phase() const noexcept { return state_.phase; }
  bool finished() const noexcept {
    return state_.phase == ApproachPhase::kWaveOff || state_.phase == ApproachPhase::kTouchdown;
  }
  const Params& params() const noexcept { return params_; }
  const ApproachGeometry& geometry() const noexcept { return geometry_; }

 private:
  void enter(ApproachPhase p) noexcept;
  bool level(double glide_m) const noexcept;
  //! The reference law on the current d̂, V̂.
  GuidanceReference law(double t_s, double deck_m, double deck_rate_m_s) noexcept;

  Params params_;
  ApproachGeometry geometry_;
  State state_{};
};

}  // namespace als
