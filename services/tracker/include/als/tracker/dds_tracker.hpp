#pragma once
// The tracker on DDS: read → core → write. The real-time loop waits on a
// DDS waitset (radar data, approach plans, a guard condition for shutdown)
// with the core's next deadline as its timeout, hands samples, plans and
// disposals to TrackerCore, and writes the commands it makes. The status
// thread publishes als_tracker_status from the core's ledgers.
//
// The lateral axis runs a second TrackerCore of its own, with the same rules
// (one writer owns an aircraft's instance, the sequence-jump rule, the
// retirement, the tables, lockstep): als_lateral_sample in, als_bank_command
// out, each aircraft's plan given to it as a hold of the course
// (lateral_plan_of). The two axes share nothing on the real-time path but
// the loop: a radar that sends no lateral samples (one built from an
// earlier als.idl) has no lateral track and gets its pitch commands as
// before. An identity whose grants predate the lateral topics runs the pitch
// axis alone, and says so.

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "als.h"
#include "als/tracker/core.hpp"
#include "als/tracker/loop_stages.hpp"
#include "als/tracker/wire.hpp"
#include "als_dds/topics.hpp"

namespace als::tracker {

//! The topics the tracker reads, each with what its samples are (the
//! undecodable counts of the log and /metrics name them).
struct InputTopic {
  const char* topic;
  const char* what;
};
inline constexpr std::array<InputTopic, 3> kInputTopics{{{dds::TopicTraits<als_wire_ApproachPlan>::kName, "approach plan(s)"},
                                                          {dds::TopicTraits<als_wire_RadarSample>::kName, "radar sample(s)"},
                                                          {dds::TopicTraits<als_wire_AircraftReport>::kName, "aircraft report(s)"}}};
//! Approach plans DDS received and could not decode (dds::undecodable).
inline std::uint64_t plans_undecodable() { return dds::undecodable(kInputTopics[0].topic).count; }

//! A command writer as a core's sink: W is als_wire_PitchCommand or
//! als_wire_BankCommand (to_wire(c, W{}) maps a Command to it).
template <class W>
class DdsCommandSink final : public CommandSink {
 public:
  explicit DdsCommandSink(dds::Writer<W>& writer) : writer_(writer) {}
  bool send(const Command& c) noexcept override { return writer_.write_deferred(to_wire(c, W{})) >= 0; }
  bool send_final(const Command& c) noexcept override { return writer_.write_then_dispose(to_wire(c, W{})) >= 0; }

 private:
  dds::Writer<W>& writer_;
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
  //! The lateral axis's core (nullptr: the grants refuse its topics).
  TrackerCore* lateral_core() noexcept { return lateral_ ? &lateral_->core : nullptr; }
  const TrackerCore* lateral_core() const noexcept { return lateral_ ? &lateral_->core : nullptr; }

  //! From the status thread: publishes TrackerStatus (this period's timing
  //! percentiles, every aircraft's ledger, in pages) and returns page 0
  //! without its sequence; the lateral axis's core's on als_lateral_status.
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
  //! The loop's stages (delivery, take, write, tick) per wake that took a sample.
  const LoopStages& stages() const noexcept { return stages_; }
  //! The predictive spin (realtime.spin_s): windows spun, windows a sample
  //! arrived in, and the time spent spinning (its CPU cost) [ns].
  struct SpinTotals {
    std::uint64_t phases, hits, spun_ns;
  };
  SpinTotals spin_totals() const noexcept {
    return {spin_phases_.load(std::memory_order_relaxed), spin_hits_.load(std::memory_order_relaxed),
            spun_ns_.load(std::memory_order_relaxed)};
  }

 private:
  //! One core's status on writer, in pages (published_pages: the last publication's count).
  als_wire_TrackerStatus publish_status_of(TrackerCore& core, dds::Writer<als_wire_TrackerStatus>& writer,
                                           std::size_t& published_pages);
  void take_plans();
  void take_reports();
  void take_samples(std::int64_t now_ns);
  void take_lateral_samples(std::int64_t now_ns);
  //! One taken batch of a sample reader into core: retirements, writers
  //! gone, data (the rules of take_samples' comment).
  template <class S>
  void hand_over(TrackerCore& core, std::span<const S> samples, std::span<const dds_sample_info_t> infos,
                 std::int64_t now_ns);
  void flush_commands() noexcept;
  //! Polls the waitset until a condition triggers or until_ns passes.
  void spin(std::int64_t until_ns, std::span<dds_attach_t> triggered);

  //! One wake of the loop, as its stages are timed.
  struct Wake {
    std::int64_t awake_ns;         //!< [ns, CLOCK_MONOTONIC] the waitset returned
    std::int64_t awake_rt_ns;      //!< [ns, CLOCK_REALTIME] the same instant, against source timestamps
    std::int64_t first_source_ns;  //!< [ns, CLOCK_REALTIME] the first sample's source timestamp
    std::int64_t take_ns;          //!< [ns] in the radar reader's takes
    std::int64_t write_ns;         //!< [ns] in the command writer's flushes
    std::size_t samples;           //!< radar samples taken
  };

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
  DdsCommandSink<als_wire_PitchCommand> sink_;
  MonotonicClock clock_;
  TrackerCore core_;
  //! The lateral axis: its topics, writer and core.
  struct Lateral {
    Lateral(const TrackerConfig& config, const dds::Participant& participant, const Clock& clock, TrackerCore& pitch);
    dds::Topic<als_wire_LateralSample> sample_topic;
    dds::Reader<als_wire_LateralSample> reader;
    dds::ReadCondition ready;
    dds::Topic<als_wire_BankCommand> command_topic;
    dds::Writer<als_wire_BankCommand> writer;
    DdsCommandSink<als_wire_BankCommand> sink;
    LateralFeed feed;  //!< sink, and each command's error to the pitch core's approach monitor
    TrackerCore core;
    dds::Topic<als_wire_TrackerStatus> status_topic;  //!< als_lateral_status
    dds::Writer<als_wire_TrackerStatus> status_writer;
    std::size_t status_pages{0};
    std::array<als_wire_LateralSample, dds::Reader<als_wire_LateralSample>::kMaxTake> samples{};
    std::array<dds_sample_info_t, dds::Reader<als_wire_LateralSample>::kMaxTake> infos{};
  };
  std::optional<Lateral> lateral_;
  const std::int64_t period_ns_;
  const std::int64_t spin_ns_;   //!< realtime.spin_s
  std::int64_t expected_ns_{0};  //!< [ns, CLOCK_MONOTONIC] the next sample's predicted write; 0: none
  std::atomic<std::uint64_t> spin_phases_{0}, spin_hits_{0}, spun_ns_{0};

  std::array<als_wire_RadarSample, dds::Reader<als_wire_RadarSample>::kMaxTake> samples_{};
  std::array<dds_sample_info_t, dds::Reader<als_wire_RadarSample>::kMaxTake> infos_{};
  Wake wake_{};
  LoopStages stages_;
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<bool> stopping_{false};
  // Status thread only.
  std::uint32_t radar_writers_alive_{0};
  std::vector<als_wire_AircraftStatus> aircraft_status_;
  std::size_t status_pages_{0};  //!< pages of the last publication
};

}  // namespace als::tracker
