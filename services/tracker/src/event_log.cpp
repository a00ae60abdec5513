#include "als/tracker/event_log.hpp"

#include <spdlog/spdlog.h>

namespace als::tracker {

void EventLog::log(const Event& e) {
  // An aircraft's plan is logged by the pitch axis's core; the lateral one's copy says nothing new.
  if (!axis_.empty() && e.kind == Event::Kind::kPlan) return;
  auto& slot = counts_[static_cast<std::size_t>(e.kind)];
  // An approach has at most seven phases: each change is logged, never throttled.
  if (++slot > kBurst && e.kind != Event::Kind::kApproachPhase) return;
  switch (e.kind) {
    case Event::Kind::kTrackCreated:
      spdlog::info("aircraft {}{}: track created at {:.2f} m", e.aircraft_id, axis_, e.value);
      break;
    case Event::Kind::kTrackDropped:
      spdlog::warn("aircraft {}{}: track dropped after silence (last seq {})", e.aircraft_id, axis_, e.seq);
      break;
    case Event::Kind::kRejected:
      spdlog::warn("aircraft {}{}: sample {} rejected ({}), {} {}", e.aircraft_id, axis_, e.seq,
                   to_string(static_cast<SampleFate>(e.detail)), axis_.empty() ? "altitude" : "lateral deviation", e.value);
      break;
    case Event::Kind::kStateChanged: {
      const auto s = static_cast<TrackState>(e.detail);
      const auto level = s == TrackState::kTracking ? spdlog::level::info : spdlog::level::warn;
      spdlog::log(level, "aircraft {}{}: {} at radar slot {} (after {:.3f} s in the previous state)", e.aircraft_id, axis_,
                  to_string(s), e.seq, e.value);
      break;
    }
    case Event::Kind::kWriteFailed:
      spdlog::error("aircraft {}{}: writing command {} failed", e.aircraft_id, axis_, e.seq);
      break;
    case Event::Kind::kOverrun:
      spdlog::warn("aircraft {}{}: tick overran the period ({:.1f} us)", e.aircraft_id, axis_, e.value / 1e3);
      break;
    case Event::Kind::kTrackRetired:
      spdlog::info("aircraft {}{}: track retired by the radar (last seq {})", e.aircraft_id, axis_, e.seq);
      break;
    case Event::Kind::kPlan:
      spdlog::info("aircraft {}{}: approach plan revision {}", e.aircraft_id, axis_, e.seq);
      break;
    case Event::Kind::kPlanRejected:
      spdlog::error("aircraft {}{}: approach plan revision {} rejected: {}", e.aircraft_id, axis_, e.seq, e.text.data());
      break;
    case Event::Kind::kPlanReplaced:
      spdlog::warn("aircraft {}{}: the plan table is full: its plan replaces aircraft {}'s (no live track, stored "
                   "{:.1f} s ago)", e.aircraft_id, axis_, e.seq, e.value);
      break;
    case Event::Kind::kDisposeRefused:
      spdlog::warn("aircraft {}{}: a dispose from a writer that does not own its radar instance: the track stays",
                   e.aircraft_id, axis_);
      break;
    case Event::Kind::kOwnerChanged:
      spdlog::warn("aircraft {}{}: lost track taken over by another radar writer at seq {}", e.aircraft_id, axis_, e.seq);
      break;
    case Event::Kind::kLedgerReclaimed:
      spdlog::info("aircraft {}{}: takes the ledger of aircraft {} (no track, no plan, silent {:.1f} s); its counts "
                   "stay in the totals", e.aircraft_id, axis_, e.seq, e.value);
      break;
    case Event::Kind::kWriterGone:
      if (e.detail != 0)
        spdlog::warn("aircraft {}{}: its radar writer is gone (no live writer): the lockstep track ends (last seq {})",
                     e.aircraft_id, axis_, e.seq);
      else
        spdlog::warn("aircraft {}{}: its radar writer is gone (no live writer): the track has no owner, the next "
                     "writer's sample takes it", e.aircraft_id, axis_);
      break;
    case Event::Kind::kApproachPhase: {
      const auto phase = static_cast<ApproachPhase>(e.detail);
      if (phase == ApproachPhase::kWaveOff)
        spdlog::warn("aircraft {}{}: approach WAVE-OFF ({}) at radar slot {}, {:.2f} s to go", e.aircraft_id, axis_,
                     to_string(static_cast<WaveOffReason>(e.text[0])), e.seq, e.value);
      else
        spdlog::info("aircraft {}{}: approach {} at radar slot {}, {:.2f} s to go", e.aircraft_id, axis_, to_string(phase),
                     e.seq, e.value);
      break;
    }
  }
}

void EventLog::end_period() {
  static constexpr const char* kNames[Event::kKinds] = {"track created", "track dropped", "sample rejected",
                                                        "state changed", "write failed",  "overrun",
                                                        "plan",          "track retired", "plan rejected",
                                                        "plan replaced", "dispose refused", "owner changed",
                                                        "ledger reclaimed", "approach phase", "writer gone"};
  for (std::size_t k = 0; k < counts_.size(); ++k)
    if (counts_[k] > kBurst && k != static_cast<std::size_t>(Event::Kind::kApproachPhase))
      spdlog::warn("{} more '{}' log messages suppressed{}", counts_[k] - kBurst, kNames[k], axis_);
  counts_.fill(0);
}

}  // namespace als::tracker
