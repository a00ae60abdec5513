#pragma once
// The real-time core of als-tracker: one AircraftTrack (its GroundController,
// state machine and sample checks) per aircraft, ticks released by radar
// samples or, when a sample is late, by its deadline; and the ledger that
// accounts for every sample of every aircraft id.
//
// Threads: run() is the real-time loop. It waits on a DDS waitset (radar
// data, approach plans, a guard condition for shutdown) with the next
// deadline as its timeout, steps the aircraft's GroundController and writes
// the command. Everything else (logs, status, metrics) leaves it through
// lock-free single-producer queues and relaxed atomics; the Asio thread
// (main.cpp) drains them with drain_events() and publish_status().

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>

#include <boost/lockfree/spsc_queue.hpp>

#include "als.h"
#include "als/loop/aircraft_track.hpp"
#include "als/loop/reference.hpp"
#include "als_dds/topics.hpp"
#include "runtime.hpp"
#include "tracker_config.hpp"

namespace als::tracker {

inline constexpr std::size_t kMaxAircraft = 64;   //!< live tracks
inline constexpr std::size_t kMaxLedgers = 256;   //!< aircraft ids accounted for separately

//! What the real-time thread tells the log.
struct Event {
  enum class Kind : std::uint8_t {
    kTrackCreated, kTrackDropped, kRejected, kStateChanged, kWriteFailed, kOverrun, kPlan, kTrackRetired
  };
  static constexpr std::size_t kKinds = 8;
  Kind kind;
  std::uint8_t detail;       //!< SampleFate for kRejected; the new TrackState for kStateChanged
  std::uint32_t aircraft_id;
  std::uint64_t seq;
  double value;              //!< the offending altitude, the time in the old state [s], the overrun [ns], ...
};

//! One aircraft's accounting and state, kept for the tracker's life (a
//! dropped and re-created track keeps counting here). Written by the
//! real-time thread, read by the status thread (relaxed: monotonic counters
//! or last values; exact once the real-time thread has stopped).
struct AircraftLedger {
  std::atomic<std::uint32_t> aircraft_id{0};
  std::atomic<bool> in_use{false};   //!< assigned to aircraft_id
  std::atomic<bool> active{false};   //!< has a live track
  std::atomic<int> state{als_wire_TRACK_ACQUIRING};
  std::atomic<std::int64_t> state_since_ns{0};
  std::atomic<std::uint64_t> received{0}, commands{0}, coasted{0}, lost_ticks{0}, last_seq{0}, transitions{0},
      reacquisitions{0};
  std::array<std::atomic<std::uint64_t>, kSampleFates> by_fate{};
  std::atomic<double> last_cmd_rad{0.0};
  // Real-time thread only.
  bool retired{false};               //!< disposed by the radar; a new plan lifts it
  bool has_plan{false};

  void count(SampleFate f) noexcept {
    received.fetch_add(1, std::memory_order_relaxed);
    by_fate[static_cast<std::size_t>(f)].fetch_add(1, std::memory_order_relaxed);
  }
  SampleLedger snapshot() const noexcept;
};

class Tracker {
 public:
  Tracker(const TrackerConfig& config, const dds::Participant& participant);

  //! The real-time loop; returns after request_stop().
  void run();
  //! From any thread: wakes run() and makes it return.
  void request_stop() noexcept;

  //! Parameters for tracks created from now on (SIGHUP); non-blocking.
  void set_pending_params(const AircraftTrack::Params& params);

  //! From the status thread: pops every pending event.
  void drain_events(const std::function<void(const Event&)>& sink);
  //! From the status thread: publishes TrackerStatus and returns it.
  als_wire_TrackerStatus publish_status();
  //! Lifetime timing, gathered by publish_status (call it last from the same thread).
  const runtime::LatencyHistogram& compute_histogram() const noexcept { return compute_hist_; }
  const runtime::LatencyHistogram& age_histogram() const noexcept { return age_hist_; }
  //! Advances on every pass of the real-time loop (at least 10 Hz): the
  //! watchdog pings only while it moves.
  std::uint64_t heartbeat() const noexcept { return heartbeat_.load(std::memory_order_relaxed); }
  std::size_t active_tracks() const noexcept;

  //! Totals over the life of the tracker, for the exit summary.
  struct Totals {
    std::uint64_t ticks, overruns, deadline_misses, lost_ticks, dropped, retired, write_failures, events_lost;
    SampleLedger samples;  //!< every aircraft and the unattributed
  };
  Totals totals() const;
  //! Per aircraft id (in_use entries), and the samples of ids beyond kMaxLedgers.
  const std::array<AircraftLedger, kMaxLedgers>& ledgers() const noexcept { return ledgers_; }
  const AircraftLedger& unattributed() const noexcept { return unattributed_; }
  //! From the status thread: DDS liveliness and deadline status of the radar
  //! writers (when dds.peer_lease_s is set). Returns {alive now, alive
  //! before} when the count of live radar writers changed.
  std::optional<std::pair<std::uint32_t, std::uint32_t>> poll_peer_status();
  //! From the status thread: radar instances whose requested DDS deadline
  //! (dds.peer_lease_s) passed without a sample, in total; 0 when not requested.
  std::uint32_t radar_deadline_misses();

 private:
  struct Track {
    AircraftTrack track;
    std::uint32_t id{0};
    bool active{false};
    AircraftLedger* ledger{nullptr};
    TrackState last_state{TrackState::kAcquiring};
    std::uint64_t command_seq{0};
    std::int64_t last_measured_at_ns{0};
    std::int64_t next_deadline_ns{0};
    std::int64_t last_sample_ns{0};
  };
  struct Plan {
    std::uint32_t id{0};
    bool valid{false};
    Reference reference{};
    std::int64_t epoch_seq{0};
    std::uint64_t revision{0};
  };

  void take_plans();
  void take_samples(std::int64_t now_ns);
  void handle_sample(const als_wire_RadarSample& s, const dds_sample_info_t& info, std::int64_t now_ns);
  void coast_due_tracks(std::int64_t now_ns);
  Track* find(std::uint32_t id) noexcept;
  Track* create(std::uint32_t id, const RadarMeasurement& first, AircraftLedger* ledger, std::int64_t now_ns) noexcept;
  AircraftLedger* find_ledger(std::uint32_t id) noexcept;
  AircraftLedger* ledger_for(std::uint32_t id) noexcept;  //!< finds or takes one; nullptr when the table is full
  //! silent: dropped after silence (counted), else retired by the radar.
  void drop(std::size_t index, bool silent) noexcept;
  void retire(std::uint32_t id) noexcept;
  void publish(Track& t, const AircraftTrack::Output& o, std::int64_t start_ns) noexcept;
  void apply_plan(Track& t, const Plan& p) noexcept;
  void emit(Event e) noexcept;

  TrackerConfig config_;
  double dt_s_;
  std::int64_t period_ns_;
  std::int64_t deadline_ns_;
  std::int64_t expire_ns_;

  dds::Topics topics_;
  dds::Reader<als_wire_RadarSample> radar_reader_;
  dds::Reader<als_wire_ApproachPlan> plan_reader_;
  dds::Writer<als_wire_PitchCommand> command_writer_;
  dds::Writer<als_wire_TrackerStatus> status_writer_;
  dds::GuardCondition stop_;
  dds::ReadCondition radar_ready_;
  dds::ReadCondition plan_ready_;
  dds::WaitSet waitset_;

  std::array<Track, kMaxAircraft> tracks_{};
  std::array<Plan, kMaxAircraft> plans_{};
  std::array<AircraftLedger, kMaxLedgers> ledgers_{};
  AircraftLedger unattributed_{};  //!< samples of ids beyond kMaxLedgers
  std::array<als_wire_RadarSample, dds::Reader<als_wire_RadarSample>::kMaxTake> samples_{};
  std::array<dds_sample_info_t, dds::Reader<als_wire_RadarSample>::kMaxTake> infos_{};

  // Parameter hand-off: the status thread writes pending_ and sets the flag;
  // the real-time thread copies it when the flag is set (try-lock box).
  std::atomic<bool> pending_ready_{false};
  std::atomic_flag pending_busy_ = ATOMIC_FLAG_INIT;
  AircraftTrack::Params pending_{};
  AircraftTrack::Params params_{};

  boost::lockfree::spsc_queue<Event, boost::lockfree::capacity<4096>> events_;
  boost::lockfree::spsc_queue<std::uint32_t, boost::lockfree::capacity<65536>> compute_ns_;
  boost::lockfree::spsc_queue<std::uint32_t, boost::lockfree::capacity<65536>> age_ns_;
  runtime::LatencyHistogram compute_hist_, age_hist_;  // status thread only
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<std::uint64_t> ticks_{0}, overruns_{0}, deadline_misses_{0}, lost_ticks_{0}, dropped_{0}, retired_{0},
      write_failures_{0}, events_lost_{0};
  std::atomic<bool> stopping_{false};
  // Status thread only: the last DDS peer status seen.
  std::uint32_t radar_writers_alive_{0};
  std::uint32_t radar_deadline_missed_{0};
};

}  // namespace als::tracker
