// als-study recording: the analysis of a recorded approach (als-record).
//
// Per aircraft: the recorded commands' figures (costs, error and command
// statistics, commands by track state), the sample fates the tracker
// reported, and a re-run: the tracker's own core (TrackerCore) fed the
// recorded plans, radar samples and disposes in their order of reception,
// on a manual clock at each message's recorded time, with this
// configuration's sections of the tracker (the same keys as als-tracker's),
// compared command by command with the recording. The re-run is what
// als-replay gets from a tracker started with the same --set: the same
// report, without DDS. A real-time recording is re-run with its deadlines
// (the recorded times release the coasting ticks), a lockstep one by its
// samples alone.
//
// Ages are zero: a recording's samples are judged on their content, so the
// stale and future checks, which need a receiver's clock, never fire. Every
// sample comes from one writer, as a replay's do.
//
// A recording with the lateral axis re-runs it too, in the tracker's second
// core (its lateral samples, each plan as lateral_plan_of makes it): the
// report's "lateral" compares its bank commands with the recorded ones.

#include <fstream>
#include <map>
#include <memory>

#include "als/io/text_file.hpp"
#include "als/record/approach.hpp"
#include "als/runtime/wire_plan.hpp"
#include "als/tracker/core.hpp"
#include "als/tracker/core_config.hpp"
#include "als/tracker/wire.hpp"
#include "study.hpp"

namespace als::study {

namespace {

class RecordedClock final : public tracker::Clock {
 public:
  std::int64_t now_ns() const noexcept override { return now; }
  std::int64_t now{0};
};

// The core's commands, per aircraft, on the wire as the tracker sends them.
class CollectingSink final : public tracker::CommandSink {
 public:
  bool send(const tracker::Command& c) noexcept override {
    commands[c.aircraft_id].push_back(tracker::to_wire(c));
    return true;
  }
  bool send_final(const tracker::Command& c) noexcept override { return send(c); }
  std::map<std::uint32_t, std::vector<als_wire_PitchCommand>> commands;
};

struct Rerun {
  std::map<std::uint32_t, std::vector<als_wire_PitchCommand>> commands;
  std::map<std::uint32_t, SampleLedger> fates;
  //! The lateral axis's core: its bank commands (in pitch_form) and fates.
  std::map<std::uint32_t, std::vector<als_wire_PitchCommand>> bank_commands;
  std::map<std::uint32_t, SampleLedger> lateral_fates;
};

//! Both axes' cores, as the tracker runs them (dds_tracker.cpp): each plan
//! to both (the lateral core's as lateral_plan_of), each axis's samples and
//! disposes to its own.
Rerun rerun(const record::Recording& r, const tracker::CoreSettings& settings,
            const tracker::CoreSettings& lateral_settings) {
  RecordedClock clock;
  CollectingSink sink, lateral_sink;
  tracker::TrackerCore core(settings, sink, clock);
  tracker::LateralFeed feed(lateral_sink, core);  // as the tracker wires its two cores
  tracker::TrackerCore lateral(lateral_settings, feed, clock);
  for (const auto& e : r.events) {
    clock.now = static_cast<std::int64_t>(e.log_time_ns);
    core.coast_due(clock.now);  // what the deadlines released before this message
    lateral.coast_due(clock.now);
    const std::uint32_t id = e.aircraft_id();
    if (e.kind == record::PlayEvent::Kind::kPlan) {
      const auto plan = tracker::plan_input_of(e.plan);
      core.on_plan(plan);
      lateral.on_plan(tracker::lateral_plan_of(plan));
      continue;
    }
    auto& axis = e.is_lateral() ? lateral : core;
    // A dispose (written with the key, or as a key only) retires the
    // aircraft; its data is the key, not a measurement (dds_tracker.cpp).
    if (e.kind == record::PlayEvent::Kind::kDispose || e.kind == record::PlayEvent::Kind::kLateralDispose ||
        e.retires) {
      axis.on_retire(id, 0, clock.now);
      continue;
    }
    tracker::RadarInput in = e.is_lateral() ? tracker::input_of(e.lateral) : tracker::input_of(e.sample);
    axis.on_sample(in, clock.now);
  }
  Rerun result;
  result.commands = std::move(sink.commands);
  result.bank_commands = std::move(lateral_sink.commands);
  for (const auto& l : core.ledgers())
    if (l.in_use.load()) result.fates[l.aircraft_id.load()] = l.snapshot();
  for (const auto& l : lateral.ledgers())
    if (l.in_use.load()) result.lateral_fates[l.aircraft_id.load()] = l.snapshot();
  return result;
}

}  // namespace

Subcommand add_recording(CLI::App& parent) {
  struct Options {
    std::string recording;
    std::optional<std::string> config_path;
    std::vector<std::string> overrides;
    std::optional<std::string> json, commands_csv;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand(
      "recording", "analyse a recorded approach (als-record) and re-run its radar feed with this configuration");
  app->add_option("recording", o->recording, "the .mcap recording, or the directory of its CSV export")
      ->required()
      ->check(CLI::ExistingPath);
  app->add_option("--config", o->config_path, "TOML with the tracker's sections (als-tracker's file: the core's are read)")
      ->check(CLI::ExistingFile);
  app->add_option("--set", o->overrides, "override one parameter: section.key=value (repeatable)")
      ->allow_extra_args(false);
  app->add_option("--commands-csv", o->commands_csv, "write the re-run's commands here (full precision)");
  add_json_option(*app, o->json, "the report (the default output is JSON on standard output)");
  return {app, [o] {
            const tracker::CoreConfig c = tracker::load_core_config(o->config_path, o->overrides);
            const record::Recording rec = record::load_recording(o->recording);
            if (rec.summary.truncated_at) std::fprintf(stderr, "als-study: %s: %s\n", o->recording.c_str(),
                                                       rec.summary.note.c_str());
            const Rerun run = rerun(rec, c.core_settings(), c.lateral_core_settings());
            const auto& commands = run.commands;
            const double dt = c.loop.params.ground.dt_s;
            auto report = record::report(rec, commands, dt, "rerun");
            for (auto& a : report["aircraft"])
              if (const auto it = run.fates.find(a["aircraft_id"].get<std::uint32_t>()); it != run.fates.end())
                a["rerun_sample_fates"] = record::fates_json(it->second.by_fate);
            // The lateral axis, when the recording has one.
            auto lateral = record::lateral_report(rec, run.bank_commands, dt, "rerun");
            if (!lateral["aircraft"].empty()) {
              for (auto& a : lateral["aircraft"])
                if (const auto it = run.lateral_fates.find(a["aircraft_id"].get<std::uint32_t>());
                    it != run.lateral_fates.end())
                  a["rerun_sample_fates"] = record::fates_json(it->second.by_fate);
              report["lateral"] = lateral;
            }
            if (const auto m = rec.metadata.find("als_recording"); m != rec.metadata.end())
              report["metadata"] = m->second;
            if (o->commands_csv) io::write_text_file(*o->commands_csv, record::commands_csv(commands));
            io::write_text_file(json_target(o->json).value_or("-"), report.dump(2) + "\n");
            return 0;
          }};
}

}  // namespace als::study
