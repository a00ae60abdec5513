#pragma once
// The real-time core of als-tracker: one GroundController per aircraft,
// ticks released by radar samples or, when a sample is late, by its deadline.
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
#include "als/loop/ground_controller.hpp"
#include "als/loop/reference.hpp"
#include "als_dds/topics.hpp"
#include "runtime.hpp"
#include "tracker_config.hpp"

namespace als::tracker {

inline constexpr std::size_t kMaxAircraft = 64;

//! Why a sample was not used.
enum class Rejection : std::uint8_t { kNonFinite, kOutOfRange, kOldSequence, kTableFull };
inline constexpr std::size_t kRejectionKinds = 4;
const char* to_string(Rejection r) noexcept;

//! What the real-time thread tells the log.
struct Event {
  enum class Kind : std::uint8_t { kTrackCreated, kTrackDropped, kRejected, kCoasted, kWriteFailed, kOverrun, kPlan, kTrackRetired };
  Kind kind;
  std::uint8_t detail;       //!< Rejection for kRejected
  std::uint32_t aircraft_id;
  std::uint64_t seq;
  double value;              //!< the offending altitude, the overrun [ns], ...
};

//! Counters of one aircraft, written by the real-time thread, read by the
//! status thread (relaxed: each is a monotonic counter or a last value).
struct TrackCounters {
  std::atomic<std::uint32_t> aircraft_id{0};
  std::atomic<bool> active{false};
  std::atomic<int> state{als_wire_TRACK_ACQUIRING};
  std::atomic<std::uint64_t> received{0}, used{0}, rejected{0}, commands{0}, coasted{0}, last_seq{0};
  std::atomic<std::uint64_t> rejected_by[kRejectionKinds]{};
  std::atomic<double> last_cmd_rad{0.0};
};

class Tracker {
 public:
  Tracker(const TrackerConfig& config, const dds::Participant& participant);

  //! The real-time loop; returns after request_stop().
  void run();
  //! From any thread: wakes run() and makes it return.
  void request_stop() noexcept;

  //! Parameters for tracks created from now on (SIGHUP); non-blocking.
  void set_pending_params(const GroundController::Params& params);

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
    std::uint64_t ticks, overruns, deadline_misses, received, used, rejected, dropped, retired, write_failures;
    std::uint64_t rejected_by[kRejectionKinds];
  };
  Totals totals() const;
  const std::array<TrackCounters, kMaxAircraft>& counters() const noexcept { return counters_; }

 private:
  struct Track {
    GroundController controller;
    std::uint32_t id{0};
    bool active{false};
    bool has_plan{false};
    Reference plan{};
    std::int64_t epoch_seq{0};
    std::uint64_t last_seq{0};
    std::uint64_t coasts_since_sample{0};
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
  std::optional<Rejection> validate(const als_wire_RadarSample& s, const Track* track) const noexcept;
  Track* find(std::uint32_t id) noexcept;
  Track* create(std::uint32_t id, double altitude_m, std::int64_t now_ns) noexcept;
  //! silent: dropped after silence (counted), else retired by the radar.
  void drop(std::size_t index, bool silent) noexcept;
  void retire(std::uint32_t id) noexcept;
  void tick(std::size_t index, bool coasting, const als_wire_RadarSample* sample, std::int64_t start_ns) noexcept;
  void apply_plan(Track& t, const Plan& p) noexcept;
  void emit(Event e) noexcept;
  double reference_at(const Track& t, std::uint64_t seq) const noexcept;

  TrackerConfig config_;
  double dt_s_;
  std::int64_t period_ns_;
  std::int64_t deadline_ns_;
  std::int64_t drop_ns_;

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
  std::array<TrackCounters, kMaxAircraft> counters_{};
  std::array<als_wire_RadarSample, dds::Reader<als_wire_RadarSample>::kMaxTake> samples_{};
  std::array<dds_sample_info_t, dds::Reader<als_wire_RadarSample>::kMaxTake> infos_{};

  // Parameter hand-off: the status thread writes pending_ and sets the flag;
  // the real-time thread copies it when the flag is set (try-lock box).
  std::atomic<bool> pending_ready_{false};
  std::atomic_flag pending_busy_ = ATOMIC_FLAG_INIT;
  GroundController::Params pending_{};
  GroundController::Params params_{};

  boost::lockfree::spsc_queue<Event, boost::lockfree::capacity<4096>> events_;
  boost::lockfree::spsc_queue<std::uint32_t, boost::lockfree::capacity<65536>> compute_ns_;
  boost::lockfree::spsc_queue<std::uint32_t, boost::lockfree::capacity<65536>> age_ns_;
  runtime::LatencyHistogram compute_hist_, age_hist_;  // status thread only
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<std::uint64_t> ticks_{0}, overruns_{0}, deadline_misses_{0}, dropped_{0}, retired_{0}, write_failures_{0},
      events_lost_{0};
  std::atomic<bool> stopping_{false};
  // Lifetime totals: a dropped track's counters are reused, these are not.
  std::atomic<std::uint64_t> total_received_{0}, total_used_{0};
  std::array<std::atomic<std::uint64_t>, kRejectionKinds> total_rejected_by_{};
};

}  // namespace als::tracker
