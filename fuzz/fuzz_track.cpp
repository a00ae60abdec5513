// libFuzzer: radar samples (and missed deadlines) of any content and order
// into the sample checks and AircraftTrack, the path every radar byte takes
// in als-tracker before a filter sees it.
//
// Each 26-byte record: op (1), seq delta (int8, 1), altitude (f64, 8),
// range (f64, 8), age (f64, 8). Invariants checked on every step:
//   - the ledger balances: received = used + superseded + rejected;
//   - a used sample is finite and in range, and its command is finite;
//   - no bad sample ever changes the filters' state;
//   - coasting and lost commands are finite.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "fuzz_input.hpp"

#include "als/loop/aircraft_track.hpp"

namespace {

using als::fuzz::require;
using als::fuzz::take;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const als::AircraftTrack::Params params = [] {
    als::AircraftTrack::Params p;
    p.control.noise_filter_enabled = true;
    p.lost_after_s = 0.25;
    p.expire_after_s = 1.0;
    p.validation.max_age_s = 0.5;
    return p;
  }();
  als::AircraftTrack track(params);
  als::SampleLedger ledger;
  bool started = false;
  std::uint64_t seq = 1000;
  constexpr std::size_t kRecord = 1 + 1 + 8 + 8 + 8;
  const std::uint8_t* p = data;
  for (std::size_t left = size; left >= kRecord; left -= kRecord) {
    const auto op = take<std::uint8_t>(p);
    const auto delta = take<std::int8_t>(p);
    als::RadarMeasurement m;
    m.altitude_m = take<double>(p);
    m.range_m = take<double>(p);
    m.age_s = take<double>(p);
    seq = static_cast<std::uint64_t>(static_cast<std::int64_t>(seq) + delta);
    m.seq = seq;
    if (op % 4 == 0 && started) {  // a missed deadline
      const auto o = track.coast();
      require(std::isfinite(o.command.pitch_cmd_rad));
      continue;
    }
    if (op % 16 == 1) {  // a new plan
      als::Reference r;
      r.kind = static_cast<als::Reference::Kind>(op / 16 % 4);
      r.start_m = std::isfinite(m.range_m) ? std::fmod(m.range_m, 1e4) : 0.0;
      track.set_plan(r, static_cast<std::int64_t>(seq));
    }
    auto fate = als::check_measurement(m, params.validation);
    if (fate == als::SampleFate::kUsed) {
      if (!started) {
        track.start(m);
        started = true;
      }
      const auto before = track.controller().state();
      als::AircraftTrack::Output out;
      fate = track.on_sample(m, &out);
      if (fate == als::SampleFate::kUsed) {
        require(std::isfinite(m.altitude_m) && m.altitude_m >= params.validation.min_altitude_m &&
                m.altitude_m <= params.validation.max_altitude_m);
        require(std::isfinite(out.command.pitch_cmd_rad));
      } else {
        require(track.controller().state() == before);
      }
    }
    ledger.count(fate);
    require(ledger.balanced());
  }
  return 0;
}
