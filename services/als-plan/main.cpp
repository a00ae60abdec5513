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

#include <cstdio>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "als/cli/cli.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/logging.hpp"
#include "als/plan/plan_publisher.hpp"
#include "als/runtime/wire_json.hpp"

int main(int argc, char** argv) {
  CLI::App app{"als-plan: publish or change an aircraft's approach plan and wait for the tracker to apply it",
               "als-plan"};
  als::cli::add_version(app, "als-plan");
  app.require_subcommand(1);
  std::uint64_t domain = 0;
  als::plan::PlanChange change;
  auto& q = change.request;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--aircraft", change.aircraft_id, "the aircraft id")->required();
  app.add_option("--timeout", change.timeout_s, "give up after this long without the tracker applying it [s]")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--from", q.from_m, "r(0) [m] (default: the aircraft's current reference)");
  app.add_option("--start", q.start_s, "plan time at which the manoeuvre starts [s] (default 0: now)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--revision", change.revision, "the plan's revision (default: one above the highest seen)");
  app.add_option("--lockstep", change.lockstep, "true: ticks by samples only (default: as the plan in force)");
  auto& shard = change.shard;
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
  q.kind = hold->parsed()   ? als::plan::PlanRequest::Kind::kHold
           : step->parsed() ? als::plan::PlanRequest::Kind::kStep
           : ramp->parsed() ? als::plan::PlanRequest::Kind::kRamp
                            : als::plan::PlanRequest::Kind::kGlide;
  als::runtime::setup_logging("als-plan");  // stderr; stdout carries the result as JSON

  try {
    const auto security = als::runtime::SecuritySettings::of(sec.identity, sec.pki_dir, !sec.open, sec.private_key);
    als::dds::Participant p = als::runtime::open_participant(domain, security, "als-plan");
    const auto r = als::plan::publish_plan(p, change);
    if (!r.applied) {
      std::fprintf(stderr,
                   "als-plan: the tracker did not apply revision %llu for aircraft %u within %.1f s (%s; see the "
                   "tracker's log for a rejected plan)\n",
                   static_cast<unsigned long long>(r.plan.revision), change.aircraft_id, change.timeout_s,
                   r.status_seen ? "its status shows another revision" : "no tracker status seen");
      return 1;
    }
    nlohmann::json out = {{"applied", true}, {"after_s", r.after_s}, {"plan", als::runtime::to_json(r.plan)}};
    std::printf("%s\n", out.dump().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-plan: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
