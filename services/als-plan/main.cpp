// als-plan: publishes or changes an aircraft's approach plan r(t) and waits
// until the tracker reports it in force (its status carries the plan
// revision of each aircraft). As the operator identity.
//
//   als-plan --aircraft 1 hold --altitude 300
//   als-plan --aircraft 1 step --height 20          # from the current reference, now
//   als-plan --aircraft 1 ramp --rate -3 --to 100
//   als-plan --aircraft 1 glide --angle 3 --speed 57 --to 15
//
// The plan starts at the aircraft's next radar sample (plan time 0), from
// its current reference unless --from says otherwise; the revision is one
// above the highest the tracker or the plan topic has. A glide is a ramp
// at −speed·tan(angle) down to --to.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "als/cli/cli.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/logging.hpp"
#include "als/runtime/wire_json.hpp"
#include "als/runtime/plan_request.hpp"
#include "als_dds/topics.hpp"

int main(int argc, char** argv) {
  CLI::App app{"als-plan: publish or change an aircraft's approach plan and wait for the tracker to apply it",
               "als-plan"};
  als::cli::add_version(app, "als-plan");
  app.require_subcommand(1);
  std::uint64_t domain = 0;
  std::uint32_t aircraft = 0;
  double timeout_s = 10.0;
  std::optional<bool> lockstep;
  std::optional<std::uint64_t> revision;
  als::runtime::PlanRequest q;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--aircraft", aircraft, "the aircraft id")->required();
  app.add_option("--timeout", timeout_s, "give up after this long without the tracker applying it [s]")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--from", q.from_m, "r(0) [m] (default: the aircraft's current reference)");
  app.add_option("--start", q.start_s, "plan time at which the manoeuvre starts [s] (default 0: now)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--revision", revision, "the plan's revision (default: one above the highest seen)");
  app.add_option("--lockstep", lockstep, "true: ticks by samples only (default: as the plan in force)");
  als::runtime::ShardSettings shard;
  app.add_option("--shards", shard.count, "the fleet's shard.count: the plan goes to the aircraft's shard")
      ->check(CLI::Range(1, 1024));
  app.add_option("--shard-by", shard.by, "the fleet's shard.by (range or hash)")->check(CLI::IsMember({"range", "hash"}));
  app.add_option("--shard-range-size", shard.range_size, "the fleet's shard.range_size")->check(CLI::Range(1, 1 << 30));
  als::cli::SecurityOptions sec;
  als::cli::add_security_options(app, sec, "operator");
  auto* hold = app.add_subcommand("hold", "r = altitude");
  hold->add_option("--altitude", q.altitude_m, "[m] (default: the current reference)");
  auto* step = app.add_subcommand("step", "r = from + height, from --start");
  step->add_option("--height", q.height_m, "[m]")->required();
  auto* ramp = app.add_subcommand("ramp", "r = from + rate (t − start), stopped at --to");
  ramp->add_option("--rate", q.rate_m_s, "[m/s] (negative: descent)")->required();
  ramp->add_option("--to", q.to_m, "[m] where the ramp stops (default: it does not)");
  auto* glide = app.add_subcommand("glide", "a glide slope: a ramp at −speed·tan(angle), down to --to");
  glide->add_option("--angle", q.angle_deg, "glide slope [deg] (default 3)")->check(CLI::Range(0.1, 30.0));
  glide->add_option("--speed", q.speed_m_s, "ground speed [m/s] (default 57)")->check(CLI::Range(1.0, 500.0));
  glide->add_option("--to", q.to_m, "[m] where the descent stops (default 15)");
  if (const auto rc = als::cli::parse(app, argc, argv)) return *rc;
  q.kind = hold->parsed()   ? als::runtime::PlanRequest::Kind::kHold
           : step->parsed() ? als::runtime::PlanRequest::Kind::kStep
           : ramp->parsed() ? als::runtime::PlanRequest::Kind::kRamp
                            : als::runtime::PlanRequest::Kind::kGlide;
  als::runtime::setup_logging("als-plan");  // stderr; stdout carries the result as JSON

  try {
    const auto security = als::runtime::SecuritySettings::of(sec.identity, sec.pki_dir, !sec.open, sec.private_key);
    als::dds::Participant p = als::runtime::open_participant(domain, security, "als-plan");
    als::dds::Topics topics(p, true);
    // The aircraft's shard's partition (none without shards).
    const auto part = shard.partitions_of(shard.shard_of(aircraft));
    als::dds::Reader<als_wire_RadarSample> radar(p, topics.radar,
                                                 als::dds::Qos(als::dds::radar_qos(true)).best_effort().partitions(part));
    als::dds::Reader<als_wire_PitchCommand> commands(
        p, topics.command, als::dds::Qos(als::dds::command_qos()).best_effort().partitions(part));
    als::dds::Reader<als_wire_ApproachPlan> plans(p, topics.plan, als::dds::plan_qos().partitions(part));
    als::dds::Reader<als_wire_TrackerStatus> status(p, topics.status, als::dds::status_qos());
    als::dds::Writer<als_wire_ApproachPlan> writer(p, topics.plan,
                                                   als::dds::Qos(als::dds::plan_qos()).no_autodispose().partitions(part));

    als::runtime::PlanContext seen;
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
    const std::int64_t t0 = als::runtime::monotonic_ns();
    const std::int64_t look_until = t0 + als::to_ns(std::min(timeout_s, 3.0));
    while (als::runtime::monotonic_ns() < look_until && !(seen.radar_seq && seen.reference_m && status_seen)) {
      look();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }

    const auto wire = als::runtime::make_plan(als::runtime::make_reference(q, seen), aircraft, seen, revision, lockstep);
    const std::uint64_t rev = wire.revision;
    if (!seen.radar_seq)
      spdlog::warn("aircraft {}: no radar sample seen: the plan's time 0 is radar seq 0", aircraft);
    als::dds::check(writer.write(wire), "write the approach plan");

    // Applied: the tracker's status names this revision for the aircraft.
    const std::int64_t give_up = t0 + als::to_ns(timeout_s);
    while (seen.status_revision != rev) {
      if (als::runtime::monotonic_ns() > give_up) {
        std::fprintf(stderr,
                     "als-plan: the tracker did not apply revision %llu for aircraft %u within %.1f s (%s; see the "
                     "tracker's log for a rejected plan)\n",
                     static_cast<unsigned long long>(rev), aircraft, timeout_s,
                     status_seen ? "its status shows another revision" : "no tracker status seen");
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      look();
    }
    nlohmann::json out = {{"applied", true},
                          {"after_s", als::to_s(als::runtime::monotonic_ns() - t0)},
                          {"plan", als::runtime::to_json(wire)}};
    std::printf("%s\n", out.dump().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-plan: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
