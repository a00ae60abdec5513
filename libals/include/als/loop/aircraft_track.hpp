#pragma once
// One aircraft's track in the ground station: its GroundController, the
// track state machine, the checks every radar sample passes before it may
// reach a filter, and the ledger that accounts for every sample.
//
// States (after the carrier landing system's lock-on / couple / command):
//
//   acquiring --acquire_samples used--> tracking --deadline passed--> coasting
//   coasting --sample used--> tracking      coasting --lost_after_s--> lost
//   lost --sample within reach of the last used one--> acquiring (re-acquired:
//          the filters restart on it)
//   any --outlier_reacquire_after outliers in a row--> acquiring (re-acquired)
//
// Coasting: the α-β-γ filter's prediction stands in for the sample
// (GroundController::coast), so the command follows the prediction. Lost:
// the filters stop and the command follows the lost policy: hold the last
// command decaying to level flight, δ(k) = δ_lost · e^(−k Δt / τ), or a
// constant wave-off pitch-up command.
//
// Time is the radar's sample clock: slot n is sample seq n. The caller ticks
// coast() once per period without a sample; the track counts slots, so lost
// and expiry are deterministic and need no clock.
//
// A sample's fate, in the order of the checks (the first that applies):
//   non-finite     altitude or range NaN/Inf
//   out-of-range   outside [min, max] altitude, range outside [0, max]
//   stale          older than max_age_s on arrival
//   future         stamped more than max_future_s after its arrival (the
//                  sender's clock is ahead, or the stamp is forged): an age
//                  can be wrong both ways
//   duplicate      seq equal to the last sample received
//   old-sequence   seq below the last sample received (reordered or replayed)
//   superseded     a valid sample whose slot was already coasted over
//   frozen         the same altitude, bit for bit, frozen_after times in a row
//   outlier        innovation outside the gate (below)
//   used           fed to the filters
// Three more are decided before a track exists (the tracker's table):
//   unknown-aircraft, retired, table-full;
// and two by the tracker before the track's own checks:
//   foreign-writer  another writer than the one that owns the aircraft's track
//   sequence-jump   seq further ahead than the time since the last used
//                   sample allows (a forged or corrupt seq would otherwise
//                   make the real radar's samples old-sequence)
//
// Innovation gate. The α-β-γ filter is the steady-state Kalman filter of a
// constant-acceleration target, whose gain α = P/(P + R) for the prediction
// variance P and the measurement variance R = σr². So the innovation
// ν = x − x̂ has variance S = P + R = σr² / (1 − α). A coast of k slots adds
// the drift of an unmodelled vertical acceleration a_max over kΔt. Hence
//
//   |ν| ≤ gate_sigmas · σr / √(1 − α) + ½ a_max ((k + 1) Δt)²
//
// with the predicted position x̂(n) = x̃(m) + (n − m) Δt ṽ(m) from the last
// used slot m, where x̃ and ṽ come from the same α-β-γ equations (eqs 2–6,
// the same gains) run on the used radar altitudes themselves, beside the
// control filter. The control filter runs on the error e = r − x, which a new
// plan or a step's jump in r moves at once while the aircraft has not moved:
// its estimates go through a transient that is not the aircraft's motion. The
// gate's filter never sees r, so no plan can make a genuine sample an
// outlier. It coasts with the track (its prediction stands in) and restarts
// with it.
//
// While acquiring, the filters have no prediction yet: a sample is gated
// against the last used one instead, with the aircraft's largest vertical
// speed added, |x(n) − x(m)| ≤ gate + v_max (n − m) Δt. A lost track gates
// the sample that would re-acquire it the same way, with the slots ticked
// since the last used sample for n − m (the radar's seq may have restarted);
// outlier_reacquire_after outliers in a row re-acquire all the same. The
// first sample of a new track has nothing to be checked against: it passes
// the range checks only.

#include <array>
#include <cstdint>
#include <string_view>

#include "als/loop/ground_controller.hpp"
#include "als/loop/reference.hpp"

namespace als {

enum class TrackState : std::uint8_t { kAcquiring, kTracking, kCoasting, kLost };
std::string_view to_string(TrackState s) noexcept;

enum class SampleFate : std::uint8_t {
  kUsed,
  kSuperseded,
  kNonFinite,
  kOutOfRange,
  kStale,
  kDuplicate,
  kOldSequence,
  kFrozen,
  kOutlier,
  kUnknownAircraft,
  kRetired,
  kTableFull,
  kFuture,
  kForeignWriter,
  kSequenceJump,
};
inline constexpr std::size_t kSampleFates = 15;
std::string_view to_string(SampleFate f) noexcept;
constexpr bool is_rejection(SampleFate f) noexcept { return f != SampleFate::kUsed && f != SampleFate::kSuperseded; }

//! Every sample received for one aircraft, by fate: received = Σ by_fate,
//! i.e. used + superseded + rejected by reason, by construction.
struct SampleLedger {
  std::uint64_t received{0};
  std::array<std::uint64_t, kSampleFates> by_fate{};
  void count(SampleFate f) noexcept {
    ++received;
    ++by_fate[static_cast<std::size_t>(f)];
  }
  std::uint64_t of(SampleFate f) const noexcept { return by_fate[static_cast<std::size_t>(f)]; }
  std::uint64_t rejected() const noexcept;
  bool balanced() const noexcept;
};

//! One radar sample as the track sees it.
struct RadarMeasurement {
  std::uint64_t seq{0};      //!< [-] the radar's sample number (its slot)
  double altitude_m{0.0};    //!< [m]
  double range_m{0.0};       //!< [m]
  double age_s{0.0};         //!< [s] measurement to arrival, as the receiver measured it
};

struct SampleValidation {
  double min_altitude_m{-500.0};   //!< lowest plausible altitude [m]
  double max_altitude_m{20000.0};  //!< highest plausible altitude [m]
  double max_range_m{1.0e6};       //!< farthest plausible range [m]
  double max_age_s{0.5};           //!< older on arrival: stale [s]; 0: no check
  double max_future_s{0.1};        //!< stamped further ahead of arrival: future [s]; 0: no check
  bool operator==(const SampleValidation&) const = default;
  void validate() const;
};

//! The checks that need no track: non-finite, out of range, stale, future.
//! Returns kUsed when the sample passes them.
SampleFate check_measurement(const RadarMeasurement& m, const SampleValidation& v) noexcept;

//! Where a track's reference comes from when its plan is not a Reference of
//! plan time alone (an approach: from the radar's range). Called in slot
//! order, once per slot, on the real-time path: no allocation, no throw.
class ReferenceSource {
 public:
  virtual ~ReferenceSource() = default;
  //! r for slot, with its used sample (nullptr: a coasted slot).
  virtual double reference(std::uint64_t slot, const RadarMeasurement* m) noexcept = 0;
  //! The reference expected at a later slot, for the gate (no state change).
  virtual double predicted(std::uint64_t slot) const noexcept = 0;
};

class AircraftTrack {
 public:
  enum class LostPolicy : std::uint8_t { kHoldDecaying, kWaveOff };

  struct Params {
    GroundController::Params control{};
    SampleValidation validation{};
    std::int64_t acquire_samples{5};              //!< used samples in acquiring before tracking [-], >= 1
    double lost_after_s{1.0};            //!< coasting this long: lost [s] (ACLS disconnects at 2 s)
    double expire_after_s{10.0};         //!< silent this long: the track may be dropped [s], > lost_after_s
    LostPolicy lost_policy{LostPolicy::kHoldDecaying};
    double hold_decay_tau_s{2.0};        //!< τ of the decay to level flight [s], > 0
    double level_pitch_rad{0.0};         //!< the level-flight command the decay ends at [rad]
    double wave_off_pitch_rad{0.0524};   //!< the wave-off command, 3° nose up [rad]
    double radar_sigma_m{0.5};           //!< σr, the radar's altitude noise [m], > 0
    double gate_sigmas{6.0};             //!< the gate in innovation σ [-]; 0: no gating
    double max_unmodelled_accel_m_s2{5.0};  //!< a_max of the gate's coasting term [m/s²]
    std::int64_t outlier_reacquire_after{5};      //!< this many outliers in a row: re-acquire [-], >= 1
    double max_vertical_speed_m_s{20.0};   //!< acquiring: the gate's allowance against the previous sample [m/s]
    std::int64_t frozen_after{5};                 //!< identical altitudes in a row: frozen from this one [-]; 0: off
    bool operator==(const Params&) const = default;
    void validate() const;
  };

  //! What a tick produced.
  struct Output {
    GroundController::Command command{};
    TrackState state{TrackState::kAcquiring};  //!< the state that produced the command
    double reference_m{0.0};                   //!< r(n) [m]
    std::uint64_t slot{0};                     //!< n, the radar slot this command is for
    std::uint64_t answers_seq{0};              //!< the last used sample's seq
  };

  struct Status {
    TrackState state{TrackState::kAcquiring};
    std::uint64_t state_since_slot{0};  //!< slot of the last transition
    std::uint64_t transitions{0};       //!< state changes since start
    std::uint64_t reacquisitions{0};    //!< lost or outlier run → acquiring
    std::uint64_t last_used_seq{0};
    std::uint64_t slot{0};              //!< the filters' current slot
    std::uint64_t coasted_slots{0};     //!< slots since the last used sample
    std::int64_t consecutive_outliers{0};
  };

  AircraftTrack() : AircraftTrack(Params{}) {}
  explicit AircraftTrack(const Params& params);  //!< validates params (throws ParameterError)

  //! A new track on its first valid sample (check_measurement passed).
  void start(const RadarMeasurement& first) noexcept;
  void set_plan(const Reference& plan, std::int64_t epoch_seq) noexcept;
  //! The reference from source instead of the plan (nullptr: the plan's
  //! again). Not owned; it must outlive the track's use of it.
  void set_reference_source(ReferenceSource* source) noexcept { source_ = source; }

  //! A sample that passed check_measurement. Returns its fate; when kUsed,
  //! *out holds the command that answers it.
  SampleFate on_sample(const RadarMeasurement& m, Output* out) noexcept;
  //! One period without a sample: the coasting or lost command.
  Output coast() noexcept;
  //! Lost only: the slots up to slot pass without a command, at once (the
  //! filters stand still while lost; the decay of the lost command runs on).
  void pass_lost(std::uint64_t slot) noexcept;

  bool expired() const noexcept { return static_cast<double>(silent_slots_) * dt_s_ >= params_.expire_after_s; }
  const Status& status() const noexcept { return status_; }
  const GroundController& controller() const noexcept { return controller_; }
  const Params& params() const noexcept { return params_; }
  //! The plan's r at slot (or the source's prediction).
  double reference_at(std::uint64_t slot) const noexcept;
  //! The current gate half-width [m] for a sample k slots after the last used one.
  double gate_m(std::uint64_t slots_ahead) const noexcept;

 private:
  void restart(const RadarMeasurement& m) noexcept;
  void enter(TrackState s) noexcept;
  Output use(const RadarMeasurement& m) noexcept;
  double predicted_position_m(std::uint64_t slot) const noexcept;

  Params params_;
  double dt_s_;
  GroundController controller_;
  AlphaBetaGammaFilter motion_;       //!< the gate's: the used altitudes themselves (x̃, ṽ)
  //! r for slot as the filters step it: the source's, or the plan's.
  double step_reference(std::uint64_t slot, const RadarMeasurement* m) noexcept {
    return source_ != nullptr ? source_->reference(slot, m) : reference_at(slot);
  }

  Reference plan_{};
  bool has_plan_{false};
  ReferenceSource* source_{nullptr};
  double hold_altitude_m_{0.0};
  std::int64_t epoch_seq_{0};
  Status status_{};
  std::int64_t used_in_acquisition_{0};

  std::uint64_t silent_slots_{0};     //!< slots since any used sample (lost ones too)
  std::uint64_t last_received_seq_{0};
  bool received_any_{false};
  double last_altitude_m_{0.0};
  double last_used_altitude_m_{0.0};
  std::int64_t same_altitude_count_{0};
  bool have_slot_{false};             //!< a sample has been used since start()
  double lost_cmd_rad_{0.0};          //!< the command when the track was lost
  double last_cmd_rad_{0.0};
  std::uint64_t lost_ticks_{0};
};

}  // namespace als
