#include "als/plan/plan_publisher.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include <spdlog/spdlog.h>

#include "als/runtime/clock.hpp"
#include "als_dds/topics.hpp"

namespace als::plan {

PlanOutcome publish_plan(const dds::Participant& p, const PlanChange& change) {
  const std::uint32_t aircraft = change.aircraft_id;
  const double timeout_s = change.timeout_s;
  const auto& shard = change.shard;
  dds::Topics topics(p, true);
  // The aircraft's shard's partition (none without shards).
  const auto part = shard.partitions_of(shard.shard_of(aircraft));
  dds::Reader<als_wire_RadarSample> radar(p, topics.radar,
                                               dds::Qos(dds::radar_qos(true)).best_effort().partitions(part));
  dds::Reader<als_wire_PitchCommand> commands(
      p, topics.command, dds::Qos(dds::command_qos()).best_effort().partitions(part));
  dds::Reader<als_wire_ApproachPlan> plans(p, topics.plan, dds::plan_qos().partitions(part));
  dds::Reader<als_wire_TrackerStatus> status(p, topics.status, dds::status_qos());
  dds::Writer<als_wire_ApproachPlan> writer(p, topics.plan,
                                                 dds::Qos(dds::plan_qos()).no_autodispose().partitions(part));

  PlanContext seen;
  bool status_seen = false;
  const auto look = [&] {
    radar.take_loaned([&](const als_wire_RadarSample& s, const dds_sample_info_t& i) {
      if (i.valid_data && s.aircraft_id == aircraft) seen.radar_seq = std::max(seen.radar_seq.value_or(0), s.seq);
    });
    commands.take_loaned([&](const als_wire_PitchCommand& c, const dds_sample_info_t& i) {
      if (i.valid_data && c.aircraft_id == aircraft) seen.reference_m = c.reference_m;
    });
    plans.take_loaned([&](const als_wire_ApproachPlan& pl, const dds_sample_info_t& i) {
      if (i.valid_data && pl.aircraft_id == aircraft && (!seen.plan || pl.revision >= seen.plan->revision))
        seen.plan = pl;
    });
    status.take_loaned([&](const als_wire_TrackerStatus& s, const dds_sample_info_t& i) {
      if (!i.valid_data) return;
      status_seen = true;
      for (std::uint32_t k = 0; k < s.aircraft._length; ++k)
        if (s.aircraft._buffer[k].aircraft_id == aircraft) seen.status_revision = s.aircraft._buffer[k].plan_revision;
    });
  };
  // What the aircraft flies now: its radar slot and reference (a status
  // comes once a period, so wait for one too).
  const std::int64_t t0 = runtime::monotonic_ns();
  const std::int64_t look_until = t0 + to_ns(std::min(timeout_s, 3.0));
  while (runtime::monotonic_ns() < look_until && !(seen.radar_seq && seen.reference_m && status_seen)) {
    look();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  const auto wire = make_plan(make_reference(change.request, seen), aircraft, seen, change.revision, change.lockstep);
  const std::uint64_t rev = wire.revision;
  if (!seen.radar_seq)
    spdlog::warn("aircraft {}: no radar sample seen: the plan's time 0 is radar seq 0", aircraft);
  dds::check(writer.write(wire), "write the approach plan");

  // Applied: the tracker's status names this revision for the aircraft.
  const std::int64_t give_up = t0 + to_ns(timeout_s);
  while (seen.status_revision != rev) {
    if (runtime::monotonic_ns() > give_up) return {false, to_s(runtime::monotonic_ns() - t0), wire, status_seen};
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    look();
  }
  return {true, to_s(runtime::monotonic_ns() - t0), wire, status_seen};
}

}  // namespace als::plan
