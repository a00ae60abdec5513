// The runtime shared by tracker and sim: exact percentiles, the
// fixed-memory histogram against them, the approach plan on the wire, the
// shards of a fleet, the status pages put together.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <type_traits>
#include <variant>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "als/blocks/parameter_error.hpp"
#include "als/blocks/random.hpp"
#include "als/config/config.hpp"
#include "als/runtime/dds_settings.hpp"
#include "als/tracker/config.hpp"
#include "als/status/fleet_table.hpp"
#include "als/runtime/latency.hpp"
#include "als/runtime/realtime.hpp"
#include "als/runtime/wire_json.hpp"
#include "als/runtime/wire_plan.hpp"
#include "als_dds/wire_fields.hpp"
#include "als/approach/aircraft_coupler.hpp"
#include "als/approach/approach_guidance.hpp"
#include "als/loop/aircraft_track.hpp"

namespace als::runtime {
namespace {

TEST(Percentiles, NearestRank) {
  std::vector<std::int64_t> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(i);
  const auto p = percentiles(v);
  EXPECT_EQ(p.count, 1000U);
  EXPECT_EQ(p.p50_ns, 500);
  EXPECT_EQ(p.p90_ns, 900);
  EXPECT_EQ(p.p99_ns, 990);
  EXPECT_EQ(p.p999_ns, 999);
  EXPECT_EQ(p.max_ns, 1000);
  EXPECT_EQ(percentiles({}).count, 0U);
}

TEST(LatencyHistogram, AgreesWithExactPercentilesWithinItsResolution) {
  // Log-normal-ish latencies from 20 µs to tens of ms.
  Xoshiro256ss rng(4);
  LatencyHistogram h;
  std::vector<std::int64_t> v;
  for (int i = 0; i < 200000; ++i) {
    const double x = 50'000.0 * std::exp(0.8 * rng.gaussian());
    v.push_back(static_cast<std::int64_t>(x));
    h.record(v.back());
  }
  const auto exact = percentiles(v);
  const auto approx = h.percentiles();
  EXPECT_EQ(approx.count, exact.count);
  for (auto [a, e] : {std::pair{approx.p50_ns, exact.p50_ns}, {approx.p90_ns, exact.p90_ns},
                      {approx.p99_ns, exact.p99_ns}, {approx.p999_ns, exact.p999_ns}})
    EXPECT_NEAR(a, e, e / 64.0) << e;  // one sub-bucket: 1/64
  EXPECT_EQ(approx.max_ns, exact.max_ns);
}

TEST(ApproachPlan, RoundTripsThroughTheWire) {
  Reference r;
  r.kind = Reference::Kind::kRamp;
  r.start_m = 60.0;
  r.start_time_s = 5.0;
  r.ramp_rate_m_s = -3.0;
  r.ramp_clamped = true;
  r.ramp_end_m = 0.5;
  r.sine_amplitude_m = 2.0;
  const auto w = to_wire(r, 7, 3, 11);
  EXPECT_EQ(w.aircraft_id, 7U);
  EXPECT_EQ(w.kind, als_wire_PLAN_RAMP);
  const auto back = from_wire(w);
  EXPECT_EQ(back.kind, r.kind);
  for (double t : {0.0, 4.0, 6.0, 30.0}) EXPECT_EQ(back.at(t), r.at(t)) << t;
  EXPECT_EQ(back.sine_amplitude_m, 2.0);
}

// The wire's enumerator names are libals' own, one for one.
TEST(WireFields, EnumeratorNamesAreTheLibrarys) {
  for (std::size_t k = 0; k < wire::kTrackStateNames.size(); ++k)
    EXPECT_EQ(wire::kTrackStateNames[k], to_string(static_cast<TrackState>(k)));
  for (std::size_t k = 1; k < wire::kApproachPhaseNames.size(); ++k)
    EXPECT_EQ(wire::kApproachPhaseNames[k], to_string(*phase_from_wire(static_cast<als_wire_ApproachPhase>(k))));
  for (std::size_t k = 0; k < wire::kWaveOffReasonNames.size(); ++k)
    EXPECT_EQ(wire::kWaveOffReasonNames[k], to_string(static_cast<WaveOffReason>(k)));
  for (std::size_t k = 0; k < wire::kUncoupleReasonNames.size(); ++k)
    EXPECT_EQ(wire::kUncoupleReasonNames[k], to_string(static_cast<UncoupleReason>(k)));
  EXPECT_EQ(wire::name_of(static_cast<als_wire_WaveOffReason>(7)), "unknown");  // beyond the enumerators, within the type's range
  // The lateral limit's wave-off has no enumerator of the deployed enum: the
  // wire says WAVEOFF_NONE in PHASE_WAVE_OFF, and reads it back as lateral.
  EXPECT_EQ(to_wire(WaveOffReason::kLateral), als_wire_WAVEOFF_NONE);
  EXPECT_EQ(waveoff_from_wire(als_wire_PHASE_WAVE_OFF, als_wire_WAVEOFF_NONE), WaveOffReason::kLateral);
  EXPECT_EQ(waveoff_from_wire(als_wire_PHASE_TEN_SECOND, als_wire_WAVEOFF_NONE), WaveOffReason::kNone);
  for (std::size_t k = 0; k < wire::kWaveOffReasonNames.size(); ++k) {
    const auto r = static_cast<WaveOffReason>(k);
    EXPECT_EQ(static_cast<std::size_t>(to_wire(r)), k) << "the deployed reasons keep their values";
    if (r != WaveOffReason::kNone) {
      EXPECT_EQ(waveoff_from_wire(als_wire_PHASE_WAVE_OFF, to_wire(r)), r);
    }
  }
}

// JSON and its schema name every member of the field list, and nothing else.
template <class S>
void expect_json_is_the_field_list(const nlohmann::json& j, const nlohmann::json& schema) {
  const S s{};
  std::set<std::string> names;
  wire::for_each_field(s, [&](const char* name, const char*, const auto&) { names.insert(name); });
  std::set<std::string> keys, props, required;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  for (const auto& [k, v] : schema["properties"].items()) props.insert(k);
  for (const auto& k : schema["required"]) required.insert(k.get<std::string>());
  EXPECT_EQ(keys, names);
  EXPECT_EQ(props, names);
  EXPECT_EQ(required, names);
}

TEST(WireJson, EveryMemberByItsIdlName) {
  als_wire_PitchCommand c{};
  c.state = als_wire_TRACK_COASTING;
  c.approach_phase = als_wire_PHASE_TEN_SECOND;
  c.waveoff_reason = als_wire_WAVEOFF_SINK_RATE;
  const auto j = to_json(c);
  EXPECT_EQ(j["state"], "coasting");
  EXPECT_EQ(j["approach_phase"], "ten-second");
  EXPECT_EQ(j["waveoff_reason"], "sink-rate");
  expect_json_is_the_field_list<als_wire_PitchCommand>(j, pitch_command_schema());
  expect_json_is_the_field_list<als_wire_RadarSample>(to_json(als_wire_RadarSample{}), radar_sample_schema());
  expect_json_is_the_field_list<als_wire_ApproachPlan>(to_json(als_wire_ApproachPlan{}), approach_plan_schema());
  expect_json_is_the_field_list<als_wire_AircraftTruth>(to_json(als_wire_AircraftTruth{}), aircraft_truth_schema());
  expect_json_is_the_field_list<als_wire_AircraftReport>(to_json(als_wire_AircraftReport{}), aircraft_report_schema());
  EXPECT_EQ(pitch_command_schema()["properties"]["error_rate_m_s"]["description"], "[m/s]");
  const auto state_enum = pitch_command_schema()["properties"]["state"]["enum"];
  EXPECT_EQ(state_enum, nlohmann::json({"acquiring", "tracking", "coasting", "lost"}));
}

TEST(LatencyHistogram, SmallValuesAreExactAndMergeAdds) {
  LatencyHistogram a, b;
  for (int i = 0; i < 10; ++i) a.record(7);
  for (int i = 0; i < 30; ++i) b.record(40);
  a.merge(b);
  EXPECT_EQ(a.count(), 40U);
  EXPECT_EQ(a.percentiles().p50_ns, 40);
  a.record(-5);  // clamps to 0
  EXPECT_EQ(a.count(), 41U);
}


TEST(ShardSettings, RangesAndHashesSplitTheIds) {
  ShardSettings s;
  EXPECT_EQ(s.shard_of(12345), 0U) << "one shard: everything in it";
  EXPECT_EQ(s.partition(0), "") << "one shard: the default partition";
  s.count = 2;
  s.range_size = 100;
  EXPECT_EQ(s.shard_of(1), 0U);
  EXPECT_EQ(s.shard_of(100), 0U);
  EXPECT_EQ(s.shard_of(101), 1U);
  EXPECT_EQ(s.shard_of(200), 1U);
  EXPECT_EQ(s.shard_of(201), 0U) << "the ranges repeat";
  EXPECT_EQ(s.partition(1), "als.shard.1");
  s.by = "hash";
  s.count = 4;
  std::array<int, 4> per{};
  for (std::uint32_t id = 1; id <= 4000; ++id) ++per[s.shard_of(id)];
  for (int n : per) EXPECT_NEAR(n, 1000, 100) << "a hash spreads neighbouring ids";
}

TEST(ShardSettings, ValidateNamesTheField) {
  ShardSettings s;
  s.count = 2;
  s.index = 2;
  try {
    s.validate();
    FAIL() << "index 2 of 2 shards";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("index"), std::string::npos) << e.what();
  }
  s.index = 1;
  s.by = "modulo";
  EXPECT_THROW(s.validate(), std::exception);
}

TEST(StatusAssembler, PutsAPublicationTogetherFromItsPages) {
  std::array<als_wire_AircraftStatus, 130> aircraft{};
  for (std::uint32_t k = 0; k < aircraft.size(); ++k) aircraft[k].aircraft_id = k + 1;
  const auto page = [&](std::uint32_t tracker, std::uint32_t p, std::int64_t stamp) {
    als_wire_TrackerStatus s{};
    s.tracker_id = tracker;
    s.page = p;
    s.pages = 3;
    s.aircraft_total = 130;
    s.stamp_ns = stamp;
    const std::uint32_t first = p * 64, n = std::min<std::uint32_t>(64, 130 - first);
    s.aircraft._buffer = aircraft.data() + first;
    s.aircraft._length = s.aircraft._maximum = n;
    return s;
  };
  StatusAssembler a;
  EXPECT_FALSE(a.add(page(1, 0, 10)));
  EXPECT_FALSE(a.add(page(1, 2, 10)));
  EXPECT_FALSE(a.add(page(2, 0, 99))) << "another tracker's pages are its own";
  EXPECT_FALSE(a.add(page(1, 2, 10))) << "a re-delivery completes nothing";
  const auto whole = a.add(page(1, 1, 10));
  ASSERT_TRUE(whole);
  ASSERT_EQ((*whole)["aircraft"].size(), 130U);
  for (std::uint32_t k = 0; k < 130; ++k) EXPECT_EQ((*whole)["aircraft"][k]["aircraft_id"], k + 1);
  EXPECT_EQ((*whole)["pages"], 3);
  EXPECT_FALSE(whole->contains("page"));
  // A newer publication abandons an incomplete older one.
  EXPECT_FALSE(a.add(page(1, 0, 20)));
  EXPECT_FALSE(a.add(page(1, 1, 30)));
  EXPECT_FALSE(a.add(page(1, 2, 30)));
  EXPECT_TRUE(a.add(page(1, 0, 30)));
}

}  // namespace
}  // namespace als::runtime

namespace als::runtime {
namespace {

TEST(FleetTable, PutsTheMostUrgentAircraftFirstAcrossTrackers) {
  const auto tracker = [](unsigned id, std::vector<std::pair<unsigned, std::string>> aircraft) {
    als_wire_TrackerStatus s{};
    s.tracker_id = id;
    std::vector<als_wire_AircraftStatus> a(aircraft.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      a[k].aircraft_id = aircraft[k].first;
      a[k].state = aircraft[k].second == "lost"       ? als_wire_TRACK_LOST
                   : aircraft[k].second == "coasting" ? als_wire_TRACK_COASTING
                                                       : als_wire_TRACK_TRACKING;
    }
    s.aircraft._buffer = a.data();
    s.aircraft._length = s.aircraft._maximum = static_cast<std::uint32_t>(a.size());
    auto j = to_json(s);
    j["wall_time"] = "2026-12-17T00:00:00.000Z";
    return j;
  };
  const std::map<unsigned, nlohmann::json> fleet{{1, tracker(1, {{11, "tracking"}, {12, "lost"}})},
                                                 {2, tracker(2, {{21, "coasting"}, {22, "tracking"}})}};
  const std::string t = status::fleet_table(fleet);
  EXPECT_NE(t.find("als tracker 1"), std::string::npos) << t;
  EXPECT_NE(t.find("als tracker 2"), std::string::npos) << t;
  const auto row = [&](const char* id_state) { return t.find(id_state); };
  // lost (12) before coasting (21) before the tracking ones, whatever their tracker.
  EXPECT_LT(row("12  lost"), row("21  coasting")) << t;
  EXPECT_LT(row("21  coasting"), row("11  tracking")) << t;
  EXPECT_LT(row("21  coasting"), row("22  tracking")) << t;
  EXPECT_NE(t.find("\033[1;31m"), std::string::npos) << "the lost and coasting rows in red";
}

TEST(CpuLatencyRequest, HoldsTheLimitWhileItLivesAndNamesTheFieldWhenRefused) {
  RealtimeSettings s;
  s.cpu_latency_us = -2;
  EXPECT_THROW(s.validate(), ParameterError);
  const auto before = CpuLatencyRequest::current_us();
  if (before < 0 || ::access("/dev/cpu_dma_latency", W_OK) != 0) {
    const CpuLatencyRequest refused(0);
    EXPECT_FALSE(refused.held());
    EXPECT_NE(refused.warning().find("realtime.cpu_latency_us"), std::string::npos) << refused.warning();
    GTEST_SKIP() << "no write access to /dev/cpu_dma_latency";
  }
  {
    const CpuLatencyRequest none(-1);
    EXPECT_FALSE(none.held());
    EXPECT_EQ(none.asked_us(), -1);
    EXPECT_TRUE(none.warning().empty());
    const CpuLatencyRequest request(0);
    ASSERT_TRUE(request.held()) << request.warning();
    EXPECT_EQ(request.asked_us(), 0);
    EXPECT_EQ(CpuLatencyRequest::current_us(), 0);
  }
  // Released with the request (unless another process holds 0 of its own).
  const auto after = CpuLatencyRequest::current_us();
  EXPECT_TRUE(after == before || before == 0) << "before " << before << " us, after " << after << " us";
}

}  // namespace
}  // namespace als::runtime

namespace als::tracker {
namespace {

// A reload hands track_params() and lateral_track_params() to the running
// cores (new tracks take them) and
// sets the log level; the table's applied_on_reload marks must say exactly
// that, key by key: change each key alone and see what it moves.
TEST(TrackerConfig, WhatAReloadAppliesIsWhatTheTableMarks) {
  const TrackerConfig base = load_tracker_config(std::nullopt, {});
  const auto base_params = base.track_params();
  const auto base_lateral = base.lateral_track_params();
  const auto moves = [&](const TrackerConfig& c) {
    return !(c.track_params() == base_params) || !(c.lateral_track_params() == base_lateral);
  };
  // In track_params() too, but read once at start: the core's period and its expiry rule.
  const std::set<std::string> fixed_at_start = {"loop.dt_s", "track.expire_after_s"};
  std::size_t applied = 0;
  for (const auto& e : tracker_parameter_table().entries()) {
    TrackerConfig changed = base;
    std::visit(
        [&](auto* field) {
          using Field = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<Field, bool>) *field = !*field;
          else if constexpr (std::is_same_v<Field, double>) *field = std::isfinite(*field) ? *field * 1.5 + 0.25 : 1.0;
          else if constexpr (std::is_same_v<Field, std::string>)
            *field = e.name() == "track.lost_policy" ? (*field == "wave-off" ? "hold-decaying" : "wave-off") : *field + "-x";
          else *field += 1;
        },
        e.ref(&changed));
    // As a reload loads it: finalized (derived values follow, e.g. the
    // onboard model the aircraft's); a value finalize() refuses is judged raw.
    bool moves_tracks = false;
    try {
      TrackerConfig loaded = changed;
      loaded.loop.explicitly_set.insert(e.name());
      loaded.finalize();
      moves_tracks = moves(loaded);
    } catch (const std::exception&) {
      try {
        moves_tracks = moves(changed);
      } catch (const std::exception&) {
        moves_tracks = true;  // track_params() reads it (and refuses the changed value)
      }
    }
    const bool expected = (moves_tracks && !fixed_at_start.contains(e.name())) || e.name() == "daemon.log_level";
    EXPECT_EQ(e.applied_on_reload, expected) << e.name() << (moves_tracks ? " moves the tracks' parameters" : " does not move the tracks' parameters");
    EXPECT_EQ(tracker_parameter_table().restart_keys(base, changed),
              expected ? std::vector<std::string>{} : std::vector<std::string>{e.name()})
        << e.name();
    applied += e.applied_on_reload;
  }
  EXPECT_GT(applied, 20u) << "the gains, the track's rules and the checks are reloadable";
}

TEST(TrackerConfig, SpinMustFitInAPeriod) {
  // realtime.spin_s polls spin_s either side of the due time: at most Δt/4.
  for (const char* bad : {"realtime.spin_s=0.02", "realtime.spin_s=-0.001", "realtime.spin_s=nan"}) {
    try {
      load_tracker_config(std::nullopt, {bad});
      FAIL() << bad;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("spin_s"), std::string::npos) << e.what();
    }
  }
  EXPECT_DOUBLE_EQ(load_tracker_config(std::nullopt, {"realtime.spin_s=0.001"}).realtime.spin_s, 0.001);
  EXPECT_DOUBLE_EQ(load_tracker_config(std::nullopt, {}).realtime.spin_s, 0.0) << "off unless configured";
}

TEST(TrackerConfig, SharedMemoryOnlyWithoutShards) {
  // Cyclone's shared memory hands a sample to every reader of its topic on
  // the host, whatever the partition: a shard would receive the others'.
  try {
    load_tracker_config(std::nullopt, {"dds.shared_memory=true", "shard.count=2"});
    FAIL() << "shared memory with two shards accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("dds.shared_memory"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("partition"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(load_tracker_config(std::nullopt, {"dds.shared_memory=true"}).dds.shared_memory);
  EXPECT_FALSE(load_tracker_config(std::nullopt, {}).dds.shared_memory) << "off unless configured";
}

}  // namespace
}  // namespace als::tracker
