// als-study recording: the analysis of a recorded approach (als-record).
//
// Per aircraft: the recorded commands' figures (costs, error and command
// statistics, commands by track state), the sample fates the tracker
// reported, and a re-run: the tracker's per-aircraft logic (LockstepTrack)
// over the recorded radar series with this configuration's gains and track
// settings, compared command by command with the recording. The re-run is
// what als-replay gets in lockstep from a tracker started with the same
// --set: the same report, without DDS.

#include <fstream>
#include <map>
#include <memory>

#include "als/config/track_config.hpp"
#include "als/io/text_file.hpp"
#include "als/loop/lockstep_track.hpp"
#include "als/record/approach.hpp"
#include "als/runtime/wire_command.hpp"
#include "als/runtime/wire_plan.hpp"
#include "study.hpp"

namespace als::study {

namespace {

// The loop's and the track's settings, read from one file and --set.
struct RerunConfig {
  LoopConfig loop;
  TrackConfig track;
};

const ParameterTable<RerunConfig>& rerun_table() {
  static const auto table = [] {
    ParameterTable<RerunConfig> t;
    t.add_all<LoopConfig>(loop_parameter_table(), [](RerunConfig& c) -> LoopConfig& { return c.loop; });
    t.add_all<TrackConfig>(track_parameter_table(), [](RerunConfig& c) -> TrackConfig& { return c.track; });
    return t;
  }();
  return table;
}

// One aircraft's commands from the recorded feed, as the tracker makes them
// for a lockstep radar (a new track per approach; a retirement answered by
// the final lost command, as the tracker sends it).
struct Rerun {
  std::map<std::uint32_t, std::vector<als_wire_PitchCommand>> commands;
  std::map<std::uint32_t, SampleLedger> fates;
};

Rerun rerun(const record::Recording& r, const AircraftTrack::Params& params) {
  struct Aircraft {
    std::unique_ptr<LockstepTrack> track;
    std::uint64_t seq{0};
    std::int64_t measured_at_ns{0};
    std::optional<als_wire_ApproachPlan> plan;
  };
  std::map<std::uint32_t, Aircraft> live;
  Rerun result;
  auto& out = result.commands;
  for (const auto& e : r.events) {
    const std::uint32_t id = e.aircraft_id();
    Aircraft& a = live[id];
    if (!a.track) a.track = std::make_unique<LockstepTrack>(params);
    if (e.kind == record::PlayEvent::Kind::kPlan) {
      a.plan = e.plan;
      a.track->set_plan(runtime::from_wire(e.plan), e.plan.epoch_seq, true);
      continue;
    }
    if (e.kind == record::PlayEvent::Kind::kDispose || e.retires) {
      if (a.track->started()) {
        als_wire_PitchCommand last{};
        last.aircraft_id = id;
        last.seq = ++a.seq;
        last.state = als_wire_TRACK_LOST;
        last.answers_seq = runtime::kAnswersNoSample;
        out[id].push_back(last);
      }
      live.erase(id);  // the approach is over, and its plan with it
      continue;
    }
    std::optional<AircraftTrack::Output> cmd;
    const SampleFate fate = a.track->on_sample(e.sample.seq, e.sample.altitude_m, e.sample.range_m, &cmd);
    result.fates[id].count(fate);
    if (fate == SampleFate::kUsed) a.measured_at_ns = e.sample.measured_at_ns;
    if (cmd) out[id].push_back(runtime::to_wire(runtime::command_of(*cmd, id, ++a.seq, a.measured_at_ns)));
  }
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
  app->add_option("--config", o->config_path, "TOML with the loop's and the track's sections")
      ->check(CLI::ExistingFile);
  app->add_option("--set", o->overrides, "override one parameter: section.key=value (repeatable)")
      ->allow_extra_args(false);
  app->add_option("--commands-csv", o->commands_csv, "write the re-run's commands here (full precision)");
  add_json_option(*app, o->json, "the report (the default output is JSON on standard output)");
  return {app, [o] {
            RerunConfig c;
            c.loop.explicitly_set = load_settings(rerun_table(), c, o->config_path, o->overrides);
            c.loop.finalize();
            c.track.finalize(c.loop.loop.ground);
            const record::Recording rec = record::load_recording(o->recording);
            if (rec.summary.truncated_at) std::fprintf(stderr, "als-study: %s: %s\n", o->recording.c_str(),
                                                       rec.summary.note.c_str());
            const Rerun run = rerun(rec, c.track.params(c.loop.loop.ground));
            const auto& commands = run.commands;
            const double dt = c.loop.loop.ground.dt_s;
            auto report = record::report(rec, commands, dt, "rerun");
            for (auto& a : report["aircraft"])
              if (const auto it = run.fates.find(a["aircraft_id"].get<std::uint32_t>()); it != run.fates.end())
                a["rerun_sample_fates"] = record::fates_json(it->second.by_fate);
            if (const auto m = rec.metadata.find("als_recording"); m != rec.metadata.end())
              report["metadata"] = m->second;
            if (o->commands_csv) io::write_text_file(*o->commands_csv, record::commands_csv(commands));
            io::write_text_file(json_target(o->json).value_or("-"), report.dump(2) + "\n");
            return 0;
          }};
}

}  // namespace als::study
