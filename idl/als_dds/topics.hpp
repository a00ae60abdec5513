#pragma once
// The topics of als.idl and the QoS of each, in one place for every program.
//
// | topic               | reliability | history      | durability      | why |
// |---------------------|-------------|--------------|-----------------|-----|
// | als_radar_sample    | reliable*   | keep last 8  | volatile        | lockstep HIL needs every sample; 8 per aircraft rides out a scheduling hiccup |
// | als_pitch_command   | reliable    | keep last 8  | volatile        | a command is never silently lost; the sim measures each one |
// | als_approach_plan   | reliable    | keep last 1  | transient local | a tracker that starts late still gets the plan |
// | als_tracker_status  | reliable    | keep last 1  | volatile        | monitoring wants the latest only |
//
// * configurable (dds.radar_reliable): a real radar that publishes best
//   effort does not match a reliable reader; a best-effort reader matches both.
//
// Deadline and liveliness: the tracker's readers request neither (both stay
// infinite), because a reader that requests a finite one does not match a
// writer that offers none, and another vendor's radar may offer none. The
// tracker detects silence from the samples themselves (its coasting deadline
// and its drop-after-silence). The sim's writers offer a deadline of
// 2 periods and an automatic liveliness lease of 1 s, which any reader
// requesting less strict values (or none) accepts.

#include <cstdint>

#include "als.h"
#include "als_dds/dds.hpp"

namespace als::dds {

inline constexpr const char* kRadarTopic = "als_radar_sample";
inline constexpr const char* kCommandTopic = "als_pitch_command";
inline constexpr const char* kPlanTopic = "als_approach_plan";
inline constexpr const char* kStatusTopic = "als_tracker_status";

inline constexpr std::int64_t kMaxBlockingNs = 100'000'000;  // 100 ms

inline Qos radar_qos(bool reliable) {
  Qos q;
  if (reliable) q.reliable(kMaxBlockingNs);
  else q.best_effort();
  q.keep_last(8).volatile_durability();
  return q;
}
inline Qos command_qos() { return Qos().reliable(kMaxBlockingNs).keep_last(8).volatile_durability(); }
inline Qos plan_qos() { return Qos().reliable(kMaxBlockingNs).keep_last(1).transient_local(); }
inline Qos status_qos() { return Qos().reliable(kMaxBlockingNs).keep_last(1).volatile_durability(); }

//! What a writer of periodic data offers on top of its topic's QoS.
inline Qos with_offered_timing(Qos q, double period_s) {
  return q.deadline(static_cast<std::int64_t>(2.0 * period_s * 1e9)).liveliness_automatic(1'000'000'000);
}

//! The four topics on one participant.
struct Topics {
  explicit Topics(const Participant& p, bool radar_reliable)
      : radar(p, &als_wire_RadarSample_desc, kRadarTopic, radar_qos(radar_reliable)),
        command(p, &als_wire_PitchCommand_desc, kCommandTopic, command_qos()),
        plan(p, &als_wire_ApproachPlan_desc, kPlanTopic, plan_qos()),
        status(p, &als_wire_TrackerStatus_desc, kStatusTopic, status_qos()) {}
  Topic radar, command, plan, status;
};

}  // namespace als::dds
