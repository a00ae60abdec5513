#include "als/sim/summary.hpp"

#include <cstdio>

#include "als/loop/aircraft_track.hpp"

namespace als::sim {
namespace {

void print_percentiles(const char* label, const runtime::Percentiles& r) {
  std::printf("    %s: p50 %.1f us, p90 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us (n = %llu)\n", label,
              r.p50_ns / 1e3, r.p90_ns / 1e3, r.p99_ns / 1e3, r.p999_ns / 1e3, r.max_ns / 1e3,
              static_cast<unsigned long long>(r.count));
}

}  // namespace

nlohmann::json Summary::to_json() const {
  nlohmann::json j;
  j["mode"] = sim::to_string(mode);
  j["scenario"] = scenario;
  j["dt_s"] = dt_s;
  j["samples"] = samples;
  j["stopped_early"] = stopped_early;
  j["tracker_writers_lost_liveliness"] = tracker_writers_lost_liveliness;
  j["tracker_deadline_misses"] = tracker_deadline_misses;
  if (mode == Mode::kRealtime) {
    j["publish_lateness"] = publish_lateness.to_json();
    j["sim_overruns"] = sim_overruns;
    j["command_delivery"] = command_delivery.to_json();
  }
  j["round_trip"] = round_trip.to_json();
  j["missing_commands"] = missing_commands;
  j["lost_commands"] = lost_commands;
  if (lateral) j["missing_bank_commands"] = missing_bank_commands;
  j["aircraft"] = nlohmann::json::array();
  for (const auto& a : aircraft) {
    nlohmann::json x;
    x["aircraft_id"] = a.aircraft_id;
    x["commands"] = a.on_time + a.late;
    x["on_time"] = a.on_time;
    x["late_commands"] = a.late;
    x["coasting_commands"] = a.coasting;
    x["stale_commands"] = a.stale;
    x["injected_nonfinite"] = a.injected_nonfinite;
    x["missing_commands"] = a.missing;
    x["lost_commands"] = a.lost;
    x["radar_messages_sent"] = a.radar_messages_sent;
    x["nonfinite_messages"] = a.nonfinite_messages;
    x["outlier_messages"] = a.outlier_messages;
    x["finite_duplicates"] = a.finite_duplicates;
    x["bad_samples_used"] = a.bad_samples_used;
    x["max_command_gap_s"] = a.max_command_gap_s;
    x["tracker_writers_seen"] = a.tracker_writers_seen;
    const auto& f = a.faults;
    x["faults"] = {{"samples", f.samples},     {"stopped", f.stopped},       {"bursts", f.bursts},
                   {"burst_dropped", f.burst_dropped}, {"dropped", f.dropped}, {"frozen", f.frozen},
                   {"nonfinite", f.nonfinite}, {"outliers", f.outliers},     {"duplicates", f.duplicates},
                   {"delayed", f.delayed},     {"reordered", f.reordered}};
    x["left_tracking"] = a.left_tracking;
    if (a.bank)
      x["bank"] = {{"on_time", a.bank->on_time}, {"late", a.bank->late}, {"coasting", a.bank->coasting},
                   {"lost", a.bank->lost}, {"missing", a.bank->missing}, {"round_trip", a.bank->round_trip.to_json()}};
    // The wire's TrackState has libals' order (runtime/wire_plan.hpp's to_wire).
    for (std::size_t s = 0; s < 4; ++s)
      x["commands_by_state"][std::string(to_string(static_cast<TrackState>(s)))] = a.commands_by_state[s];
    x["round_trip"] = a.round_trip.to_json();
    x["final_altitude_m"] = a.final_altitude_m;
    x["final_reference_m"] = a.final_reference_m;
    if (a.step)
      x["step"] = {{"overshoot_pct", a.step->overshoot_pct}, {"rise_10_90_s", a.step->rise_10_90_s},
                   {"settling_5pct_s", a.step->settling_5pct_s}};
    x["tracking_cost_m2s"] = a.tracking_cost_m2s;
    if (a.runway_m) {
      x["runway_m"] = *a.runway_m;
      x["touchdown"] = a.touchdown ? nlohmann::json{{"time_s", a.touchdown->time_s},
                                                    {"sink_rate_m_s", a.touchdown->sink_rate_m_s}}
                                   : nlohmann::json(nullptr);
    }
    if (a.approach) {
      const auto& o = *a.approach;
      x["approach"] = {{"run", o.index}, {"touched_down", o.touched_down}, {"waved_off", o.waved_off},
                       {"waveoff_reason", to_string(o.waveoff_reason)}, {"waveoff_time_to_go_s", o.waveoff_time_to_go_s},
                       {"touchdown_time_s", o.touchdown_time_s}, {"touchdown_point_m", o.touchdown_point_m},
                       {"sink_rate_m_s", o.sink_rate_m_s}, {"wire", o.wire},
                       {"undershoot", o.undershoot}, {"landing", landing_of(o, profile)},
                       {"max_abs_error_window_m", o.max_abs_error_window_m}, {"samples", o.samples},
                       {"phase", to_string(o.phase)}, {"tilts", a.tilts}};
      if (lateral) {
        x["approach"]["touchdown_lateral_m"] = o.touchdown_lateral_m;
        x["approach"]["touchdown_crab_rad"] = o.touchdown_crab_rad;
      }
    }
    j["aircraft"].push_back(x);
  }
  return j;
}

void Summary::print() const {
  std::printf("als-sim %s, scenario %s: %llu samples%s\n", sim::to_string(mode), scenario.c_str(),
              static_cast<unsigned long long>(samples), stopped_early ? " (stopped early)" : "");
  if (mode == Mode::kRealtime) {
    std::printf("  radar samples: %llu sim overruns\n", static_cast<unsigned long long>(sim_overruns));
    print_percentiles("publish lateness", publish_lateness);
    print_percentiles("command delivery", command_delivery);
  }
  if (aircraft.size() > 1) {
    std::printf("  %zu aircraft: missing %llu, lost %llu\n", aircraft.size(),
                static_cast<unsigned long long>(missing_commands), static_cast<unsigned long long>(lost_commands));
    print_percentiles("round trip, every aircraft", round_trip);
  }
  for (const auto& a : aircraft) {
    std::printf("  aircraft %u: commands %llu (late %llu, coasting %llu), missing %llu, final altitude %.4f m "
                "(reference %.4f m), cost int (r-z)^2 dt %.4f m^2 s\n",
                a.aircraft_id, static_cast<unsigned long long>(a.on_time + a.late),
                static_cast<unsigned long long>(a.late), static_cast<unsigned long long>(a.coasting),
                static_cast<unsigned long long>(a.missing), a.final_altitude_m, a.final_reference_m,
                a.tracking_cost_m2s);
    print_percentiles("round trip", a.round_trip);
    if (a.runway_m) {
      if (a.touchdown)
        std::printf("    touchdown on the runway (%.1f m) at t = %.2f s, sinking %.2f m/s; on the ground after\n",
                    *a.runway_m, a.touchdown->time_s, a.touchdown->sink_rate_m_s);
      else
        std::printf("    airborne at the end, %.2f m above the runway\n", a.final_altitude_m - *a.runway_m);
    }
    if (a.step)
      std::printf("    step: overshoot %.1f %%, rise 10-90 %% %.2f s, settling %.2f s\n", a.step->overshoot_pct,
                  a.step->rise_10_90_s, a.step->settling_5pct_s);
    if (a.approach) {
      const auto& o = *a.approach;
      if (o.touched_down)
        std::printf("    approach run %llu: touchdown at %.2f m, sink rate %.3f m/s, t = %.2f s: %s%s\n",
                    static_cast<unsigned long long>(o.index), o.touchdown_point_m, o.sink_rate_m_s, o.touchdown_time_s,
                    landing_of(o, profile).c_str(),
                    lateral ? (", " + std::to_string(o.touchdown_lateral_m) + " m right of the centreline, crab " +
                               std::to_string(o.touchdown_crab_rad) + " rad").c_str()
                            : "");
      else if (o.waved_off)
        std::printf("    approach run %llu: waved off (%s), %.2f s to go\n", static_cast<unsigned long long>(o.index),
                    std::string(to_string(o.waveoff_reason)).c_str(), o.waveoff_time_to_go_s);
      else
        std::printf("    approach run %llu: not ended (%s)\n", static_cast<unsigned long long>(o.index),
                    std::string(to_string(o.phase)).c_str());
      if (a.tilts > 0) std::printf("    the aircraft uncoupled on a stale data link %llu times (tilt)\n",
                                   static_cast<unsigned long long>(a.tilts));
    }
  }
}

}  // namespace als::sim
