// libFuzzer: the tracker's core under several radar writers, approach plans
// and disposes of any content and order, on a manual clock: what a known
// but broken or hostile feed can send.
//
// Each 24-byte record: op (1), writer (1), aircraft (1), flags (1), seq
// delta (int16, 2), clock step (uint16 ms, 2), altitude (f64, 8), age or
// plan value (f64, 8). Invariants checked after every record:
//   - every sample is counted once: Σ received over every ledger (with the
//     unattributed and reclaimed) = samples fed, and each balances;
//   - every command is finite and names an aircraft that was fed;
//   - a command that answers a sample answers the owner's: a foreign
//     writer's sample is never used;
//   - the tables stay bounded (live tracks ≤ tables.max_aircraft).

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "fuzz_input.hpp"
#include <map>
#include <set>

#include "als/tracker/core.hpp"

namespace {

using als::fuzz::require;
using als::fuzz::take;

class ManualClock final : public als::tracker::Clock {
 public:
  std::int64_t now_ns() const noexcept override { return now; }
  std::int64_t now{1'000'000'000};
};

class CheckingSink final : public als::tracker::CommandSink {
 public:
  bool send(const als::tracker::Command& c) noexcept override {
    require(std::isfinite(c.pitch_cmd_rad) && std::isfinite(c.reference_m) && std::isfinite(c.ze_m));
    require(fed.count(c.aircraft_id) == 1);
    ++sent;
    return true;
  }
  bool send_final(const als::tracker::Command& c) noexcept override {
    require(fed.count(c.aircraft_id) == 1);
    return true;
  }
  std::set<std::uint32_t> fed;
  std::uint64_t sent{0};
};

const als::tracker::CoreSettings& config() {
  static const als::tracker::CoreSettings c = [] {
    als::tracker::CoreSettings t;
    t.track.lost_after_s = 0.25;
    t.track.expire_after_s = 1.0;
    t.track.validate();
    // Small tables, so that inputs fill them (and reclaim and replace).
    t.max_aircraft = 16;
    t.max_ledgers = 48;
    return t;
  }();
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace als::tracker;
  ManualClock clock;
  CheckingSink sink;
  TrackerCore core(config(), sink, clock);
  std::map<std::uint32_t, std::uint64_t> seq;  // per aircraft
  std::uint64_t fed = 0;
  constexpr std::size_t kRecord = 1 + 1 + 1 + 1 + 2 + 2 + 8 + 8;
  const std::uint8_t* p = data;
  for (std::size_t left = size; left >= kRecord; left -= kRecord) {
    const auto op = take<std::uint8_t>(p);
    const std::uint64_t writer = 1 + take<std::uint8_t>(p) % 4;  // four writers
    const auto aircraft_byte = take<std::uint8_t>(p);
    const auto flags = take<std::uint8_t>(p);
    const auto delta = take<std::int16_t>(p);
    const auto step_ms = take<std::uint16_t>(p);
    const auto altitude = take<double>(p);
    const auto value = take<double>(p);
    // Mostly a few aircraft; now and then any id (a flood of ids).
    const std::uint32_t id = (flags & 0x80) ? 1000U + aircraft_byte * 257U : 1U + aircraft_byte % 6;
    clock.now += static_cast<std::int64_t>(step_ms % 200) * 1'000'000;
    auto& s = seq[id];
    s = static_cast<std::uint64_t>(static_cast<std::int64_t>(s) + delta);
    switch (op % 4) {
      case 0:
      case 1: {  // a radar sample
        RadarInput in;
        in.aircraft_id = id;
        in.seq = s;
        in.measured_at_ns = clock.now;
        in.altitude_m = altitude;
        in.range_m = (flags & 0x40) != 0 ? std::fmod(std::fabs(value), 5000.0) : 1000.0;  // an approach's range
        in.age_ns = std::isfinite(value) ? static_cast<std::int64_t>(std::fmod(value, 10.0) * 1e9) : 0;
        in.writer = writer;
        sink.fed.insert(id);
        const auto used_before = core.totals().samples.of(als::SampleFate::kUsed);
        core.on_sample(in, clock.now);
        ++fed;
        if (core.totals().samples.of(als::SampleFate::kUsed) > used_before) {
          const AircraftLedger* owner = nullptr;
          for (const auto& l : core.ledgers())
            if (l.in_use.load() && l.aircraft_id.load() == id) owner = &l;
          require(owner != nullptr && owner->owner == writer);  // only the owner's samples are used
        }
        break;
      }
      case 2: {  // an approach plan
        PlanInput plan;
        plan.aircraft_id = id;
        plan.revision = flags & 0x0F;
        plan.epoch_seq = delta;
        plan.lockstep = (flags & 0x10) != 0;
        plan.reference.kind = static_cast<als::Reference::Kind>(aircraft_byte % 4);
        plan.reference.start_m = altitude;
        plan.reference.step_height_m = value;
        plan.reference.ramp_rate_m_s = -1.0;
        plan.approach = (flags & 0x40) != 0;
        plan.deck_phase_rad = value;
        sink.fed.insert(id);
        core.on_plan(plan);
        break;
      }
      case 3:  // a dispose, the aircraft's report, or time passing
        if (flags & 0x20) {
          core.on_retire(id, writer, clock.now);
        } else if (flags & 0x40) {
          core.on_report({id, static_cast<std::uint64_t>(delta), (flags & 0x01) != 0, (flags & 0x02) != 0,
                          (flags & 0x04) != 0});
        } else {
          core.coast_due(clock.now);
        }
        break;
    }
    const auto t = core.totals();
    require(t.samples.received == fed);
    require(t.samples.balanced());
    require(core.active_tracks() <= core.max_aircraft());
    std::size_t active = 0;
    for (const auto& l : core.ledgers()) {
      if (l.in_use.load()) require(l.snapshot().balanced());
      active += l.active.load() ? 1U : 0U;
    }
    require(active == core.active_tracks());  // the slot bookkeeping agrees with the ledgers
    core.drain_events([](const Event&) {});
    core.drain_timing();
  }
  return 0;
}
