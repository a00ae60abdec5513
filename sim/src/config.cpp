#include "als/sim/config.hpp"

namespace als::sim {
namespace {

ParameterTable<SimConfig> make_table() {
  using C = SimConfig;
  ParameterTable<C> t;
  t.add_all<LoopConfig>(loop_parameter_table(), [](C& c) -> LoopConfig& { return c.loop; });
  runtime::add_node_entries<C>(t, [](C& c) -> runtime::NodeSettings& { return c; },
                               "/metrics (Prometheus: round trip, lateness)");
  t.add("sim", "mode", "-",
        "lockstep: publish sample n, wait for its command, integrate; realtime: samples at 1/Δt, commands act "
        "on arrival", [](C& c) { return &c.sim.mode; });
  t.add("sim", "scenario", "-", "step, turbulence, sine, ramp, glide or approach (the [approach] section's)",
        [](C& c) { return &c.sim.scenario; });
  t.add("sim", "first_run", "-", "approach: aircraft k flies run first_run + k of the campaign of scenario.seed",
        [](C& c) { return &c.sim.first_run; });
  t.add("sim", "aircraft", "-", "number of simulated aircraft (ids first_aircraft_id and up)",
        [](C& c) { return &c.sim.aircraft; });
  t.add("sim", "radar_slots", "-",
        "realtime: evenly spaced send slots per period, aircraft k in slot k mod radar_slots (1: all at once)",
        [](C& c) { return &c.sim.radar_slots; });
  t.add("sim", "report_period_s", "s",
        "approach: a report before a sample when coupled, flying, on-ground or tilts changed, or this long after "
        "the last; 0: before every sample",
        [](C& c) { return &c.sim.report_period_s; });
  t.add("sim", "first_aircraft_id", "-", "the radar track number of the first aircraft (1..4294967231)",
        [](C& c) { return &c.sim.first_aircraft_id; });
  t.add("sim", "answer_timeout_s", "s", "lockstep: longest wait for the command answering a sample",
        [](C& c) { return &c.sim.answer_timeout_s; });
  t.add("sim", "discovery_timeout_s", "s", "longest wait for a tracker to appear on the domain",
        [](C& c) { return &c.sim.discovery_timeout_s; });
  t.add("sim", "radar_readers", "-", "radar readers to wait for before the first sample (a tracker, and a recorder)",
        [](C& c) { return &c.sim.radar_readers; });
  t.add("sim", "approach_speed_m_s", "m/s", "ground speed that turns time to touchdown into range",
        [](C& c) { return &c.sim.approach_speed_m_s; });
  t.add("sim", "range_m", "m", "range of the aircraft in the scenarios other than glide",
        [](C& c) { return &c.sim.range_m; });
  t.add("sim", "turbulence", "-", "scenario (default), on or off", [](C& c) { return &c.sim.turbulence; });
  t.add("sim", "start_delay_s", "s", "realtime: the first sample this long after discovery",
        [](C& c) { return &c.sim.start_delay_s; });
  t.add("faults", "seed", "-", "seed of the fault stream (aircraft k uses seed + k)", [](C& c) { return &c.faults.seed; });
  t.add("faults", "from_s", "s", "no random fault before this time (lets the track acquire)", [](C& c) { return &c.faults.from_s; });
  t.add("faults", "drop_probability", "-", "a sample is lost", [](C& c) { return &c.faults.drop_probability; });
  t.add("faults", "burst_probability", "-", "a dropout burst starts", [](C& c) { return &c.faults.burst_probability; });
  t.add("faults", "burst_min_samples", "-", "shortest burst", [](C& c) { return &c.faults.burst_min_samples; });
  t.add("faults", "burst_max_samples", "-", "longest burst", [](C& c) { return &c.faults.burst_max_samples; });
  t.add("faults", "freeze_probability", "-", "a frozen stretch starts (the altitude repeats)", [](C& c) { return &c.faults.freeze_probability; });
  t.add("faults", "freeze_samples", "-", "length of a frozen stretch", [](C& c) { return &c.faults.freeze_samples; });
  t.add("faults", "nonfinite_probability", "-", "the altitude is NaN or Inf", [](C& c) { return &c.faults.nonfinite_probability; });
  t.add("faults", "outlier_probability", "-", "the altitude jumps by outlier_m", [](C& c) { return &c.faults.outlier_probability; });
  t.add("faults", "outlier_m", "m", "size of an outlier", [](C& c) { return &c.faults.outlier_m; });
  t.add("faults", "duplicate_probability", "-", "the sample goes out twice", [](C& c) { return &c.faults.duplicate_probability; });
  t.add("faults", "delay_probability", "-", "the sample goes out late", [](C& c) { return &c.faults.delay_probability; });
  t.add("faults", "delay_s", "s", "the delay", [](C& c) { return &c.faults.delay_s; });
  t.add("faults", "jitter_s", "s", "plus U(0, jitter)", [](C& c) { return &c.faults.jitter_s; });
  t.add("faults", "reorder_probability", "-", "the sample goes out after the next one", [](C& c) { return &c.faults.reorder_probability; });
  t.add("faults", "stop_at_s", "s", "the radar stops at this time (< 0: never)", [](C& c) { return &c.faults.stop_at_s; });
  t.add("faults", "stop_for_s", "s", "for this long", [](C& c) { return &c.faults.stop_for_s; });
  t.add("sim", "plans", "-", "publish the approach plans (false: aircraft the tracker has no plan for)",
        [](C& c) { return &c.sim.plans; });
  t.add("sim", "fault_wait_s", "s", "lockstep: longest wait for the tracker's coasting command on a faulted slot",
        [](C& c) { return &c.sim.fault_wait_s; });
  t.add("sim", "publish_truth", "-", "publish each aircraft's true state beside its radar samples (als-console)",
        [](C& c) { return &c.sim.publish_truth; });
  t.add("sim", "plan_lockstep", "-",
        "lockstep: the plans tell the tracker to release ticks by samples only (false: it keeps its deadlines)",
        [](C& c) { return &c.sim.plan_lockstep; });
  t.add("sim", "radar_noise", "-", "scenario (default), on or off", [](C& c) { return &c.sim.radar_noise; });
  t.add_all<ApproachConfig>(approach_parameter_table(), [](C& c) -> ApproachConfig& { return c.approach; });
  return t;
}

}  // namespace

const ParameterTable<SimConfig>& sim_parameter_table() {
  static const auto table = make_table();
  return table;
}

void SimConfig::finalize() {
  loop.finalize();
  validate_node();
  validate_section("faults", [&] { faults.validate(); });
  require_one_of("sim.mode", sim.mode, {"lockstep", "realtime"});
  require_one_of("sim.scenario", sim.scenario, {"step", "turbulence", "sine", "ramp", "glide", "approach"});
  require_one_of("sim.turbulence", sim.turbulence, {"scenario", "on", "off"});
  require_one_of("sim.radar_noise", sim.radar_noise, {"scenario", "on", "off"});
  validate_section("sim", [&] {
    require_closed("aircraft", static_cast<double>(sim.aircraft), 1.0, 4096.0);
    require_closed("radar_slots", static_cast<double>(sim.radar_slots), 1.0, 1000.0);
    require_closed("report_period_s", sim.report_period_s, 0.0, 60.0);
    require_closed("first_aircraft_id", static_cast<double>(sim.first_aircraft_id), 1.0, 4294967295.0 - 4096.0);
    require_open_closed("answer_timeout_s", sim.answer_timeout_s, 0.0, 3600.0);
    require_open_closed("discovery_timeout_s", sim.discovery_timeout_s, 0.0, 3600.0);
    require_closed("radar_readers", static_cast<double>(sim.radar_readers), 1.0, 1000.0);
    require_closed("approach_speed_m_s", sim.approach_speed_m_s, 0.0, 1000.0);
    require_closed("range_m", sim.range_m, 0.0, 1e6);
    require_closed("start_delay_s", sim.start_delay_s, 0.0, 60.0);
    require_closed("fault_wait_s", sim.fault_wait_s, 0.0, 60.0);
  });
  mode = sim.mode == "realtime" ? Mode::kRealtime : Mode::kLockstep;
  scenario_is_approach = sim.scenario == "approach";
  scenario = scenario_is_approach ? Scenario::kGlide : parse_scenario(sim.scenario);
  approach.explicitly_set = loop.explicitly_set;
  approach.finalize(loop);
  if (approach.lateral && !scenario_is_approach)
    throw ConfigError("approach.lateral = true: the lateral axis is flown in the approach scenario; sim.scenario is \"" +
                      sim.scenario + "\" (expected \"approach\", or approach.lateral = false)");
  if (scenario_is_approach) approach.flight(loop);  // refuses an airframe here, before DDS
  disturbances = {parse_disturbance_mode(sim.turbulence), parse_disturbance_mode(sim.radar_noise)};
}

const char* to_string(Mode m) noexcept { return m == Mode::kRealtime ? "realtime" : "lockstep"; }

}  // namespace als::sim
