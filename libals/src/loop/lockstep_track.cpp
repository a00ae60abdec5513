#include "als/loop/lockstep_track.hpp"

namespace als {

void LockstepTrack::set_plan(const Reference& plan, std::int64_t epoch_seq, bool lockstep) noexcept {
  plan_ = plan;
  epoch_seq_ = epoch_seq;
  lockstep_ = lockstep;
  has_plan_ = true;
  if (started_) track_.set_plan(plan_, epoch_seq_);
}

SampleFate LockstepTrack::on_sample(std::uint64_t seq, double altitude_m, double range_m,
                                    std::optional<AircraftTrack::Output>* command) noexcept {
  command->reset();
  const RadarMeasurement m{seq, altitude_m, range_m, 0.0};
  SampleFate fate = check_measurement(m, params_.validation);
  if (fate == SampleFate::kUsed) {
    if (!started_) {
      track_ = AircraftTrack(params_);
      track_.start(m);
      if (has_plan_) track_.set_plan(plan_, epoch_seq_);
      started_ = true;
    }
    AircraftTrack::Output out;
    fate = track_.on_sample(m, &out);
    if (fate == SampleFate::kUsed) {
      *command = out;
      return fate;
    }
  }
  if (started_ && lockstep_ && is_rejection(fate) && seq > track_.status().slot) {
    AircraftTrack::Output o;
    while (track_.status().slot < seq) o = track_.coast();
    *command = o;
  }
  return fate;
}

}  // namespace als
