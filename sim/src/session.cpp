#include "als/sim/session.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>

#include "als/runtime/clock.hpp"

namespace als::sim {
namespace {
// Commands from every shard's tracker (none: the default partition).
std::vector<std::string> every_shard(const runtime::ShardSettings& s) {
  if (!s.sharded()) return {};
  return {"als.shard.*"};
}
}  // namespace

Session::Session(const SimConfig& c)
    : c_(c),
      participant_(runtime::open_participant(c.dds.domain_id, c.security, "als-sim", c.dds.write_batch)),
      topics_(participant_, c.dds.radar_reliable),
      truth_topic_(participant_, dds::truth_qos()),
      truth_writer_(participant_, truth_topic_, dds::truth_qos()),

      report_topic_(participant_, dds::report_qos()),
      command_reader_(participant_, topics_.command,
                      dds::with_requested_lease(dds::command_qos(), c.dds.peer_lease_s, c.loop.params.ground.dt_s,
                                                !c.dds.shared_memory)
                          .partitions(every_shard(c.shard))),
      commands_ready_(command_reader_),
      waitset_(participant_) {
  // An airframe model's air data, beside the truth. An identity whose grants
  // predate the topic is refused it: the loop flies without.
  if (c.sim.publish_truth && !c.loop.params.airframe.paper()) {
    try {
      air_data_.emplace(participant_, dds::air_data_qos());
    } catch (const dds::Error& e) {
      if (!dds::not_permitted(e)) throw;
      spdlog::warn("als-sim: the permissions do not grant {}: no air data published (als-pki issues grants with it)",
                   dds::kAirDataTopic);
    }
  }
  // One writer of each per shard, in the shard's partition: an aircraft's
  // samples, reports and plans reach its shard's trackers only.
  const std::size_t shards = c.shard.count;
  radar_writers_.reserve(shards);
  plan_writers_.reserve(shards);
  report_writers_.reserve(shards);
  for (std::size_t k = 0; k < shards; ++k) {
    const auto part = c.shard.partitions_of(k);
    radar_writers_.emplace_back(participant_, topics_.radar,
                                dds::with_offered_timing(dds::radar_qos(c.dds.radar_reliable), c.loop.params.ground.dt_s,
                                                         c.dds.offered_lease_s, !c.dds.shared_memory)
                                    .no_autodispose()  // a dead radar is not a retired track: retire() disposes
                                    .partitions(part));
    plan_writers_.emplace_back(participant_, topics_.plan, dds::plan_qos().partitions(part));
    report_writers_.emplace_back(participant_, report_topic_, dds::report_qos().partitions(part));
  }
  // The lateral axis: refused by grants that predate its topics, which is an
  // error here (the run was asked to fly it), naming them.
  if (c.scenario_is_approach && c.approach.lateral) {
    try {
      lateral_topic_.emplace(participant_, dds::radar_qos(c.dds.radar_reliable));
      for (std::size_t k = 0; k < shards; ++k)
        lateral_writers_.emplace_back(
            participant_, *lateral_topic_,
            dds::with_offered_timing(dds::radar_qos(c.dds.radar_reliable), c.loop.params.ground.dt_s,
                                     c.dds.offered_lease_s, !c.dds.shared_memory)
                .no_autodispose()
                .partitions(c.shard.partitions_of(k)));
      bank_reader_.emplace(participant_, dds::with_requested_lease(dds::command_qos(), c.dds.peer_lease_s,
                                                                   c.loop.params.ground.dt_s, !c.dds.shared_memory)
                                             .partitions(every_shard(c.shard)));
    } catch (const dds::Error& e) {
      if (!dds::not_permitted(e)) throw;
      throw std::runtime_error(std::string("approach.lateral = true, but the permissions do not grant ") +
                               dds::kLateralTopic + " and " + dds::kBankTopic +
                               " (als-pki issues grants with them; or fly approach.lateral = false)");
    }
    waitset_.attach(bank_reader_->ready, 2);
  }
  waitset_.attach(commands_ready_, 1);
  runtime::report_shared_memory(c.dds, {{"radar writer", &radar_writers_[0]}, {"command reader", &command_reader_}});
}

void Session::wait_for_tracker(const std::atomic<bool>& stop) {
  const std::int64_t give_up = runtime::monotonic_ns() + to_ns(c_.sim.discovery_timeout_s);
  const bool approach = c_.scenario_is_approach;
  // Every shard's tracker: each shard's writers matched.
  const auto unmatched = [&] {
    for (std::size_t k = 0; k < radar_writers_.size(); ++k)
      if (radar_writers_[k].matched_readers() < c_.sim.radar_readers || plan_writers_[k].matched_readers() == 0 ||
          (approach && report_writers_[k].matched_readers() == 0))
        return true;
    for (const auto& w : lateral_writers_)
      if (w.matched_readers() == 0) return true;
    if (bank_reader_ && bank_reader_->reader.matched_writers() < radar_writers_.size()) return true;
    return command_reader_.matched_writers() < radar_writers_.size();
  };
  while (unmatched()) {
    if (stop) throw std::runtime_error("stopped while waiting for a tracker");
    if (runtime::monotonic_ns() > give_up)
      throw std::runtime_error("no tracker on DDS domain " + std::to_string(c_.dds.domain_id) + " after " +
                               std::to_string(c_.sim.discovery_timeout_s) + " s (radar readers of shard 0 " +
                               std::to_string(radar_writers_[0].matched_readers()) + " of " +
                               std::to_string(c_.sim.radar_readers) +
                               "; is als-tracker running with the same domain and CYCLONEDDS_URI?)");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Session::send_air_data(const als_wire_AircraftAirData& a) noexcept {
  if (air_data_ && air_data_->writer.write(a) < 0) ++truth_write_failures_;
}

void Session::send_truth(const als_wire_AircraftTruth& t) noexcept {
  if (truth_writer_.write(t) < 0) ++truth_write_failures_;
}

void Session::send_report(const als_wire_AircraftReport& r) {
  dds::check(report_writers_[c_.shard.shard_of(r.aircraft_id)].write(r), "write aircraft report");
}

void Session::publish_plans(std::span<const als_wire_ApproachPlan> plans) {
  for (const auto& p : plans) dds::check(plan_writers_[c_.shard.shard_of(p.aircraft_id)].write(p), "write approach plan");
  for (auto& w : plan_writers_)
    w.wait_for_acks(to_ns(c_.sim.answer_timeout_s), "wait for the tracker to acknowledge the approach plans");
}

void Session::send(const als_wire_RadarSample& s, dds_time_t stamp) {
  // Deferred: with dds.write_batch a send slot's samples leave together (flush_radar).
  dds::check(radar_writers_[c_.shard.shard_of(s.aircraft_id)].write_deferred(s, stamp), "write radar sample");
}

void Session::send_lateral(const als_wire_LateralSample& s, dds_time_t stamp) {
  dds::check(lateral_writers_[c_.shard.shard_of(s.aircraft_id)].write_deferred(s, stamp), "write lateral sample");
}

void Session::flush_radar() noexcept {
  for (auto& w : radar_writers_) w.flush();
  for (auto& w : lateral_writers_) w.flush();
}

void Session::wait_for_radar_acks(double timeout_s, const char* which) noexcept {
  for (auto& w : radar_writers_)
    if (w.try_wait_for_acks(to_ns(timeout_s)) == DDS_RETCODE_TIMEOUT)
      spdlog::warn("a radar sample reader did not acknowledge the {} samples within {} s: it may miss samples", which,
                   timeout_s);
  for (auto& w : lateral_writers_)
    if (w.try_wait_for_acks(to_ns(timeout_s)) == DDS_RETCODE_TIMEOUT)
      spdlog::warn("a lateral sample reader did not acknowledge the {} samples within {} s: it may miss samples",
                   which, timeout_s);
}

void Session::confirm_radar_readers() noexcept { wait_for_radar_acks(c_.sim.answer_timeout_s, "first"); }

void Session::retire(std::span<const std::uint32_t> aircraft_ids, std::uint64_t seq) {
  for (const auto id : aircraft_ids) {
    als_wire_RadarSample s{};
    s.aircraft_id = id;
    s.seq = seq;
    radar_writers_[c_.shard.shard_of(id)].writedispose(s);
    if (!lateral_writers_.empty()) {
      als_wire_LateralSample l{};
      l.aircraft_id = id;
      l.seq = seq;
      lateral_writers_[c_.shard.shard_of(id)].writedispose(l);
    }
  }
}

void Session::flush() {
  // Every reader (the tracker, a recorder) acknowledges the last samples
  // before the writers go: a writer deleted first takes what a reader has
  // yet to get with it. Bounded, and said when the bound was not enough.
  wait_for_radar_acks(5.0, "last");
}

void Session::wait(std::int64_t timeout_ns) {
  std::array<dds_attach_t, 3> triggered{};
  waitset_.wait(timeout_ns, triggered);
}

std::uint32_t Session::poll_tracker_liveliness() {
  if (c_.dds.peer_lease_s <= 0.0) return 0;
  const auto live = command_reader_.liveliness();
  if (!live) return 0;
  // A writer whose lease expires turns not alive (not alive +1, alive −1; a
  // new writer appearing in the same period cannot hide that); one removed
  // outright only lowers the alive count.
  const std::uint32_t gone = live->lost();
  if (gone > 0) {
    trackers_lost_ += gone;
    spdlog::warn("{} tracker command writer(s) lost liveliness (alive now {})", gone, live->alive);
  }
  tracker_deadline_misses_ = command_reader_.deadline_misses();
  return gone;
}

}  // namespace als::sim
