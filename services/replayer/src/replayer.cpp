// als-replay's work (replayer.hpp).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "als/record/approach.hpp"
#include "als/runtime/clock.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/runtime/logging.hpp"
#include "als/runtime/wire_json.hpp"
#include "als_dds/topics.hpp"

#include "als/replayer/replayer.hpp"

namespace als::replayer {

namespace {

extern "C" char** environ;

// An als-tracker of the replay's own, on its domain and PKI, with the
// settings to try; stopped (SIGTERM) when the replay is done.
class PrivateTracker {
 public:
  explicit PrivateTracker(const Options& o) {
    std::string exe = o.tracker_exe;
    if (exe.empty()) {
      // Installed beside this program, or in the build tree's sibling folder.
      const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe").parent_path();
      for (const auto& candidate : {self / "als-tracker", self.parent_path() / "als-tracker" / "als-tracker"})
        if (exe.empty() && ::access(candidate.c_str(), X_OK) == 0) exe = candidate.string();
      if (exe.empty()) exe = "als-tracker";
    }
    std::vector<std::string> args = {exe, "--set", "dds.domain_id=" + std::to_string(o.domain), "--set",
                                     "daemon.log_level=warn"};
    if (o.security.open) args.insert(args.end(), {"--set", "security.enabled=false"});
    else args.insert(args.end(), {"--set", "security.pki_dir=" + o.security.pki_dir});
    if (o.tracker_config) args.insert(args.end(), {"--config", *o.tracker_config});
    for (const auto& kv : o.tracker_sets) args.insert(args.end(), {"--set", kv});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (const int rc = ::posix_spawnp(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ); rc != 0)
      throw std::runtime_error("cannot start " + exe + ": " + std::strerror(rc));
    spdlog::info("started {} (pid {}) with {} setting(s) of its own", exe, pid_, o.tracker_sets.size());
  }
  ~PrivateTracker() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  PrivateTracker(const PrivateTracker&) = delete;
  PrivateTracker& operator=(const PrivateTracker&) = delete;
  //! Throws if the tracker has exited (a setting it refused, say).
  void check_running() {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = 0;
      throw std::runtime_error("the replay's tracker exited with status " +
                               std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)) +
                               " before the replay (its message is above)");
    }
  }

 private:
  pid_t pid_{0};
};

class Replay {
 public:
  Replay(const Options& o, dds::Participant& p, const std::atomic<bool>& stop)
      : o_(o),
        stop_(stop),
        radar_topic_(p, dds::radar_qos(true)),
        plan_topic_(p, dds::plan_qos()),
        command_topic_(p, dds::command_qos()),
        status_topic_(p, dds::status_qos()),
        radar_(p, radar_topic_, dds::radar_qos(true)),
        plans_(p, plan_topic_, dds::plan_qos()),
        commands_(p, command_topic_, dds::command_qos().keep_last(1024)),
        status_(p, status_topic_, dds::status_qos()),
        ready_(commands_),
        ws_(p) {
    ws_.attach(ready_, 1);
  }

  void wait_for_tracker(PrivateTracker* own) {
    const std::int64_t give_up = runtime::monotonic_ns() + to_ns(o_.discovery_timeout_s);
    while (radar_.matched_readers() == 0 || plans_.matched_readers() == 0 || commands_.matched_writers() == 0) {
      if (stop_) throw std::runtime_error("stopped while waiting for a tracker");
      if (own != nullptr) own->check_running();
      if (runtime::monotonic_ns() > give_up)
        throw std::runtime_error("no tracker on DDS domain " + std::to_string(o_.domain) + " within " +
                                 std::to_string(o_.discovery_timeout_s) + " s");
      runtime::sleep_until_ns(runtime::monotonic_ns() + to_ns(0.02));
    }
  }

  void send_plan(als_wire_ApproachPlan plan, bool await) {
    if (o_.speed == 0.0) plan.lockstep = true;
    if (plans_.write(plan) < 0) throw std::runtime_error("writing the plan of aircraft " + std::to_string(plan.aircraft_id));
    if (!await) return;
    // Delivered first: a tracker that still shows this revision (the same
    // recording replayed into it again, after its tracks retired) would
    // otherwise take the samples before the plan that brings the aircraft
    // back. It takes an acknowledged plan before any later sample.
    plans_.wait_for_acks(to_ns(o_.plan_timeout_s), "the plan");
    // Applied when the tracker's status shows its revision.
    const std::int64_t give_up = runtime::monotonic_ns() + to_ns(o_.plan_timeout_s);
    while (plan_revision_[plan.aircraft_id] < plan.revision) {
      if (stop_) return;
      if (runtime::monotonic_ns() > give_up)
        throw std::runtime_error("the tracker did not apply revision " + std::to_string(plan.revision) +
                                 " of aircraft " + std::to_string(plan.aircraft_id) + "'s plan within " +
                                 std::to_string(o_.plan_timeout_s) + " s (is it a fresh tracker?)");
      drain(to_ns(0.02));
    }
  }

  void send_sample(const als_wire_RadarSample& s, bool retires) {
    if ((retires ? radar_.writedispose(s) : radar_.write(s)) < 0) ++write_failures_;
    if (retires) last_sample_.erase(s.aircraft_id);
    else last_sample_[s.aircraft_id] = s;
  }
  void send_dispose(const als_wire_RadarSample& key) {
    if (dds_dispose(radar_.get(), &key) < 0) ++write_failures_;
    last_sample_.erase(key.aircraft_id);
  }

  //! Lockstep: until the aircraft has one more command than before, or the
  //! answer timeout (a refused sample may have no answer).
  void await_answer(std::uint32_t id, std::size_t before) {
    const std::int64_t give_up = runtime::monotonic_ns() + to_ns(o_.answer_timeout_s);
    while (got_[id].size() <= before && !stop_ && runtime::monotonic_ns() < give_up) drain(to_ns(0.01));
  }
  std::size_t commands_of(std::uint32_t id) { return got_[id].size(); }

  //! Takes what arrived, waiting at most timeout_ns for the first of it.
  void drain(std::int64_t timeout_ns) {
    std::array<dds_attach_t, 1> triggered{};
    ws_.wait(timeout_ns, triggered);
    std::array<als_wire_PitchCommand, 64> cmds{};
    std::array<dds_sample_info_t, 64> infos{};
    for (std::size_t n; (n = commands_.take(cmds, infos)) > 0;)
      for (std::size_t i = 0; i < n; ++i)
        if (infos[i].valid_data && selected(cmds[i].aircraft_id)) {
          got_[cmds[i].aircraft_id].push_back(cmds[i]);
          last_command_ns_ = runtime::monotonic_ns();
        }
    status_.take_loaned([&](const als_wire_TrackerStatus& st, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      for (std::uint32_t k = 0; k < st.aircraft._length; ++k)
        plan_revision_[st.aircraft._buffer[k].aircraft_id] = st.aircraft._buffer[k].plan_revision;
    });
  }

  //! Until no command has come for quiet_s (at most max_s).
  void settle(double quiet_s, double max_s) {
    const std::int64_t start = runtime::monotonic_ns();
    last_command_ns_ = std::max(last_command_ns_, start);
    while (!stop_ && runtime::monotonic_ns() - last_command_ns_ < to_ns(quiet_s) &&
           runtime::monotonic_ns() - start < to_ns(max_s))
      drain(to_ns(0.02));
  }

  //! The approach is over: each aircraft the recording left live is disposed.
  void retire() {
    for (const auto& [id, s] : last_sample_) dds_dispose(radar_.get(), &s);
    radar_.try_wait_for_acks(to_ns(2.0));
  }

  bool selected(std::uint32_t id) const {
    return o_.aircraft.empty() || std::find(o_.aircraft.begin(), o_.aircraft.end(), id) != o_.aircraft.end();
  }
  const std::map<std::uint32_t, std::vector<als_wire_PitchCommand>>& got() const { return got_; }
  std::uint64_t write_failures() const { return write_failures_; }

 private:
  const Options& o_;
  const std::atomic<bool>& stop_;  // set by the caller's signal handler
  dds::Topic<als_wire_RadarSample> radar_topic_;
  dds::Topic<als_wire_ApproachPlan> plan_topic_;
  dds::Topic<als_wire_PitchCommand> command_topic_;
  dds::Topic<als_wire_TrackerStatus> status_topic_;
  dds::Writer<als_wire_RadarSample> radar_;
  dds::Writer<als_wire_ApproachPlan> plans_;
  dds::Reader<als_wire_PitchCommand> commands_;
  dds::Reader<als_wire_TrackerStatus> status_;
  dds::ReadCondition ready_;
  dds::WaitSet ws_;
  std::map<std::uint32_t, std::vector<als_wire_PitchCommand>> got_;
  std::map<std::uint32_t, std::uint64_t> plan_revision_;
  std::map<std::uint32_t, als_wire_RadarSample> last_sample_;
  std::int64_t last_command_ns_{0};
  std::uint64_t write_failures_{0};
};

}  // namespace

int run_replay(const Options& o, const std::atomic<bool>& stop_) {  // (the name Replay uses too)
  record::Recording rec = record::load_recording(o.recording);
  if (rec.summary.truncated_at) spdlog::warn("{}: {}", o.recording, rec.summary.note);
  std::vector<record::PlayEvent> events;
  std::set<std::uint32_t> ids;
  for (const auto& e : rec.events) {
    // The pitch axis's feed: a lateral axis in the recording is re-run by
    // als-study recording, not played.
    if (e.is_lateral()) continue;
    const std::uint32_t id = e.aircraft_id();
    if (!o.aircraft.empty() && std::find(o.aircraft.begin(), o.aircraft.end(), id) == o.aircraft.end()) continue;
    events.push_back(e);
    ids.insert(id);
  }
  for (auto it = rec.aircraft.begin(); it != rec.aircraft.end();)
    it = ids.contains(it->first) ? std::next(it) : rec.aircraft.erase(it);
  if (events.empty()) throw std::runtime_error(o.recording + ": no radar samples or plans of the aircraft asked for");

  const auto security = runtime::SecuritySettings::of(o.security.identity, o.security.pki_dir, !o.security.open,
                                                      o.security.private_key);
  dds::Participant participant = runtime::open_participant(o.domain, security, "als-replay");
  std::optional<PrivateTracker> own;
  if (o.own_tracker) own.emplace(o);
  Replay replay(o, participant, stop_);
  spdlog::info("{}: {} aircraft, {} samples and plans; waiting for a tracker on DDS domain {}", o.recording,
               ids.size(), events.size(), o.domain);
  replay.wait_for_tracker(own ? &*own : nullptr);
  spdlog::info("replaying {}", o.speed == 0.0 ? std::string("in lockstep") : fmt::format("at x{}", o.speed));

  // The plans before the first sample are in force when the feed starts.
  std::size_t first = 0;
  for (; first < events.size() && events[first].is_plan(); ++first) replay.send_plan(events[first].plan, false);
  for (std::size_t k = 0; k < first; ++k) replay.send_plan(events[k].plan, true);

  const std::int64_t t0 = runtime::monotonic_ns();
  const std::uint64_t log0 = events[first < events.size() ? first : 0].log_time_ns;
  std::int64_t last_progress = t0;
  std::size_t played = 0;
  for (std::size_t k = first; k < events.size() && !stop_; ++k) {
    const auto& e = events[k];
    if (o.speed > 0.0) {
      const auto offset = static_cast<double>(e.log_time_ns - log0) / o.speed;
      runtime::sleep_until_ns(t0 + static_cast<std::int64_t>(offset));
    }
    if (e.kind == record::PlayEvent::Kind::kPlan) {
      replay.send_plan(e.plan, o.speed == 0.0);
    } else if (e.kind == record::PlayEvent::Kind::kDispose || e.retires) {
      // The tracker answers a retirement with its last command at once.
      const std::size_t before = replay.commands_of(e.sample.aircraft_id);
      if (e.retires) replay.send_sample(e.sample, true);
      else replay.send_dispose(e.sample);
      if (o.speed == 0.0) replay.await_answer(e.sample.aircraft_id, before);
    } else {
      const std::size_t before = replay.commands_of(e.sample.aircraft_id);
      replay.send_sample(e.sample, false);
      if (o.speed == 0.0) replay.await_answer(e.sample.aircraft_id, before);
      else replay.drain(0);
    }
    ++played;
    if (const std::int64_t now = runtime::monotonic_ns(); now - last_progress >= to_ns(1.0)) {
      spdlog::info("{} / {} samples and plans played", played, events.size() - first);
      last_progress = now;
    }
  }
  // The last answers: until 2 s pass without one (a loaded machine may pause longer than a period).
  replay.settle(2.0, 20.0);
  replay.retire();

  auto report = record::report(rec, replay.got(), o.dt_s, "replayed");
  report["mode"] = o.speed == 0.0 ? "lockstep" : "timed";
  report["speed"] = o.speed;
  report["radar_write_failures"] = replay.write_failures();
  for (const auto& a : report["aircraft"]) {
    const auto& c = a["comparison"];
    std::string first_div = "none";
    if (!c["first_divergence"].is_null()) {
      const auto& d = c["first_divergence"];
      first_div = fmt::format("command {} (answers sample {}): recorded {:.9g} rad {}, replayed {:.9g} rad {}",
                              d["seq"].get<std::uint64_t>(), d["answers_seq"].get<std::uint64_t>(),
                              d["recorded_rad"].get<double>(), d["recorded_state"].get<std::string>(),
                              d["got_rad"].get<double>(), d["got_state"].get<std::string>());
    }
    spdlog::info("aircraft {}: {} commands compared, {} equal, {} missing, {} extra, max |difference| {:.3g} rad; "
                 "cost recorded {:.6g} m²s, replayed {:.6g} m²s; first divergence: {}",
                 a["aircraft_id"].get<std::uint32_t>(), c["compared"].get<std::uint64_t>(),
                 c["equal"].get<std::uint64_t>(), c["missing"].get<std::uint64_t>(), c["extra"].get<std::uint64_t>(),
                 c["max_abs_difference_rad"].get<double>(), a["recorded"]["cost_m2s"].get<double>(),
                 a["replayed"]["cost_m2s"].get<double>(), first_div);
  }
  if (!o.report_json.empty()) std::ofstream(o.report_json) << report.dump(2) << "\n";
  if (!o.commands_csv.empty()) std::ofstream(o.commands_csv) << record::commands_csv(replay.got());
  const bool identical = report["identical"].get<bool>();
  spdlog::info("{}", identical ? "every command equal to the recording, bit for bit"
                               : "the commands differ from the recording (see above)");
  return o.require_identical && !identical ? 3 : 0;
}


}  // namespace als::replayer
