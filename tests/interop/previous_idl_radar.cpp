// A radar adapter built from the previous als.idl (tests/interop/previous/,
// the contract as it was before the lateral axis's topics): Cyclone DDS's C
// API and idlc's C types of that file alone, as an adapter deployed before
// the change was built. It flies libals' step scenario with als-tracker in
// lockstep, checks every pitch command bit for bit against a GroundController
// run here, and retires its instance. The new tracker must serve it as
// before: the lateral axis is topics it never sees.
//
//   previous_idl_radar DOMAIN SAMPLES
//
// CYCLONEDDS_URI names the loopback-only config (the test sets it).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <dds/dds.h>

#include "als.h"  // generated from tests/interop/previous/als.idl
#include "als/loop/closed_loop.hpp"
#include "als/loop/ground_controller.hpp"

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "previous_idl_radar: FAIL: %s\n", what.c_str());
  std::exit(1);
}

dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) fail(std::string(what) + ": " + dds_strretcode(e));
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: previous_idl_radar DOMAIN SAMPLES\n");
    return 2;
  }
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  const int samples = std::atoi(argv[2]);
  constexpr std::uint32_t kAircraft = 43;

  const dds_entity_t p = check(dds_create_participant(domain, nullptr, nullptr), "participant");
  // The QoS of idl/als_dds/topics.hpp, as an adapter would copy it from docs/dds.md.
  dds_qos_t* radar_q = dds_create_qos();
  dds_qset_reliability(radar_q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(radar_q, DDS_HISTORY_KEEP_LAST, 32);
  dds_qos_t* command_q = dds_create_qos();
  dds_qset_reliability(command_q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(command_q, DDS_HISTORY_KEEP_LAST, 8);
  dds_qset_ownership(command_q, DDS_OWNERSHIP_EXCLUSIVE);
  dds_qos_t* plan_q = dds_create_qos();
  dds_qset_reliability(plan_q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(plan_q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(plan_q, DDS_DURABILITY_TRANSIENT_LOCAL);

  const dds_entity_t radar_t =
      check(dds_create_topic(p, &als_wire_RadarSample_desc, "als_radar_sample", radar_q, nullptr), "radar topic");
  const dds_entity_t command_t =
      check(dds_create_topic(p, &als_wire_PitchCommand_desc, "als_pitch_command", command_q, nullptr), "command topic");
  const dds_entity_t plan_t =
      check(dds_create_topic(p, &als_wire_ApproachPlan_desc, "als_approach_plan", plan_q, nullptr), "plan topic");
  const dds_entity_t radar_w = check(dds_create_writer(p, radar_t, radar_q, nullptr), "radar writer");
  const dds_entity_t plan_w = check(dds_create_writer(p, plan_t, plan_q, nullptr), "plan writer");
  const dds_entity_t command_r = check(dds_create_reader(p, command_t, command_q, nullptr), "command reader");

  // Discovery: the tracker's radar and plan readers and its command writer.
  const std::int64_t give_up = now_ns() + 30'000'000'000;
  for (;;) {
    dds_publication_matched_status_t rm{}, pm{};
    dds_subscription_matched_status_t cm{};
    dds_get_publication_matched_status(radar_w, &rm);
    dds_get_publication_matched_status(plan_w, &pm);
    dds_get_subscription_matched_status(command_r, &cm);
    if (rm.current_count > 0 && pm.current_count > 0 && cm.current_count > 0) break;
    if (now_ns() > give_up) fail("no tracker discovered within 30 s");
    dds_sleepfor(DDS_MSECS(10));
  }
  std::printf("previous_idl_radar: discovered als-tracker\n");

  als::ClosedLoop::Params base;
  const auto loop = als::make_scenario(als::Scenario::kStep, base, als::ScenarioParams{});
  als::SimulatedAircraft world(loop.world());
  als::GroundController expected(loop.ground);

  als_wire_ApproachPlan plan{};
  plan.aircraft_id = kAircraft;
  plan.revision = 1;
  plan.kind = als_wire_PLAN_STEP;
  plan.step_height_m = loop.reference.step_height_m;
  plan.lockstep = true;
  check(dds_write(plan_w, &plan), "write the plan");
  if (dds_wait_for_acks(plan_w, DDS_SECS(20)) != DDS_RETCODE_OK) fail("the tracker did not acknowledge the plan");

  const dds_entity_t ws = dds_create_waitset(p);
  const dds_entity_t ready = dds_create_readcondition(command_r, DDS_ANY_STATE);
  dds_waitset_attach(ws, ready, 0);
  int answered = 0;
  for (int n = 0; n < samples; ++n) {
    const auto m = world.measure();
    if (n == 0) expected.reset(m.measured_m);
    als_wire_RadarSample s{};
    s.aircraft_id = kAircraft;
    s.seq = static_cast<std::uint64_t>(n);
    s.measured_at_ns = now_ns();
    s.altitude_m = m.measured_m;
    s.range_m = 10000.0;
    check(dds_write(radar_w, &s), "write a radar sample");
    const auto want = expected.step(m.measured_m, m.reference_m);

    als_wire_PitchCommand c{};
    bool got = false;
    const std::int64_t deadline = now_ns() + 5'000'000'000;
    while (!got) {
      dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
      void* buf[1] = {&c};
      dds_sample_info_t info;
      while (!got && dds_take(command_r, buf, &info, 1, 1) > 0)
        got = info.valid_data && c.aircraft_id == kAircraft && c.answers_seq == static_cast<std::uint64_t>(n);
      if (!got && now_ns() > deadline) fail("no pitch command for sample " + std::to_string(n) + " within 5 s");
    }
    if (c.answers_measured_at_ns != s.measured_at_ns) fail("measured_at_ns not echoed at sample " + std::to_string(n));
    if (c.pitch_cmd_rad != want.pitch_cmd_rad || c.error_m != want.error_m || c.ze_m != want.ze_m ||
        c.reference_m != m.reference_m)
      fail("command " + std::to_string(n) + " differs from libals: " + std::to_string(c.pitch_cmd_rad) + " vs " +
           std::to_string(want.pitch_cmd_rad));
    world.fly(c.pitch_cmd_rad);
    ++answered;
  }
  std::printf("previous_idl_radar: %d radar samples published, %d pitch commands received, all equal to libals "
              "bit for bit\n", samples, answered);
  als_wire_RadarSample last{};
  last.aircraft_id = kAircraft;
  last.seq = static_cast<std::uint64_t>(samples);
  dds_writedispose(radar_w, &last);
  dds_wait_for_acks(radar_w, DDS_SECS(2));
  dds_delete_qos(radar_q);
  dds_delete_qos(command_q);
  dds_delete_qos(plan_q);
  dds_delete(p);
  return 0;
}
