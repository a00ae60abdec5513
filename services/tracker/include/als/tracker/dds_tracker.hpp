#pragma once
// The tracker on DDS: read → core → write. The real-time loop waits on a
// DDS waitset (radar data, approach plans, a guard condition for shutdown)
// with the core's next deadline as its timeout, hands samples, plans and
// disposals to TrackerCore, and writes the commands it makes. The status
// thread publishes als_tracker_status from the core's ledgers.

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "als.h"
#include "als/tracker/core.hpp"
#include "als_dds/topics.hpp"

namespace als::tracker {

als_wire_TrackState to_wire(TrackState s) noexcept;
als_wire_PitchCommand to_wire(const Command& c) noexcept;

//! The command writer as the core's sink.
class DdsCommandSink final : public CommandSink {
 public:
  explicit DdsCommandSink(dds::Writer<als_wire_PitchCommand>& writer) : writer_(writer) {}
  bool send(const Command& c) noexcept override;
  bool send_final(const Command& c) noexcept override;

 private:
  dds::Writer<als_wire_PitchCommand>& writer_;
};

class Tracker {
 public:
  Tracker(const TrackerConfig& config, const dds::Participant& participant);

  //! The real-time loop; returns after request_stop().
  void run();
  //! From any thread: wakes run() and makes it return.
  void request_stop() noexcept;

  TrackerCore& core() noexcept { return core_; }
  const TrackerCore& core() const noexcept { return core_; }

  //! From the status thread: publishes TrackerStatus (this period's timing
  //! percentiles, every aircraft's ledger, in pages) and returns page 0
  //! without its sequence.
  als_wire_TrackerStatus publish_status();
  //! Advances on every pass of the real-time loop (at least 10 Hz): the
  //! watchdog pings only while it moves.
  std::uint64_t heartbeat() const noexcept { return heartbeat_.load(std::memory_order_relaxed); }

  //! From the status thread: {alive now, alive before} when the count of live
  //! radar writers changed (dds.peer_lease_s > 0).
  std::optional<std::pair<std::uint32_t, std::uint32_t>> poll_peer_status();
  //! From the status thread: radar instances silent past the requested DDS
  //! deadline, in total; 0 when none is requested.
  std::uint32_t radar_deadline_misses() const noexcept;

 private:
  void take_plans();
  void take_reports();
  void take_samples(std::int64_t now_ns);

  TrackerConfig config_;
  dds::Topics topics_;
  dds::Reader<als_wire_RadarSample> radar_reader_;
  dds::Reader<als_wire_ApproachPlan> plan_reader_;
  dds::Topic<als_wire_AircraftReport> report_topic_;
  dds::Reader<als_wire_AircraftReport> report_reader_;
  dds::Writer<als_wire_PitchCommand> command_writer_;
  dds::Writer<als_wire_TrackerStatus> status_writer_;
  dds::GuardCondition stop_;
  dds::ReadCondition radar_ready_;
  dds::ReadCondition plan_ready_;
  dds::ReadCondition report_ready_;
  dds::WaitSet waitset_;
  DdsCommandSink sink_;
  MonotonicClock clock_;
  TrackerCore core_;

  std::array<als_wire_RadarSample, dds::Reader<als_wire_RadarSample>::kMaxTake> samples_{};
  std::array<dds_sample_info_t, dds::Reader<als_wire_RadarSample>::kMaxTake> infos_{};
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<bool> stopping_{false};
  // Status thread only.
  std::uint32_t radar_writers_alive_{0};
  std::vector<als_wire_AircraftStatus> aircraft_status_;
  std::size_t status_pages_{0};  //!< pages of the last publication
};

}  // namespace als::tracker
