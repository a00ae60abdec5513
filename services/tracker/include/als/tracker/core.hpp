#pragma once
// The tracker's core: the table of tracks, the ledger of every aircraft id,
// approach plans, retirement, coasting by deadline and expiry. No DDS:
// the shell (dds_tracker.hpp) reads samples and plans off the wire, hands
// them here, and writes what comes out through a CommandSink. Time comes
// from an injected Clock, so the core runs the same under a test's manual
// clock as under CLOCK_MONOTONIC.
//
// Every sample's fate is decided in admit(), in the order of
// aircraft_track.hpp's checks: the measurement checks, then the table
// (retired, unknown-aircraft, table-full), then the tracker's rules for a
// live track (foreign-writer, sequence-jump), then the track's own checks
// (duplicate ... outlier), and counted in exactly one ledger.
//
// Rules against a known but broken or hostile feed (authentication does not
// make a feed correct):
//   - One writer owns an aircraft's radar instance: the writer whose sample
//     made the track. Another writer's samples are foreign-writer, and its
//     dispose does not retire the track, while the track lives; once the
//     track is lost (its owner silent for track.lost_after_s) the next
//     writer takes it over (a restarted radar is a new writer). A writer
//     that is gone (the instance has no live writer: DDS liveliness lost,
//     or the writer deleted) holds nothing: a lockstep track ends at once
//     (its radar's time has stopped), a real-time one has no owner and
//     coasts on its deadlines until the next writer's sample takes it.
//   - A sequence jump beyond what the elapsed time allows is refused:
//     seq − last used seq ≤ ⌈elapsed / Δt⌉ + ⌈max_age_s / Δt⌉ + 1 (a sample
//     may be up to max_age_s late). A lockstep radar's time is its own: it
//     may jump by up to track.lost_after_s / Δt slots; a longer jump is an
//     outage in the radar's time, so the track goes lost on it (the sample
//     refused, its slot answered by the lost tick) and the next sample
//     re-acquires. A forged seq (+2^63) therefore costs the track one
//     re-acquisition, never the radar's next samples.
//   - A retirement (the owner's dispose) holds for track.expire_after_s of
//     silence (no sample of the aircraft, refused ones included) or until a
//     new plan: then the aircraft may start a new track.
//   - The tables are sized by the config (tables.max_aircraft live tracks
//     and plans, tables.max_ledgers aircraft ids) and allocated once. A
//     sample finds its aircraft through a hash index and the next deadline
//     comes off a heap: the cost per sample does not grow with the number
//     of aircraft. Only a full table is scanned (for an entry to reclaim).
//   - Bounded tables reclaim expired entries: a ledger of an aircraft with
//     no track and no plan, silent for track.expire_after_s, is reused for
//     a new aircraft (its counts move into the reclaimed ledger, so every
//     total stays exact); a full plan table replaces the oldest plan of an
//     aircraft without a live track (logged). Plans of tracked aircraft are
//     never replaced.
//   - A plan whose revision is below the stored one is refused (counted and
//     logged); the same revision again is a re-delivery and changes nothing.
//
// Ticks: a used sample releases one; a passed deadline releases a coasting
// one. An aircraft whose plan says lockstep (the radar waits for every
// answer) has no deadlines: a refused sample of a new slot from the track's
// radar releases the coasting tick for that slot instead, so every slot that
// reached the tracker is answered, whatever the wall clock did. The coast
// to it is bounded: at most lost_after_s of coasting ticks, then the lost
// track's filters stand still and the rest of the stretch is passed at once.
//
// Threads: the real-time thread calls on_plan, on_sample, on_retire,
// coast_due and adopt_pending_params; the status thread reads the ledgers
// (relaxed atomics), drains events and the timing queues. Nothing here
// allocates, throws or logs on the real-time path.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <boost/lockfree/spsc_queue.hpp>

#include "als/approach/approach_reference.hpp"
#include "als/loop/aircraft_track.hpp"
#include "als/loop/reference.hpp"
#include "als/runtime/latency.hpp"
#include "als/runtime/metrics.hpp"
#include "als/tracker/command.hpp"
#include "als/tracker/core_settings.hpp"
#include "als/tracker/deadline_heap.hpp"
#include "als/tracker/id_index.hpp"

namespace als::tracker {

inline constexpr std::size_t kTrackStates = 4;    //!< TrackState's values
inline constexpr std::uint32_t kNoSlot = 0xFFFFFFFFU;

//! The time the core runs on [ns, monotonic].
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() const noexcept = 0;
};

//! CLOCK_MONOTONIC.
class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override;
};

//! One radar sample, off the wire.
struct RadarInput {
  std::uint32_t aircraft_id{0};
  std::uint64_t seq{0};              //!< [-] the radar's slot
  std::int64_t measured_at_ns{0};    //!< [ns] the sender's clock; echoed, never compared
  double altitude_m{0.0};            //!< [m]
  double range_m{0.0};               //!< [m]
  std::int64_t age_ns{0};            //!< [ns] source timestamp to arrival
  std::uint64_t writer{0};           //!< the DDS writer's instance handle (0: not known)
};

//! One approach plan, off the wire.
struct PlanInput {
  std::uint32_t aircraft_id{0};
  std::uint64_t revision{0};
  std::int64_t epoch_seq{0};
  Reference reference{};
  bool lockstep{false};              //!< ticks by samples only (ApproachPlan.lockstep)
  bool approach{false};              //!< PLAN_APPROACH: r from the range (the config's [approach])
  double deck_phase_rad{0.0};        //!< [rad] added to approach.deck_heave_phase_rad
  //! The approach geometry the plan was made for (its profile, glide slope,
  //! aim point and datum; the other fields unused) and the digest of all of it
  //! (0: not stated). A PLAN_APPROACH for another geometry is refused.
  ApproachGeometryParams geometry{};
  std::uint32_t geometry_digest{0};
};

//! An aircraft's plan as the lateral axis's core takes it: the same aircraft,
//! revision, epoch and lockstep, the reference the approach course (a hold
//! at 0 m), no approach of its own (the pitch axis's monitor runs it).
PlanInput lateral_plan_of(const PlanInput& p) noexcept;

//! The aircraft's last report (AircraftReport), off the wire.
struct ReportInput {
  std::uint32_t aircraft_id{0};
  std::uint64_t seq{0};              //!< [-] the radar sample it precedes
  bool coupled{false};
  bool flying_commands{false};
  bool on_ground{false};
};


//! Where commands go. Both return false when the write failed (counted).
class CommandSink {
 public:
  virtual ~CommandSink() = default;
  virtual bool send(const Command& c) noexcept = 0;
  //! The last command of a track that ends: written, then the instance retired.
  virtual bool send_final(const Command& c) noexcept = 0;
};

//! What the real-time thread tells the log.
struct Event {
  enum class Kind : std::uint8_t {
    kTrackCreated, kTrackDropped, kRejected, kStateChanged, kWriteFailed, kOverrun, kPlan, kTrackRetired,
    kPlanRejected, kPlanReplaced, kDisposeRefused, kOwnerChanged, kLedgerReclaimed, kApproachPhase, kWriterGone
  };
  static constexpr std::size_t kKinds = 15;
  Kind kind{};
  //! SampleFate for kRejected; the new TrackState for kStateChanged; the new
  //! ApproachPhase for kApproachPhase (its WaveOffReason in text[0])
  std::uint8_t detail{0};
  std::uint32_t aircraft_id{0};
  std::uint64_t seq{0};      //!< the sample's seq, the plan's revision; kPlanReplaced, kLedgerReclaimed: the id replaced
  double value{0.0};         //!< the offending altitude, the time in the old state [s], the overrun [ns], ...
  std::array<char, 192> text{};  //!< kPlanRejected: why
};

//! One aircraft's accounting and state, kept for the tracker's life (a
//! dropped and re-created track keeps counting here). Written by the
//! real-time thread, read by the status thread (relaxed: monotonic counters
//! or last values; exact once the real-time thread has stopped).
struct AircraftLedger {
  std::atomic<std::uint32_t> aircraft_id{0};
  std::atomic<bool> in_use{false};   //!< assigned to aircraft_id
  std::atomic<bool> active{false};   //!< has a live track
  std::atomic<int> state{static_cast<int>(TrackState::kAcquiring)};
  std::atomic<std::int64_t> state_since_ns{0};
  std::atomic<std::uint64_t> received{0}, commands{0}, coasted{0}, lost_ticks{0}, last_seq{0}, transitions{0},
      reacquisitions{0};
  std::array<std::atomic<std::uint64_t>, kSampleFates> by_fate{};
  std::array<std::atomic<std::uint64_t>, kTrackStates> commands_by_state{};  //!< commands sent, by the state that made them
  std::atomic<double> last_cmd_rad{0.0};
  std::atomic<std::uint64_t> plan_revision{0};  //!< of the plan in force (0: none)
  // The approach (PLAN_APPROACH): phase −1 when the plan is none.
  std::atomic<int> approach_phase{-1};
  std::atomic<int> waveoff_reason{0};
  std::atomic<double> time_to_go_s{0.0};
  std::atomic<std::uint64_t> approach_transitions{0}, waveoffs{0}, uncouples{0};
  // Real-time thread only.
  bool retired{false};               //!< disposed by the radar; a new plan or expiry lifts it
  std::uint32_t track_slot{kNoSlot}; //!< its live track in the track table
  std::uint32_t plan_slot{kNoSlot};  //!< its plan in the plan table
  bool has_plan() const noexcept { return plan_slot != kNoSlot; }
  std::int64_t retired_ns{0};        //!< when it was retired [ns]
  std::uint64_t owner{0};            //!< the writer that owns its radar instance (0: none yet)
  //! The lateral axis's filtered error of its last two slots (on_lateral),
  //! for the approach monitor: slot n's judges slot n − 1's.
  struct LateralSeen {
    std::uint64_t slot{0};
    double error_m{0.0};
    bool valid{false};
  };
  std::array<LateralSeen, 2> lateral{};
  std::int64_t last_active_ns{0};    //!< its last sample or plan [ns]

  void count(SampleFate f) noexcept {
    received.fetch_add(1, std::memory_order_relaxed);
    by_fate[static_cast<std::size_t>(f)].fetch_add(1, std::memory_order_relaxed);
  }
  SampleLedger snapshot() const noexcept;
};

//! When the core hands its commands to the sink.
enum class SendTiming : std::uint8_t {
  kInTick,    //!< at the end of the tick that made it: the send is part of the tick's compute
  kDeferred,  //!< queued in order; send_queued() sends them (the shell, before its writer's flush)
};

class TrackerCore {
 public:
  //! settings are taken as they are: validated when loaded (TrackerConfig::finalize).
  TrackerCore(const CoreSettings& settings, CommandSink& sink, const Clock& clock,
              SendTiming sends = SendTiming::kInTick);

  //! A plan: stored (and applied to the aircraft's live track), or counted
  //! as rejected with the reason as an event (invalid, or the plan table full).
  void on_plan(const PlanInput& plan) noexcept;
  //! A sample: its fate decided and counted; a command when it is used.
  void on_sample(const RadarInput& sample, std::int64_t now_ns) noexcept;
  //! A writer disposed the aircraft's instance: its track ends, if that
  //! writer owns it (writer 0: not known, taken as the owner).
  void on_retire(std::uint32_t aircraft_id, std::uint64_t writer, std::int64_t now_ns) noexcept;
  //! The aircraft's radar instance has no live writer (DDS: not alive, no
  //! writers), writer the last one that left (0: not known). When that is
  //! the owner, the owner is gone: a lockstep track ends; a real-time track
  //! loses its owner (the next writer's sample takes it). Another writer's
  //! leaving changes nothing (the notice may come after a new writer took
  //! the aircraft).
  void on_writers_gone(std::uint32_t aircraft_id, std::uint64_t writer, std::int64_t now_ns) noexcept;
  //! The aircraft's report: what the approach monitor reads after the next
  //! command; a touchdown ends the approach at once.
  void on_report(const ReportInput& report) noexcept;
  //! The lateral axis's core made its command of slot for the aircraft, with
  //! its filtered error [m]: the approach monitor of this (the pitch axis's)
  //! core judges slot n's wave-off on slot n − 1's (the two axes' samples of
  //! one slot may come in either order; the previous slot's is known to
  //! both, in lockstep as offline).
  void on_lateral(std::uint32_t aircraft_id, std::uint64_t slot, double error_m) noexcept;
  //! Coasting ticks for tracks whose deadline passed; drops silent tracks.
  void coast_due(std::int64_t now_ns) noexcept;
  //! SendTiming::kDeferred: sends the queued commands, oldest first, and
  //! counts them (sent, or a write failure); nothing to do otherwise.
  void send_queued() noexcept;
  //! The earliest deadline or expiry of a live track, or now + idle_ns.
  std::int64_t next_wake_ns(std::int64_t now_ns, std::int64_t idle_ns) const noexcept;

  //! Parameters for tracks created from now on (from any thread; non-blocking
  //! for the real-time thread, which picks them up in adopt_pending_params).
  //! Throws ParameterError (naming the field) for parameters validate() refuses.
  void set_pending_params(const AircraftTrack::Params& params);
  void adopt_pending_params() noexcept;

  //! From the status thread: pops every pending event.
  void drain_events(const std::function<void(const Event&)>& sink);
  //! From the status thread: moves the queued timings into the lifetime
  //! histograms and returns this period's samples [ns].
  struct PeriodTiming {
    std::vector<std::int64_t> compute_ns, age_ns;
  };
  PeriodTiming drain_timing();
  const runtime::LatencyHistogram& compute_histogram() const noexcept { return compute_hist_; }
  //! Each command's send through the sink (on DDS: the writer's
  //! serialisation, security encoding and history): inside the tick's
  //! compute with SendTiming::kInTick, in send_queued() when deferred.
  const runtime::LatencyHistogram& send_histogram() const noexcept { return send_hist_; }
  SendTiming send_timing() const noexcept { return send_timing_; }
  const runtime::LatencyHistogram& age_histogram() const noexcept { return age_hist_; }
  //! The same timings as Prometheus histograms, fed by the real-time thread
  //! (wait-free), read from any thread.
  const runtime::BucketHistogram& compute_buckets() const noexcept { return compute_buckets_; }
  const runtime::BucketHistogram& age_buckets() const noexcept { return age_buckets_; }

  //! Totals over the life of the tracker.
  struct Totals {
    std::uint64_t ticks, overruns, deadline_misses, coasted_ticks, lost_ticks, dropped, retired, write_failures,
        events_lost, plans_accepted, plans_rejected, plans_replaced, disposes_refused, ledgers_reclaimed,
        writers_gone;
    std::uint64_t commands_resent;  //!< lockstep: a resent sample answered again
    SampleLedger samples;  //!< every aircraft and the unattributed
  };
  Totals totals() const;
  //! Per aircraft id (in_use entries), the samples of ids beyond
  //! tables.max_ledgers, and the counts of ledgers reclaimed for other aircraft.
  std::span<const AircraftLedger> ledgers() const noexcept { return {ledgers_.get(), max_ledgers_}; }
  const AircraftLedger& unattributed() const noexcept { return unattributed_; }
  const AircraftLedger& reclaimed() const noexcept { return reclaimed_; }
  std::size_t active_tracks() const noexcept { return active_tracks_.load(std::memory_order_relaxed); }
  std::size_t max_aircraft() const noexcept { return tracks_.size(); }

 private:
  struct Track {
    AircraftTrack track;
    std::uint32_t id{0};
    bool active{false};
    bool lockstep{false};
    AircraftLedger* ledger{nullptr};
    TrackState last_state{TrackState::kAcquiring};
    std::uint64_t command_seq{0};
    std::int64_t last_measured_at_ns{0};
    std::int64_t next_deadline_ns{0};
    std::int64_t last_sample_ns{0};
    bool approach{false};             //!< its reference is approach's
    ApproachReference approach_reference{};
    ApproachObservation report{};     //!< the aircraft's last report
    Command last_command{};           //!< the last published (answered again on a lockstep resend)
    bool commanded{false};
  };
  //! A command on its way to the sink.
  struct Outgoing {
    Command cmd;
    AircraftLedger* ledger{nullptr};  //!< counts it once sent
    bool final{false};                //!< the track's last: written, then the instance retired
  };
  struct Plan {
    bool valid{false};
    PlanInput input{};
    std::int64_t stored_ns{0};
    AircraftLedger* ledger{nullptr};
  };

  //! The one place a sample's fate is decided; *track is set when it is used.
  SampleFate admit(const RadarInput& s, const RadarMeasurement& m, std::int64_t now_ns, Track** track,
                   AircraftLedger** ledger, AircraftTrack::Output* out) noexcept;
  Track* find(std::uint32_t id) noexcept;
  Track* track_of(const AircraftLedger& l) noexcept { return l.track_slot == kNoSlot ? nullptr : &tracks_[l.track_slot]; }
  const Plan* plan_of(const AircraftLedger& l) const noexcept {
    return l.plan_slot == kNoSlot ? nullptr : &plans_[l.plan_slot];
  }
  void release_plan(AircraftLedger& l) noexcept;
  //! The track's next deadline or expiry on the heap (a lockstep track has none).
  void schedule(Track& t) noexcept;
  Track* create(const RadarInput& s, const RadarMeasurement& first, AircraftLedger* ledger, std::int64_t now_ns) noexcept;
  //! The rules for a live track before its own checks: kUsed when they pass.
  SampleFate check_feed(Track& t, const RadarInput& s, std::int64_t now_ns) noexcept;
  //! How many slots a sample may be ahead of the track's last used one (the
  //! sequence-jump rule).
  std::uint64_t allowed_jump(const Track& t, std::int64_t now_ns) const noexcept;
  AircraftLedger* find_ledger(std::uint32_t id) noexcept;
  //! Finds or takes one (reclaiming an expired one); nullptr when the table is full.
  AircraftLedger* ledger_for(std::uint32_t id, std::int64_t now_ns) noexcept;
  //! A slot for a plan of l's aircraft: its own, a free one, or the oldest
  //! plan of an aircraft without a live track (replaced); nullptr when none.
  Plan* plan_slot_for(AircraftLedger& l, std::int64_t now_ns) noexcept;
  //! silent: dropped after silence (counted), else retired by the radar.
  void drop(Track& t, bool silent) noexcept;
  void publish(Track& t, const AircraftTrack::Output& o, std::int64_t start_ns) noexcept;
  //! Sent now (kInTick) or queued (kDeferred; a full queue is sent first).
  void hand_over(const Outgoing& out) noexcept;
  //! Through the sink: timed and counted.
  void send(const Outgoing& out) noexcept;
  //! Counts a coasting or lost tick (on_deadline: a deadline miss too) and publishes it.
  void publish_coasting(Track& t, const AircraftTrack::Output& o, std::int64_t start_ns, bool on_deadline) noexcept;
  //! Lockstep: coasts the track up to slot and publishes that tick; bounded
  //! (lost_after_s of coasting, then a lost track passes the rest at once).
  void coast_to(Track& t, std::uint64_t slot, std::int64_t start_ns) noexcept;
  void reject_plan(const PlanInput& p, const char* why) noexcept;
  //! The plan p applied to track t (its reference: the plan's or the approach's).
  void apply_plan(Track& t, const PlanInput& p) noexcept;
  //! The approach monitor after command cmd; fills its approach fields.
  void monitor_approach(Track& t, const AircraftTrack::Output& o, Command& cmd) noexcept;
  //! The ledger's approach figures; an event when the phase changed.
  void note_phase(Track& t, bool changed) noexcept;
  void reclaim(AircraftLedger& l) noexcept;  //!< moves its counts into reclaimed_ and zeroes them
  void emit(const Event& e) noexcept;

  CoreSettings config_;
  CommandSink& sink_;
  const Clock& clock_;
  SendTiming send_timing_;
  std::vector<Outgoing> outbox_;  //!< kDeferred: reserved once, never grown
  std::int64_t period_ns_;
  std::int64_t deadline_ns_;
  std::int64_t expire_ns_;
  std::uint64_t late_slots_;  //!< ⌈max_age_s / Δt⌉: how late a sample may be, in slots
  std::uint64_t lost_slots_;  //!< ⌈lost_after_s / Δt⌉

  std::vector<Track> tracks_;
  std::vector<Plan> plans_;
  std::size_t max_ledgers_;
  std::unique_ptr<AircraftLedger[]> ledgers_;
  IdIndex ledger_index_;                      //!< aircraft id → ledger (in_use ones)
  std::vector<std::uint32_t> free_tracks_, free_plans_, free_ledgers_;  //!< stacks of free slots
  DeadlineHeap deadlines_;                    //!< live non-lockstep tracks by their next deadline or expiry
  std::atomic<std::size_t> active_tracks_{0};
  AircraftLedger unattributed_{};  //!< samples of ids beyond tables.max_ledgers
  AircraftLedger reclaimed_{};     //!< the counts of ledgers reused for other aircraft

  // Parameter hand-off: the status thread builds (and so validates) a
  // prototype track from the new parameters, writes it to pending_ and sets
  // the flag; the real-time thread copies it when the flag is set (try-lock
  // box). A new track is a copy of the prototype: no validation, no throw
  // on the real-time path.
  std::atomic<bool> pending_ready_{false};
  std::atomic_flag pending_busy_ = ATOMIC_FLAG_INIT;
  AircraftTrack pending_{};
  AircraftTrack prototype_;
  ApproachGuidance approach_prototype_;
  std::uint32_t geometry_digest_;  //!< of config_.approach's geometry: what an approach plan must be made for

  // Sized with the tables: a status period's events and timings of every aircraft.
  boost::lockfree::spsc_queue<Event> events_;
  boost::lockfree::spsc_queue<std::uint32_t> compute_ns_;
  boost::lockfree::spsc_queue<std::uint32_t> age_ns_;
  boost::lockfree::spsc_queue<std::uint32_t> send_ns_;
  runtime::LatencyHistogram compute_hist_, age_hist_, send_hist_;  // status thread only
  runtime::BucketHistogram compute_buckets_{runtime::compute_time_histogram()};
  runtime::BucketHistogram age_buckets_{runtime::latency_histogram()};
  std::atomic<std::uint64_t> ticks_{0}, overruns_{0}, deadline_misses_{0}, coasted_{0}, lost_ticks_{0}, dropped_{0},
      retired_{0},
      write_failures_{0}, events_lost_{0}, plans_accepted_{0}, plans_rejected_{0}, plans_replaced_{0},
      disposes_refused_{0}, ledgers_reclaimed_{0}, writers_gone_{0}, resent_{0};
};

//! The lateral axis's core's sink: each bank command goes on to out, and
//! its filtered error to the pitch axis's core (on_lateral: its approach
//! monitor's lateral limit). The tracker's shell and the offline re-run of a
//! recording wire the two cores alike with it.
class LateralFeed final : public CommandSink {
 public:
  LateralFeed(CommandSink& out, TrackerCore& pitch) : out_(out), pitch_(pitch) {}
  bool send(const Command& c) noexcept override {
    pitch_.on_lateral(c.aircraft_id, c.slot, c.ze_m);
    return out_.send(c);
  }
  bool send_final(const Command& c) noexcept override { return out_.send_final(c); }

 private:
  CommandSink& out_;
  TrackerCore& pitch_;
};

}  // namespace als::tracker
