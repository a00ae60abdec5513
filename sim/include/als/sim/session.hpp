#pragma once
// The simulator's side of the wire: the radar and plan writers, the command
// reader, and what it asks of DDS (the tracker's discovery, acks, its
// writers' liveliness and deadlines).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "als.h"
#include "als_dds/topics.hpp"
#include "als/sim/config.hpp"

namespace als::sim {

class Session {
 public:
  explicit Session(const SimConfig& c);

  //! Until a tracker matches every endpoint; throws after
  //! sim.discovery_timeout_s or when stop becomes true.
  void wait_for_tracker(const std::atomic<bool>& stop);
  //! Publishes the plans and waits until the tracker acknowledged them.
  void publish_plans(std::span<const als_wire_ApproachPlan> plans);
  //! Writes one radar sample with its source timestamp; throws on failure.
  //! With dds.write_batch it leaves at the next flush_radar().
  void send(const als_wire_RadarSample& s, dds_time_t stamp);
  void flush_radar() noexcept;
  //! After the first samples (lockstep): until every radar reader (the tracker,
  //! a recorder) has acknowledged them, so each has matched this writer on
  //! its side too. A reader matches a writer when it learns of it, which can
  //! be later than the writer learns of the reader; until then the samples
  //! it is sent are not its, and past the writer's history they are gone.
  //! Bounded by sim.answer_timeout_s; a warning says when it was not enough.
  void confirm_radar_readers() noexcept;
  //! The aircraft's true state, for a console (best effort; a failure is counted, never thrown).
  void send_truth(const als_wire_AircraftTruth& t) noexcept;
  //! An airframe model's air data, beside its truth (the same: best effort, a failure counted).
  void send_air_data(const als_wire_AircraftAirData& a) noexcept;
  //! Truth and air-data writes that failed.
  std::uint64_t truth_write_failures() const noexcept { return truth_write_failures_; }
  //! The aircraft's report (approach scenario), before its radar sample; throws on failure.
  void send_report(const als_wire_AircraftReport& r);
  //! Retires every radar instance, as a radar does when its tracks end.
  //! Never waits: an approach that ends mid-run must not stall the radar.
  void retire(std::span<const std::uint32_t> aircraft_ids, std::uint64_t seq);
  //! Waits (up to 1 s) until the readers acknowledged every radar sample and dispose.
  void flush();
  //! The lateral axis (approach.lateral in the approach scenario): its
  //! samples' writers and the bank commands' reader exist.
  bool lateral() const noexcept { return !lateral_writers_.empty(); }
  //! Writes one lateral sample (as send()).
  void send_lateral(const als_wire_LateralSample& s, dds_time_t stamp);
  //! Takes up to commands.size() bank commands (none without the lateral axis).
  std::size_t take_bank(std::span<als_wire_BankCommand> commands, std::span<dds_sample_info_t> infos) noexcept {
    return bank_reader_ ? bank_reader_->reader.take(commands, infos) : 0;
  }
  //! Takes up to commands.size() commands.
  std::size_t take(std::span<als_wire_PitchCommand> commands, std::span<dds_sample_info_t> infos) noexcept {
    return command_reader_.take(commands, infos);
  }
  //! Waits for commands or timeout_ns.
  void wait(std::int64_t timeout_ns);

  //! DDS liveliness of the trackers' command writers (dds.peer_lease_s > 0),
  //! polled every period: returns the writers lost since the last poll.
  std::uint32_t poll_tracker_liveliness();
  std::uint64_t trackers_lost() const noexcept { return trackers_lost_; }
  //! Command instances silent past the requested deadline (DDS).
  std::uint64_t tracker_deadline_misses() const noexcept { return tracker_deadline_misses_; }

 private:
  SimConfig c_;
  dds::Participant participant_;
  dds::Topics topics_;
  dds::Topic<als_wire_AircraftTruth> truth_topic_;
  dds::Writer<als_wire_AircraftTruth> truth_writer_;
  std::optional<dds::TopicWriter<als_wire_AircraftAirData>> air_data_;  // none where the grants predate it
  dds::Topic<als_wire_AircraftReport> report_topic_;
  // Per shard (one without sharding), in the shard's partition.
  std::vector<dds::Writer<als_wire_RadarSample>> radar_writers_;
  std::vector<dds::Writer<als_wire_ApproachPlan>> plan_writers_;
  std::vector<dds::Writer<als_wire_AircraftReport>> report_writers_;
  dds::Reader<als_wire_PitchCommand> command_reader_;
  // The lateral axis: one sample writer per shard, the bank commands' reader.
  std::optional<dds::Topic<als_wire_LateralSample>> lateral_topic_;
  std::vector<dds::Writer<als_wire_LateralSample>> lateral_writers_;
  std::optional<dds::TopicReader<als_wire_BankCommand>> bank_reader_;
  dds::ReadCondition commands_ready_;
  dds::WaitSet waitset_;
  std::uint64_t trackers_lost_{0};
  std::uint64_t tracker_deadline_misses_{0};
  std::uint64_t truth_write_failures_{0};

  //! Until every radar reader acknowledged what was written, at most timeout_s; a warning names `which` samples.
  void wait_for_radar_acks(double timeout_s, const char* which) noexcept;
};

}  // namespace als::sim
