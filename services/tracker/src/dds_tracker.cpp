#include "als/tracker/dds_tracker.hpp"

#include <sched.h>

#include <algorithm>
#include <climits>
#include <vector>

#include <spdlog/spdlog.h>

#include "als/runtime/clock.hpp"
#include "als/runtime/wire_plan.hpp"
#include "als/tracker/wire.hpp"

namespace als::tracker {
namespace {

constexpr dds_attach_t kStopToken = 1;
constexpr dds_attach_t kRadarToken = 2;
constexpr dds_attach_t kPlanToken = 3;
constexpr dds_attach_t kReportToken = 4;
constexpr dds_attach_t kLateralToken = 5;
// With no track to coast, the loop still wakes this often to pick up
// parameter hand-offs.
constexpr std::int64_t kIdleWakeNs = to_ns(0.1);

}  // namespace

// With dds.write_batch the core queues its commands and flush_commands()
// sends them and flushes the writer: a take's commands leave together, and
// the write (serialisation, encryption, sendmsg) is the write stage, not the
// ticks' compute.

Tracker::Lateral::Lateral(const TrackerConfig& config, const dds::Participant& participant, const Clock& clock,
                          TrackerCore& pitch)
    : sample_topic(participant, dds::radar_qos(config.dds.radar_reliable)),
      reader(participant, sample_topic,
             dds::with_requested_lease(dds::radar_qos(config.dds.radar_reliable), config.dds.peer_lease_s,
                                       config.loop.params.ground.dt_s, !config.dds.shared_memory)
                 .partitions(config.shard.partitions_of(config.shard.index))),
      ready(reader),
      command_topic(participant, dds::command_qos()),
      writer(participant, command_topic,
             dds::command_writer_qos(config.loop.params.ground.dt_s, config.dds.offered_lease_s,
                                     static_cast<std::int32_t>(config.dds.ownership_strength), !config.dds.shared_memory)
                 .partitions(config.shard.partitions_of(config.shard.index))),
      sink(writer),
      feed(sink, pitch),
      core(config.lateral_core_settings(), feed, clock,
           config.dds.write_batch ? SendTiming::kDeferred : SendTiming::kInTick),
      status_topic(participant, dds::kLateralStatusTopic, dds::status_qos()),
      status_writer(participant, status_topic, dds::status_qos()) {}

Tracker::Tracker(const TrackerConfig& config, const dds::Participant& participant)
    : config_(config),
      topics_(participant, config.dds.radar_reliable),
      radar_reader_(participant, topics_.radar,
                    dds::with_requested_lease(dds::radar_qos(config.dds.radar_reliable), config.dds.peer_lease_s,
                                              config.loop.params.ground.dt_s, !config.dds.shared_memory)
                        .partitions(config.shard.partitions_of(config.shard.index))),
      plan_reader_(participant, topics_.plan, dds::plan_qos().partitions(config.shard.partitions_of(config.shard.index))),
      report_topic_(participant, dds::report_qos()),
      report_reader_(participant, report_topic_, dds::report_qos().partitions(config.shard.partitions_of(config.shard.index))),
      command_writer_(participant, topics_.command,
                      dds::command_writer_qos(config.loop.params.ground.dt_s, config.dds.offered_lease_s,
                                              static_cast<std::int32_t>(config.dds.ownership_strength),
                                              !config.dds.shared_memory)
                          .partitions(config.shard.partitions_of(config.shard.index))),
      status_writer_(participant, topics_.status, dds::status_qos()),
      stop_(participant),
      radar_ready_(radar_reader_),
      plan_ready_(plan_reader_),
      report_ready_(report_reader_),
      waitset_(participant),
      sink_(command_writer_),
      core_(config.core_settings(), sink_, clock_, config.dds.write_batch ? SendTiming::kDeferred : SendTiming::kInTick),
      period_ns_(to_ns(config.loop.params.ground.dt_s)),
      spin_ns_(to_ns(config.realtime.spin_s)) {
  waitset_.attach(stop_, kStopToken);
  waitset_.attach(radar_ready_, kRadarToken);
  waitset_.attach(plan_ready_, kPlanToken);
  waitset_.attach(report_ready_, kReportToken);
  try {
    lateral_.emplace(config, participant, clock_, core_);
    waitset_.attach(lateral_->ready, kLateralToken);
  } catch (const dds::Error& e) {
    if (!dds::not_permitted(e)) throw;
    spdlog::warn("the permissions do not grant {} and {}: the lateral axis is not tracked (als-pki issues grants "
                 "with them)", dds::kLateralTopic, dds::kBankTopic);
  }
  runtime::report_shared_memory(config.dds, {{"radar reader", &radar_reader_}, {"command writer", &command_writer_}});
}

void Tracker::request_stop() noexcept {
  stopping_.store(true);
  stop_.trigger();
}

void Tracker::run() {
  std::array<dds_attach_t, 5> triggered{};
  while (!stopping_.load(std::memory_order_relaxed)) {
    core_.adopt_pending_params();
    if (lateral_) lateral_->core.adopt_pending_params();
    heartbeat_.fetch_add(1, std::memory_order_relaxed);
    std::int64_t now = clock_.now_ns();
    std::int64_t until = core_.next_wake_ns(now, kIdleWakeNs);
    if (lateral_) until = std::min(until, lateral_->core.next_wake_ns(now, kIdleWakeNs));
    // Predictive spin: asleep until spin_s before the next sample is due, then polling.
    const std::int64_t spin_from = expected_ns_ > 0 ? expected_ns_ - spin_ns_ : INT64_MAX;
    std::size_t n = 0;
    if (now < std::min(until, spin_from)) n = waitset_.wait(std::min(until, spin_from) - now, triggered);
    if (n == 0 && spin_from < until) spin(std::min(until, expected_ns_ + spin_ns_), triggered);
    if (stop_.triggered()) break;
    now = clock_.now_ns();
    wake_ = Wake{now, dds_time(), 0, 0, 0, 0};
    take_plans();    // before samples: a plan acknowledged before sample 0 applies to it
    take_reports();  // the aircraft reports before its radar sample goes out
    take_samples(now);
    if (lateral_) take_lateral_samples(now);
    core_.coast_due(clock_.now_ns());
    if (lateral_) lateral_->core.coast_due(clock_.now_ns());
    flush_commands();
    if (wake_.samples > 0) {
      stages_.record(LoopStages::kDelivery, wake_.awake_rt_ns - wake_.first_source_ns);
      stages_.record(LoopStages::kTake, wake_.take_ns);
      stages_.record(LoopStages::kWrite, wake_.write_ns);
      stages_.record(LoopStages::kTick, clock_.now_ns() - wake_.awake_ns);
      // The radar's next sample leaves a period after this one did (its
      // source timestamp, on CLOCK_REALTIME; across hosts their clocks'
      // offset shifts the window, and a miss only costs the window).
      if (spin_ns_ > 0) expected_ns_ = wake_.first_source_ns + period_ns_ - (wake_.awake_rt_ns - wake_.awake_ns);
    }
  }
}

void Tracker::spin(std::int64_t until_ns, std::span<dds_attach_t> triggered) {
  const std::int64_t start = clock_.now_ns();
  std::size_t n = 0;
  // sched_yield: the receive thread may share this CPU at the same priority.
  while ((n = waitset_.wait(0, triggered)) == 0 && clock_.now_ns() < until_ns) sched_yield();
  spin_phases_.fetch_add(1, std::memory_order_relaxed);
  if (n > 0) spin_hits_.fetch_add(1, std::memory_order_relaxed);
  spun_ns_.fetch_add(static_cast<std::uint64_t>(clock_.now_ns() - start), std::memory_order_relaxed);
  expected_ns_ = 0;  // until the next sample's wake predicts again
}

void Tracker::flush_commands() noexcept {
  const std::int64_t start = clock_.now_ns();
  core_.send_queued();
  command_writer_.flush();
  if (lateral_) {
    lateral_->core.send_queued();
    lateral_->writer.flush();
  }
  wake_.write_ns += clock_.now_ns() - start;
}

void Tracker::take_plans() {
  std::array<als_wire_ApproachPlan, 8> plans{};
  std::array<dds_sample_info_t, 8> infos{};
  for (;;) {
    const std::size_t n = plan_reader_.take(plans, infos);
    for (std::size_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto plan = plan_input_of(plans[i]);
      core_.on_plan(plan);
      if (lateral_) lateral_->core.on_plan(lateral_plan_of(plan));
    }
    if (n < plans.size()) break;
  }
}

void Tracker::take_reports() {
  std::array<als_wire_AircraftReport, 16> reports{};
  std::array<dds_sample_info_t, 16> infos{};
  for (;;) {
    const std::size_t n = report_reader_.take(reports, infos);
    for (std::size_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& r = reports[i];
      core_.on_report({r.aircraft_id, r.seq, r.coupled, r.flying_commands, r.on_ground});
    }
    if (n < reports.size()) break;
  }
}

void Tracker::take_samples(std::int64_t now_ns) {
  for (;;) {
    const std::int64_t take_start = clock_.now_ns();
    const std::size_t n = radar_reader_.take(samples_, infos_);
    wake_.take_ns += clock_.now_ns() - take_start;
    if (n > 0 && wake_.samples == 0) wake_.first_source_ns = infos_[0].source_timestamp;
    wake_.samples += n;
    hand_over(core_, std::span<const als_wire_RadarSample>(samples_.data(), n),
              std::span<const dds_sample_info_t>(infos_.data(), n), now_ns);
    flush_commands();  // this take's commands, in as few messages as fit
    if (n < samples_.size()) break;
  }
}

void Tracker::take_lateral_samples(std::int64_t now_ns) {
  auto& l = *lateral_;
  for (;;) {
    const std::int64_t take_start = clock_.now_ns();
    const std::size_t n = l.reader.take(l.samples, l.infos);
    wake_.take_ns += clock_.now_ns() - take_start;
    hand_over(l.core, std::span<const als_wire_LateralSample>(l.samples.data(), n),
              std::span<const dds_sample_info_t>(l.infos.data(), n), now_ns);
    flush_commands();
    if (n < l.samples.size()) break;
  }
}

template <class S>
void Tracker::hand_over(TrackerCore& core, std::span<const S> samples, std::span<const dds_sample_info_t> infos,
                        std::int64_t now_ns) {
  const std::size_t n = samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    // The radar retires an aircraft's track by disposing its instance:
    // with writedispose the sample carries data (the key, not a
    // measurement); with a plain dispose (as some vendors send it) it is a
    // key-only, invalid-data sample. Either way the key is filled in.
    //
    // The instance state is the instance's, not the sample's: samples
    // written before the dispose and taken in the same batch say DISPOSED
    // too. The dispose is the instance's last sample in the batch; the ones
    // before it are data, and are accounted for like any other.
    //
    // An instance with no live writer left (its writer deleted, or its
    // liveliness lost) is NOT_ALIVE_NO_WRITERS: after its last sample in
    // the batch, the core hears that its owner is gone.
    const auto& s = samples[i];
    const auto state = infos[i].instance_state;
    bool last = true;
    if (state != DDS_IST_ALIVE)
      for (std::size_t j = i + 1; j < n && last; ++j) last = samples[j].aircraft_id != s.aircraft_id;
    if (state == DDS_IST_NOT_ALIVE_DISPOSED && last) {
      core.on_retire(s.aircraft_id, infos[i].publication_handle, now_ns);
      continue;
    }
    const bool writers_gone = state == DDS_IST_NOT_ALIVE_NO_WRITERS && last;
    if (!infos[i].valid_data) {
      if (writers_gone) core.on_writers_gone(s.aircraft_id, infos[i].publication_handle, now_ns);
      continue;
    }
    // Age at arrival: from the writer's DDS source timestamp to now, both
    // CLOCK_REALTIME. On one host a true age (transport and queueing);
    // across hosts it includes their clock offset. (The round trip needs no
    // clock agreement: the sim measures it on its own clock.)
    RadarInput in = input_of(s);
    in.age_ns = dds_time() - infos[i].source_timestamp;
    in.writer = infos[i].publication_handle;
    core.on_sample(in, now_ns);
    if (writers_gone) core.on_writers_gone(s.aircraft_id, infos[i].publication_handle, now_ns);
  }
}

als_wire_TrackerStatus Tracker::publish_status() {
  if (lateral_) publish_status_of(lateral_->core, lateral_->status_writer, lateral_->status_pages);
  return publish_status_of(core_, status_writer_, status_pages_);
}

als_wire_TrackerStatus Tracker::publish_status_of(TrackerCore& core, dds::Writer<als_wire_TrackerStatus>& writer,
                                                  std::size_t& published_pages) {
  auto timing = core.drain_timing();
  const auto p = runtime::percentiles(std::move(timing.compute_ns));
  const auto pa = runtime::percentiles(std::move(timing.age_ns));
  // Every aircraft accounted for: live tracks first, then the ones without.
  aircraft_status_.clear();
  const std::int64_t now = clock_.now_ns();
  for (bool live : {true, false})
    for (const auto& l : core.ledgers()) {
      if (!l.in_use.load(std::memory_order_acquire) || l.active.load(std::memory_order_acquire) != live) continue;
      const auto ledger = l.snapshot();
      als_wire_AircraftStatus a{};
      a.aircraft_id = l.aircraft_id.load(std::memory_order_relaxed);
      a.state = runtime::to_wire(static_cast<TrackState>(l.state.load(std::memory_order_relaxed)));
      a.time_in_state_s = to_s(now - l.state_since_ns.load(std::memory_order_relaxed));
      a.transitions = l.transitions.load(std::memory_order_relaxed);
      a.reacquisitions = l.reacquisitions.load(std::memory_order_relaxed);
      a.samples_received = ledger.received;
      a.samples_used = ledger.of(SampleFate::kUsed);
      a.samples_superseded = ledger.of(SampleFate::kSuperseded);
      a.samples_rejected = ledger.rejected();
      for (std::size_t k = 0; k < kSampleFates; ++k) a.samples_by_fate[k] = ledger.by_fate[k];
      a.commands_sent = l.commands.load(std::memory_order_relaxed);
      a.coasted_ticks = l.coasted.load(std::memory_order_relaxed);
      a.lost_ticks = l.lost_ticks.load(std::memory_order_relaxed);
      a.last_seq = l.last_seq.load(std::memory_order_relaxed);
      a.last_pitch_cmd_rad = l.last_cmd_rad.load(std::memory_order_relaxed);
      a.plan_revision = l.plan_revision.load(std::memory_order_relaxed);
      const int phase = l.approach_phase.load(std::memory_order_relaxed);
      a.approach_phase = phase >= 0 ? runtime::to_wire(static_cast<ApproachPhase>(phase)) : als_wire_PHASE_NONE;
      a.waveoff_reason = runtime::to_wire(static_cast<WaveOffReason>(l.waveoff_reason.load(std::memory_order_relaxed)));
      a.time_to_go_s = phase >= 0 ? l.time_to_go_s.load(std::memory_order_relaxed) : 0.0;
      a.approach_transitions = l.approach_transitions.load(std::memory_order_relaxed);
      a.waveoffs = l.waveoffs.load(std::memory_order_relaxed);
      a.uncouples = l.uncouples.load(std::memory_order_relaxed);
      aircraft_status_.push_back(a);
    }
  const auto t = core.totals();
  als_wire_TrackerStatus s{};
  s.tracker_id = static_cast<std::uint32_t>(config_.daemon.id);
  s.stamp_ns = now;
  s.ticks = t.ticks;
  s.overruns = t.overruns;
  s.deadline_misses = t.deadline_misses;
  s.samples_received = t.samples.received;
  s.samples_used = t.samples.of(SampleFate::kUsed);
  s.samples_superseded = t.samples.of(SampleFate::kSuperseded);
  s.samples_rejected = t.samples.rejected();
  s.aircraft_dropped = t.dropped;
  s.tick_compute_p50_ns = static_cast<std::uint32_t>(p.p50_ns);
  s.tick_compute_p99_ns = static_cast<std::uint32_t>(p.p99_ns);
  s.tick_compute_max_ns = static_cast<std::uint32_t>(p.max_ns);
  s.sample_age_p50_ns = static_cast<std::uint32_t>(pa.p50_ns);
  s.sample_age_p99_ns = static_cast<std::uint32_t>(pa.p99_ns);
  s.sample_age_max_ns = static_cast<std::uint32_t>(pa.max_ns);
  // Pages of STATUS_PAGE_AIRCRAFT, every one with the totals; pages the
  // last publication had beyond this one's are disposed.
  constexpr std::size_t kPage = als_wire_STATUS_PAGE_AIRCRAFT;
  const std::size_t pages = std::max<std::size_t>(1, (aircraft_status_.size() + kPage - 1) / kPage);
  s.pages = static_cast<std::uint32_t>(pages);
  s.aircraft_total = static_cast<std::uint32_t>(aircraft_status_.size());
  s.aircraft._release = false;
  for (std::size_t k = 0; k < pages; ++k) {
    const std::size_t first = k * kPage;
    const std::size_t n = std::min(kPage, aircraft_status_.size() - std::min(first, aircraft_status_.size()));
    s.page = static_cast<std::uint32_t>(k);
    s.aircraft._buffer = n > 0 ? aircraft_status_.data() + first : nullptr;
    s.aircraft._length = s.aircraft._maximum = static_cast<std::uint32_t>(n);
    writer.write(s);
  }
  s.aircraft._buffer = nullptr;
  s.aircraft._length = s.aircraft._maximum = 0;
  for (std::size_t k = pages; k < published_pages; ++k) {
    s.page = static_cast<std::uint32_t>(k);
    writer.writedispose(s);
  }
  published_pages = pages;
  s.page = 0;
  return s;  // without its sequence: the vector owns the aircraft
}

std::uint32_t Tracker::radar_deadline_misses() const noexcept {
  return config_.dds.peer_lease_s > 0.0 ? radar_reader_.deadline_misses() : 0;
}

std::optional<std::pair<std::uint32_t, std::uint32_t>> Tracker::poll_peer_status() {
  if (config_.dds.peer_lease_s <= 0.0) return std::nullopt;
  const auto live = radar_reader_.liveliness();
  if (!live || live->alive == radar_writers_alive_) return std::nullopt;
  const std::pair<std::uint32_t, std::uint32_t> change{live->alive, radar_writers_alive_};
  radar_writers_alive_ = live->alive;
  return change;
}

}  // namespace als::tracker
