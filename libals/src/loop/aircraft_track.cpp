#include "als/loop/aircraft_track.hpp"

#include <algorithm>
#include <cmath>

#include "als/blocks/parameter_error.hpp"

namespace als {

std::string_view to_string(TrackState s) noexcept {
  switch (s) {
    case TrackState::kAcquiring: return "acquiring";
    case TrackState::kTracking: return "tracking";
    case TrackState::kCoasting: return "coasting";
    case TrackState::kLost: return "lost";
  }
  return "?";
}

std::string_view to_string(SampleFate f) noexcept {
  switch (f) {
    case SampleFate::kUsed: return "used";
    case SampleFate::kSuperseded: return "superseded";
    case SampleFate::kNonFinite: return "non-finite";
    case SampleFate::kOutOfRange: return "out-of-range";
    case SampleFate::kStale: return "stale";
    case SampleFate::kDuplicate: return "duplicate";
    case SampleFate::kOldSequence: return "old-sequence";
    case SampleFate::kFrozen: return "frozen";
    case SampleFate::kOutlier: return "outlier";
    case SampleFate::kUnknownAircraft: return "unknown-aircraft";
    case SampleFate::kRetired: return "retired";
    case SampleFate::kTableFull: return "table-full";
    case SampleFate::kFuture: return "future";
    case SampleFate::kForeignWriter: return "foreign-writer";
    case SampleFate::kSequenceJump: return "sequence-jump";
  }
  return "?";
}

std::uint64_t SampleLedger::rejected() const noexcept {
  std::uint64_t n = 0;
  for (std::size_t k = 0; k < kSampleFates; ++k)
    if (is_rejection(static_cast<SampleFate>(k))) n += by_fate[k];
  return n;
}

bool SampleLedger::balanced() const noexcept {
  return received == of(SampleFate::kUsed) + of(SampleFate::kSuperseded) + rejected();
}

void SampleValidation::validate() const {
  require_closed("min_altitude_m", min_altitude_m, -1e5, 1e5);
  require_open("max_altitude_m", max_altitude_m, min_altitude_m, 1e6);
  require_open("max_range_m", max_range_m, 0.0, 1e9);
  require_closed("max_age_s", max_age_s, 0.0, 3600.0);
  require_closed("max_future_s", max_future_s, 0.0, 3600.0);
}

SampleFate check_measurement(const RadarMeasurement& m, const SampleValidation& v) noexcept {
  if (!std::isfinite(m.altitude_m) || !std::isfinite(m.range_m)) return SampleFate::kNonFinite;
  if (!(m.altitude_m >= v.min_altitude_m && m.altitude_m <= v.max_altitude_m && m.range_m >= 0.0 &&
        m.range_m <= v.max_range_m))
    return SampleFate::kOutOfRange;
  if (v.max_age_s > 0.0 && !(m.age_s <= v.max_age_s)) return SampleFate::kStale;
  if (v.max_future_s > 0.0 && !(m.age_s >= -v.max_future_s)) return SampleFate::kFuture;
  return SampleFate::kUsed;
}

void AircraftTrack::Params::validate() const {
  control.validate();
  validation.validate();
  require_closed("acquire_samples", static_cast<double>(acquire_samples), 1, 1000);
  require_open_closed("lost_after_s", lost_after_s, 0.0, 60.0);
  require_open_closed("expire_after_s", expire_after_s, lost_after_s, 3600.0);
  require_open_closed("hold_decay_tau_s", hold_decay_tau_s, 0.0, 600.0);
  require_closed("level_pitch_rad", level_pitch_rad, -0.5, 0.5);
  require_closed("wave_off_pitch_rad", wave_off_pitch_rad, -0.5, 0.5);
  require_open_closed("radar_sigma_m", radar_sigma_m, 0.0, 1e4);
  require_closed("gate_sigmas", gate_sigmas, 0.0, 1e3);
  require_closed("max_unmodelled_accel_m_s2", max_unmodelled_accel_m_s2, 0.0, 1e3);
  require_closed("outlier_reacquire_after", static_cast<double>(outlier_reacquire_after), 1, 1e6);
  require_closed("max_vertical_speed_m_s", max_vertical_speed_m_s, 0.0, 1e4);
  if (frozen_after == 1) throw ParameterError("frozen_after", 1, "0 (off) or >= 2: one value cannot be frozen");
  require_closed("frozen_after", static_cast<double>(frozen_after), 0, 1e6);
  // The gate divides by √(1 − α): it needs α < 1.
  if (gate_sigmas > 0.0) require_open("control.tracker.alpha (with gating)", control.tracker.alpha, 0.0, 1.0);
}

AircraftTrack::AircraftTrack(const Params& params)
    : params_((params.validate(), params)),
      dt_s_(params.control.dt_s),
      controller_(params.control),
      motion_(params.control.tracker, params.control.dt_s) {}

void AircraftTrack::start(const RadarMeasurement& first) noexcept {
  status_ = Status{};
  received_any_ = false;
  same_altitude_count_ = 0;
  hold_altitude_m_ = first.altitude_m;  // until a plan arrives: hold the altitude of acquisition
  restart(first);
  status_.transitions = 0;
}

void AircraftTrack::set_plan(const Reference& plan, std::int64_t epoch_seq) noexcept {
  plan_ = plan;
  epoch_seq_ = epoch_seq;
  has_plan_ = true;
}

void AircraftTrack::restart(const RadarMeasurement& m) noexcept {
  controller_.reset(m.altitude_m);
  AlphaBetaGammaFilter::State at{};
  at.ze_m = m.altitude_m;  // at rest where it was seen
  motion_.reset(at);
  used_in_acquisition_ = 0;
  have_slot_ = false;
  status_.coasted_slots = 0;
  status_.consecutive_outliers = 0;
  silent_slots_ = 0;
  enter(TrackState::kAcquiring);
}

void AircraftTrack::enter(TrackState s) noexcept {
  if (s == status_.state) return;
  status_.state = s;
  status_.state_since_slot = status_.slot;
  ++status_.transitions;
}

double AircraftTrack::reference_at(std::uint64_t slot) const noexcept {
  if (source_ != nullptr) return source_->predicted(slot);
  if (!has_plan_) return hold_altitude_m_;
  // Plan time is the radar's sample clock (als.idl, ApproachPlan).
  return plan_.at(static_cast<double>(static_cast<std::int64_t>(slot) - epoch_seq_) * dt_s_);
}

double AircraftTrack::gate_m(std::uint64_t slots_ahead) const noexcept {
  const double horizon_s = static_cast<double>(slots_ahead + 1) * dt_s_;
  return params_.gate_sigmas * params_.radar_sigma_m / std::sqrt(1.0 - params_.control.tracker.alpha) +
         0.5 * params_.max_unmodelled_accel_m_s2 * horizon_s * horizon_s;
}

double AircraftTrack::predicted_position_m(std::uint64_t slot) const noexcept {
  const auto& f = motion_.state();
  const double ahead_s = static_cast<double>(slot - status_.slot) * dt_s_;
  return f.ze_m + ahead_s * f.ze_rate_m_s;  // eq 2 over (slot − m) periods, on the altitude itself
}

SampleFate AircraftTrack::on_sample(const RadarMeasurement& m, Output* out) noexcept {
  const bool lost = status_.state == TrackState::kLost;
  // In lost, any sequence re-acquires: the radar may have restarted.
  if (received_any_ && !lost) {
    if (m.seq == last_received_seq_) return SampleFate::kDuplicate;
    if (m.seq < last_received_seq_) return SampleFate::kOldSequence;
  }
  received_any_ = true;
  last_received_seq_ = m.seq;
  if (!lost && have_slot_ && m.seq <= status_.slot) return SampleFate::kSuperseded;
  same_altitude_count_ = (same_altitude_count_ > 0 && m.altitude_m == last_altitude_m_) ? same_altitude_count_ + 1 : 1;
  last_altitude_m_ = m.altitude_m;
  if (params_.frozen_after > 0 && same_altitude_count_ >= params_.frozen_after) return SampleFate::kFrozen;
  if (lost) {
    // The filters have nothing to predict with, but the last used sample is
    // still there: a sample farther from it than the aircraft can have
    // flown since is an outlier. A run of them is the aircraft (or the last
    // used sample was the bad one): follow it.
    if (params_.gate_sigmas > 0.0) {
      const double allowance =
          gate_m(0) + params_.max_vertical_speed_m_s * static_cast<double>(silent_slots_ + 1) * dt_s_;
      if (!(std::abs(m.altitude_m - last_used_altitude_m_) <= allowance) &&
          ++status_.consecutive_outliers < params_.outlier_reacquire_after)
        return SampleFate::kOutlier;
    }
    restart(m);
    ++status_.reacquisitions;
  } else if (have_slot_ && params_.gate_sigmas > 0.0) {
    const std::uint64_t ahead = m.seq - status_.last_used_seq - 1;
    const bool acquiring = status_.state == TrackState::kAcquiring;
    const double innovation = acquiring ? m.altitude_m - last_used_altitude_m_ : m.altitude_m - predicted_position_m(m.seq);
    const double gate = acquiring ? gate_m(ahead) + params_.max_vertical_speed_m_s * static_cast<double>(ahead + 1) * dt_s_
                                  : gate_m(ahead);
    if (!(std::abs(innovation) <= gate)) {
      if (++status_.consecutive_outliers < params_.outlier_reacquire_after) return SampleFate::kOutlier;
      // A run of "outliers" is the aircraft, not the radar: follow it.
      restart(m);
      ++status_.reacquisitions;
    }
  }
  const Output o = use(m);
  if (out != nullptr) *out = o;
  return SampleFate::kUsed;
}

AircraftTrack::Output AircraftTrack::use(const RadarMeasurement& m) noexcept {
  if (have_slot_ && m.seq > status_.slot + 1) {
    // Slots the radar skipped: coast through them (no command: they are
    // past), so the filters' time stays the radar's. A gap longer than
    // lost_after_s restarts the filters on this sample instead.
    const std::uint64_t gap = m.seq - status_.slot - 1;
    if (static_cast<double>(gap) * dt_s_ >= params_.lost_after_s) {
      restart(m);
      ++status_.reacquisitions;
    } else {
      for (std::uint64_t s = status_.slot + 1; s < m.seq; ++s) {
        controller_.coast(step_reference(s, nullptr));
        motion_.step(motion_.predicted_error_m());
      }
    }
  }
  Output o;
  o.slot = m.seq;
  o.reference_m = step_reference(m.seq, &m);
  o.command = controller_.step(m.altitude_m, o.reference_m);
  motion_.step(m.altitude_m);
  o.answers_seq = m.seq;
  last_used_altitude_m_ = m.altitude_m;
  status_.slot = m.seq;
  status_.last_used_seq = m.seq;
  status_.coasted_slots = 0;
  status_.consecutive_outliers = 0;
  have_slot_ = true;
  silent_slots_ = 0;
  if (status_.state == TrackState::kAcquiring) {
    if (++used_in_acquisition_ > params_.acquire_samples) enter(TrackState::kTracking);
  } else {
    enter(TrackState::kTracking);
  }
  o.state = status_.state;
  last_cmd_rad_ = o.command.pitch_cmd_rad;
  return o;
}

void AircraftTrack::pass_lost(std::uint64_t slot) noexcept {
  if (status_.state != TrackState::kLost || slot <= status_.slot) return;
  // Counts held below 2^62: a forged seq near 2^64 cannot wrap them.
  constexpr std::uint64_t kCap = std::uint64_t{1} << 62;
  const std::uint64_t n = std::min(slot - status_.slot, kCap);
  status_.slot = slot;
  silent_slots_ = std::min(silent_slots_ + n, kCap);
  lost_ticks_ = std::min(lost_ticks_ + n, kCap);
}

AircraftTrack::Output AircraftTrack::coast() noexcept {
  ++status_.slot;
  ++silent_slots_;
  Output o;
  o.slot = status_.slot;
  o.reference_m = step_reference(status_.slot, nullptr);
  o.answers_seq = status_.last_used_seq;
  if (status_.state != TrackState::kLost) {
    ++status_.coasted_slots;
    if (static_cast<double>(status_.coasted_slots) * dt_s_ < params_.lost_after_s) {
      enter(TrackState::kCoasting);
      o.command = controller_.coast(o.reference_m);
      motion_.step(motion_.predicted_error_m());
      o.state = status_.state;
      last_cmd_rad_ = o.command.pitch_cmd_rad;
      return o;
    }
    enter(TrackState::kLost);
    lost_cmd_rad_ = last_cmd_rad_;
    lost_ticks_ = 0;
  }
  // Lost: the filters stand still; the policy makes the command.
  const double k = static_cast<double>(lost_ticks_++);
  o.command.pitch_cmd_rad =
      params_.lost_policy == LostPolicy::kWaveOff
          ? params_.wave_off_pitch_rad
          : params_.level_pitch_rad +
                (lost_cmd_rad_ - params_.level_pitch_rad) * std::exp(-k * dt_s_ / params_.hold_decay_tau_s);
  o.state = TrackState::kLost;
  return o;
}

}  // namespace als
