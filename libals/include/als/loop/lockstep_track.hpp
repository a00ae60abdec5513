#pragma once
// One aircraft's track driven by a recorded radar series, as the tracker
// drives it for a lockstep radar: the offline re-run of a recorded approach.
//
// The tracker's rules for one writer's samples, in lockstep
// (services/tracker core.cpp), restated for a single aircraft:
//   - a sample that fails check_measurement before a track exists is dropped;
//   - the first that passes starts the track (start, then the plan, then
//     on_sample on the same sample);
//   - a used sample gives the command that answers it;
//   - a refused sample still marks its slot: the track coasts up to it and
//     the last coasting command is given (only while the plan says lockstep);
//   - a superseded sample gives nothing.
// Ages are zero: a recording's samples are judged on their content, so the
// stale and future checks, which need a receiver's clock, never fire.

#include <cstdint>
#include <optional>

#include "als/loop/aircraft_track.hpp"
#include "als/loop/reference.hpp"

namespace als {

class LockstepTrack {
 public:
  explicit LockstepTrack(const AircraftTrack::Params& params) : params_(params) { params_.validate(); }

  //! A plan for the aircraft, applied to the live track at once.
  void set_plan(const Reference& plan, std::int64_t epoch_seq, bool lockstep) noexcept;
  //! A radar sample; returns its fate and, when it gives one, the command.
  SampleFate on_sample(std::uint64_t seq, double altitude_m, double range_m,
                       std::optional<AircraftTrack::Output>* command) noexcept;

  bool started() const noexcept { return started_; }
  const AircraftTrack& track() const noexcept { return track_; }

 private:
  AircraftTrack::Params params_;
  AircraftTrack track_{params_};
  bool started_{false};
  bool has_plan_{false}, lockstep_{false};
  Reference plan_{};
  std::int64_t epoch_seq_{0};
};

}  // namespace als
