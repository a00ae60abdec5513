#pragma once
// The topics of als.idl and the QoS of each, in one place for every program.
//
// | topic               | reliability | history      | durability      | why |
// |---------------------|-------------|--------------|-----------------|-----|
// | als_radar_sample    | reliable*   | keep last 32 | volatile        | lockstep HIL needs every sample; 32 per aircraft (1.6 s at 20 Hz) rides out a stall and a fault run's late and duplicate samples |
// | als_pitch_command   | reliable    | keep last 8  | volatile        | a command is never silently lost; the sim measures each one |
// | als_approach_plan   | reliable    | keep last 1  | transient local | a tracker that starts late still gets the plan |
// | als_tracker_status  | reliable    | keep last 1  | volatile        | monitoring wants the latest only |
// | als_aircraft_truth  | best effort | keep last 1  | volatile        | a view of the test rig; never slows the sim |
// | als_aircraft_report | reliable    | keep last 4  | volatile        | the approach monitor must see a coupling, a tilt, a touchdown |
// | als_aircraft_air_data | best effort | keep last 1 | volatile      | as the truth: a view of the test rig |
// | als_lateral_sample  | as als_radar_sample            | the lateral axis's samples: the radar's, the same rules |
// | als_bank_command    | as als_pitch_command (exclusive) | the lateral axis's commands: the same ownership for hot standby |
// | als_lateral_status  | as als_tracker_status          | the lateral axis's tracks, a TrackerStatus of its own |
//
// * configurable (dds.radar_reliable): a real radar that publishes best
//   effort does not match a reliable reader; a best-effort reader matches both.
//
// | als_pitch_command   | exclusive ownership per aircraft: the strongest live tracker's commands win (hot standby) |
//
// Deadline and liveliness: by default the readers request neither (both stay
// infinite), because a reader that requests a finite one does not match a
// writer that offers none, and another vendor's radar may offer none; the
// tracker then detects silence from the samples themselves (coasting, lost,
// expiry). With dds.peer_lease_s > 0 the readers request that lease and
// deadline, and a dead peer shows in their liveliness status. The periodic
// writers (radar, commands) offer a deadline of 2.5 periods and an automatic
// liveliness lease of dds.offered_lease_s. With dds.shared_memory neither
// side has a deadline: Cyclone's shared-memory transport refuses one.
//
// Why 2.5 and not 2: Cyclone checks an instance's deadline on its event
// thread at a time it set one deadline after a write (a reader: a receipt).
// At a whole number of periods that is the moment of a later write, so at
// 20 Hz the check woke on the writer's CPU exactly when a later command was
// being made and sent. Half a period off, it wakes between samples
// (docs/performance.md). The readers' 3.5 periods likewise.

#include <cstdint>

#include "als.h"
#include "als/units.hpp"
#include "als_dds/dds.hpp"
#include "als_dds/topic_names.hpp"

namespace als::dds {


template <>
struct TopicTraits<als_wire_RadarSample> {
  static constexpr const char* kName = kRadarTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_RadarSample_desc; }
};
template <>
struct TopicTraits<als_wire_PitchCommand> {
  static constexpr const char* kName = kCommandTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_PitchCommand_desc; }
};
template <>
struct TopicTraits<als_wire_ApproachPlan> {
  static constexpr const char* kName = kPlanTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_ApproachPlan_desc; }
};
template <>
struct TopicTraits<als_wire_TrackerStatus> {
  static constexpr const char* kName = kStatusTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_TrackerStatus_desc; }
};
template <>
struct TopicTraits<als_wire_AircraftTruth> {
  static constexpr const char* kName = kTruthTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_AircraftTruth_desc; }
};

template <>
struct TopicTraits<als_wire_AircraftAirData> {
  static constexpr const char* kName = kAirDataTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_AircraftAirData_desc; }
};

template <>
struct TopicTraits<als_wire_LateralSample> {
  static constexpr const char* kName = kLateralTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_LateralSample_desc; }
};

template <>
struct TopicTraits<als_wire_BankCommand> {
  static constexpr const char* kName = kBankTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_BankCommand_desc; }
};

template <>
struct TopicTraits<als_wire_AircraftReport> {
  static constexpr const char* kName = kReportTopic;
  static const dds_topic_descriptor_t* descriptor() noexcept { return &als_wire_AircraftReport_desc; }
};

inline constexpr std::int64_t kMaxBlockingNs = to_ns(0.1);

//! The partitions a monitor reads (a recorder, a console): the default one
//! and every shard's (ShardSettings: "als.shard.K").
inline std::vector<std::string> every_partition() { return {"", "als.shard.*"}; }

inline Qos radar_qos(bool reliable) {
  Qos q;
  if (reliable) q.reliable(kMaxBlockingNs);
  else q.best_effort();
  q.keep_last(32).volatile_durability();
  return q;
}
//! Commands are exclusively owned per aircraft (hot standby: the sim takes
//! each aircraft's commands from the strongest live tracker only). Readers and
//! writers must both be exclusive to match, so every command endpoint uses
//! this, with a strength on the writers.
inline Qos command_qos() {
  return Qos().reliable(kMaxBlockingNs).keep_last(8).volatile_durability().ownership_exclusive(0);
}
inline Qos plan_qos() { return Qos().reliable(kMaxBlockingNs).keep_last(1).transient_local(); }
inline Qos status_qos() { return Qos().reliable(kMaxBlockingNs).keep_last(1).volatile_durability(); }
inline Qos truth_qos() { return Qos().best_effort().keep_last(1).volatile_durability(); }
//! The air data: as the truth, a view that never slows the simulator.
inline Qos air_data_qos() { return truth_qos(); }
inline Qos report_qos() { return Qos().reliable(kMaxBlockingNs).keep_last(4).volatile_durability(); }

//! What a writer of periodic data offers on top of its topic's QoS. Without
//! the deadline (offer_deadline false) Cyclone may carry it over shared
//! memory: its iceoryx transport takes no endpoint with a finite deadline.
inline Qos with_offered_timing(Qos q, double period_s, double lease_s, bool offer_deadline = true) {
  if (offer_deadline) q.deadline(to_ns(2.5 * period_s));
  return q.liveliness_automatic(to_ns(lease_s));
}

//! A tracker's command writer: exclusive with its strength, and the periodic
//! writer's offered deadline and liveliness, so the sim can detect a dead
//! tracker and ownership passes to the standby when the primary dies.
inline Qos command_writer_qos(double period_s, double lease_s, std::int32_t strength, bool offer_deadline = true) {
  return with_offered_timing(command_qos(), period_s, lease_s, offer_deadline).ownership_exclusive(strength);
}

//! What a reader of periodic data that wants to detect a dead peer requests:
//! an automatic liveliness lease of lease_s, and a deadline of 3.5 periods
//! (one more than the writers offer), which passes first: once the lease
//! expires the instance has no live writer, and no deadline is kept for it.
//! lease_s = 0 requests neither, and matches any writer; request_deadline
//! false requests the lease only (shared memory, as above).
inline Qos with_requested_lease(Qos q, double lease_s, double period_s, bool request_deadline = true) {
  if (lease_s <= 0.0) return q;
  if (request_deadline) q.deadline(to_ns(3.5 * period_s));  // off the sample times, as the writers'
  return q.liveliness_automatic(to_ns(lease_s));
}

//! The four topics on one participant.
struct Topics {
  explicit Topics(const Participant& p, bool radar_reliable)
      : radar(p, radar_qos(radar_reliable)), command(p, command_qos()), plan(p, plan_qos()), status(p, status_qos()) {}
  Topic<als_wire_RadarSample> radar;
  Topic<als_wire_PitchCommand> command;
  Topic<als_wire_ApproachPlan> plan;
  Topic<als_wire_TrackerStatus> status;
};

}  // namespace als::dds
