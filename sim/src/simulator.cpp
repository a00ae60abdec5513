#include "als/sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "als/analysis/costs.hpp"
#include "als/analysis/step_metrics.hpp"
#include "als/runtime/clock.hpp"
#include "als/approach/campaign.hpp"
#include "als/runtime/wire_plan.hpp"

namespace als::sim {

ScenarioParams for_aircraft(ScenarioParams s, std::uint64_t k) {
  // The targets repeat every 256 aircraft (a glide path starts at most 2.55 km higher).
  const auto j = static_cast<double>(k % 256);
  s.seed += k;
  s.step_height_m *= j + 1.0;
  s.sine_amplitude_m *= j + 1.0;
  s.ramp_rate_m_s *= j + 1.0;
  s.glide_start_m += 10.0 * j;
  return s;
}

Simulator::Simulator(const SimConfig& c, const ProcessFaults& faults, const std::atomic<bool>& stop)
    : c_(c),
      dt_s_(c.loop.params.ground.dt_s),
      lockstep_plans_(c.mode == Mode::kLockstep && c.sim.plan_lockstep && c.sim.plans),
      slots_(c.mode == Mode::kRealtime ? std::min(c.sim.radar_slots, c.sim.aircraft) : 1),
      may_hold_(c.faults.delay_probability > 0.0 || c.faults.reorder_probability > 0.0),
      process_faults_(faults),
      stop_(stop),
      session_(c) {
  metrics_.aircraft.store(c.sim.aircraft, std::memory_order_relaxed);
  if (c.scenario_is_approach) {
    // Aircraft k flies run first_run + k of the campaign: als-study
    // montecarlo's run of that index, over DDS.
    const auto flight = c.approach.flight(c.loop);
    guidance_ = flight.guidance;
    const ApproachGeometry geometry(flight.guidance.geometry);
    const ApproachGuidance ground(flight.guidance);
    for (std::uint64_t k = 0; k < c.sim.aircraft; ++k) {
      const auto run = draw_run(c.approach.campaign, c.loop.params.aircraft, c.loop.scenario.seed, c.sim.first_run + k);
      SimulatedAircraftParams w;
      w.dt_s = dt_s_;
      w.aircraft = run.aircraft;
      w.airframe = flight.airframe.paper() ? flight.airframe : airframe_of_run(flight.airframe, run);
      w.turbulence = flight.turbulence;
      w.radar_noise = radar_noise_of_run(flight.radar_noise, run);
      w.turbulence_enabled = flight.turbulence_enabled;
      w.radar_noise_enabled = flight.radar_noise_enabled;
      w.initial_altitude_m = ground.lock_on_altitude_m(flight.start_to_aim_m) + run.initial_offset_m;
      w.lateral = flight.lateral;
      w.lateral_offset_m = run.lateral_offset_m;
      w.heading_error_rad = run.heading_error_rad;
      w.crosswind_m_s = run.crosswind_m_s;
      w.reference.start_m = w.initial_altitude_m;
      w.seed = run.seed;
      auto fp = c.faults;
      fp.seed += k;
      auto& a = aircraft_.emplace_back(static_cast<std::uint32_t>(c.sim.first_aircraft_id + k), SimulatedAircraft(w),
                                       c.loop.scenario, FaultSchedule(fp, faults, k == 0));
      // An airframe closes the range at its own ground speed (ApproachFlight's rule).
      const double ground_speed = approach_ground_speed_m_s(a.world.airframe_flight(), flight.airspeed_m_s, run);
      if (!(ground_speed > 1.0))
        throw std::runtime_error("approach run " + std::to_string(run.index) + ": the headwind leaves no ground speed");
      a.run = run;
      a.lateral = flight.lateral;
      a.approach.emplace(geometry, flight.coupler, flight.start_to_aim_m, ground_speed,
                         flight.guidance.geometry.deck_heave_phase_rad + run.deck_phase_rad, run.index);
    }
    return;
  }
  for (std::uint64_t k = 0; k < c.sim.aircraft; ++k) {
    const auto settings = for_aircraft(c.loop.scenario, k);
    const auto loop = make_scenario(c.scenario, c.loop.params, settings, c.disturbances);
    auto fp = c.faults;
    fp.seed += k;
    auto& a = aircraft_.emplace_back(static_cast<std::uint32_t>(c.sim.first_aircraft_id + k),
                                     SimulatedAircraft(loop.world()), settings, FaultSchedule(fp, faults, k == 0));
    // A glide's altitude is the height above the runway, where its ramp ends
    // (in the other scenarios it is the deviation from a path: no ground).
    if (c.scenario == Scenario::kGlide) a.runway_m = loop.world().reference.ramp_end_m;
  }
}

void Simulator::connect() {
  spdlog::info("{}, waiting for a tracker on DDS domain {}", to_string(c_.mode), c_.dds.domain_id);
  session_.wait_for_tracker(stop_);
  if (!c_.sim.plans) return;
  // Sample 0 is answered on the plan: the tracker takes plans first, and the
  // plan is acknowledged before sample 0 leaves.
  std::vector<als_wire_ApproachPlan> plans;
  for (const auto& a : aircraft_) {
    auto plan = runtime::to_wire(a.world.params().reference, a.id, 1, 0);
    plan.lockstep = lockstep_plans_;
    if (a.approach) {
      plan.kind = als_wire_PLAN_APPROACH;
      plan.deck_phase_rad = a.run.deck_phase_rad;
      runtime::set_geometry(plan, guidance_.geometry);  // what it is made for: a tracker refuses another
    }
    plans.push_back(plan);
  }
  session_.publish_plans(plans);
}

void Simulator::run(std::uint64_t samples, io::CsvWriter* csv) {
  csv_ = csv;
  samples_planned_ = samples;
  started_ns_ = runtime::monotonic_ns();
  if (c_.mode == Mode::kRealtime) run_realtime(samples);
  else run_lockstep(samples);
  const double wall_s = to_s(runtime::monotonic_ns() - started_ns_);
  spdlog::info("done, {} samples of {} aircraft in {:.2f} s ({:.1f}x real time)", samples_run_, aircraft_.size(),
               wall_s, static_cast<double>(samples_run_) * dt_s_ / std::max(wall_s, 1e-9));
}

void Simulator::retire() {
  std::vector<std::uint32_t> ids;
  for (const auto& a : aircraft_)
    if (!a.finished) ids.push_back(a.id);  // a finished approach was retired when it ended
  if (!ids.empty()) session_.retire(ids, samples_run_);
  session_.flush();
}

bool Simulator::report_due(const Aircraft& a, double t_s) const noexcept {
  if (c_.sim.report_period_s <= 0.0 || !a.reported.any) return true;
  const auto& c = a.approach->coupler().state();
  const auto& r = a.reported;
  return c.coupled != r.coupled || a.approach->coupler().flying_commands() != r.flying ||
         a.approach->outcome().touched_down != r.on_ground || c.tilts != r.tilts ||
         t_s - r.at_s >= c_.sim.report_period_s - 1e-9;
}

void Simulator::report(Aircraft& a, std::uint64_t n) {
  const auto& c = a.approach->coupler().state();
  const auto& o = a.approach->outcome();
  a.reported = {true, c.coupled, a.approach->coupler().flying_commands(), o.touched_down, c.tilts,
                static_cast<double>(n) * dt_s_};
  als_wire_AircraftReport r{};
  r.aircraft_id = a.id;
  r.seq = n;
  r.coupled = c.coupled;
  r.flying_commands = a.approach->coupler().flying_commands();
  r.uncouple_reason = static_cast<als_wire_UncoupleReason>(c.reason);
  r.on_ground = o.touched_down;
  r.commands_received = c.commands;
  r.commands_flown = c.commands_flown;
  r.tilts = c.tilts;
  r.touchdown_point_m = o.touchdown_point_m;
  r.touchdown_sink_rate_m_s = o.sink_rate_m_s;
  session_.send_report(r);
}

double Simulator::fly_command(Aircraft& a, const als_wire_PitchCommand& c, std::uint64_t n) {
  if (!a.approach) return c.pitch_cmd_rad;
  // A tracker that took the approach plan says the phase in every command;
  // without one it flies no approach (it refused the plan: its log says why).
  if (c.approach_phase == als_wire_PHASE_NONE && c.state != als_wire_TRACK_LOST)
    throw std::runtime_error("aircraft " + std::to_string(a.id) +
                             ": the tracker flies no approach for it (its commands carry no approach phase): it "
                             "refused the approach plan; its log names why (an [approach] other than the "
                             "simulator's?)");
  const auto phase = runtime::phase_from_wire(c.approach_phase).value_or(ApproachPhase::kAcquired);
  a.approach->observe(guidance_, phase, runtime::waveoff_from_wire(c.approach_phase, c.waveoff_reason), c.time_to_go_s,
                      c.error_m, n);
  return a.approach->command(static_cast<double>(n) * dt_s_, c.pitch_cmd_rad, phase);
}

void Simulator::touch_ground(Aircraft& a) {
  const double runway = *a.runway_m;
  if (a.touchdown) {
    a.world.rest_at(runway);  // on the ground: the command moves it no more
    return;
  }
  const auto& x = a.world;
  const double z1 = x.altitude_m();
  if (!(z1 <= runway)) return;
  // The crossing, between the interval's start (the sample in flight) and its end.
  const double z0 = a.m.altitude_m;
  const double frac = z0 > z1 ? std::clamp((z0 - runway) / (z0 - z1), 0.0, 1.0) : 1.0;
  a.touchdown = GroundContact{a.m.t_s + frac * dt_s_, std::max(0.0, -x.climb_rate_m_s())};
  spdlog::info("aircraft {}: touchdown on the runway at t = {:.2f} s, sinking {:.2f} m/s; on the ground from here",
               a.id, a.touchdown->time_s, a.touchdown->sink_rate_m_s);
  a.world.rest_at(runway);
}

bool Simulator::all_finished() const noexcept {
  return finished_ == aircraft_.size();
}

void Simulator::publish_samples(std::uint64_t n, std::uint64_t slot) {
  // Aircraft k flies in slot k mod slots_: only this slot's are visited.
  for (std::size_t k = slot; k < aircraft_.size(); k += slots_) {
    auto& a = aircraft_[k];
    if (a.finished) continue;
    if (a.approach) {
      const auto tilts = a.approach->coupler().state().tilts;
      a.approach->tick(static_cast<double>(n) * dt_s_);
      if (a.approach->coupler().state().tilts > tilts)
        spdlog::warn("aircraft {}: uncoupled (tilt): no command for {:.2f} s", a.id,
                     static_cast<double>(n) * dt_s_ - a.approach->coupler().state().last_command_s);
      if (report_due(a, static_cast<double>(n) * dt_s_)) report(a, n);
    }
    a.m = a.world.measure();
    a.z0_m = a.world.altitude_m();
    a.climb0_m_s = a.world.climb_rate_m_s();
    if (a.approach)
      if (const auto* airframe = a.world.airframe_flight()) a.approach->set_ground_speed(airframe->ground_speed_m_s());
    als_wire_RadarSample s{};
    s.aircraft_id = a.id;
    s.seq = n;
    s.range_m = range_m(a);
    const auto d = a.faults.decide(n, a.m.t_s, a.m.measured_m);
    s.altitude_m = d.altitude_m;
    // Faulted: no answer is waited for. A corrupted sample that goes out in
    // its slot is answered by a lockstep tracker all the same (it coasts
    // the slot it refused).
    const bool answered_anyway = lockstep_plans_ && d.send && d.delay_s <= 0.0 && !d.reorder;
    a.commands.begin_interval(n, !d.send || (d.corrupted && !answered_anyway) || d.delay_s > 0.0 || d.reorder);
    a.flown_s = 0.0;
    s.measured_at_ns = runtime::monotonic_ns();
    a.published_ns = s.measured_at_ns;
    const dds_time_t stamp = dds_time();
    if (d.send) {
      const int copies = d.duplicate ? 2 : 1;
      if (d.duplicate && std::isfinite(d.altitude_m)) ++a.finite_duplicates;
      for (int copy = 0; copy < copies; ++copy) {
        if (d.delay_s > 0.0 || d.reorder) a.faults.hold(s, stamp, d, n, a.published_ns, dt_s_);
        else send(a, s, stamp);
      }
    }
    // Samples held back from earlier slots go out after this slot's own.
    if (c_.mode == Mode::kLockstep) send_due(a, n, 0);
    if (a.lateral) {
      // The lateral axis: the radar's azimuth channel, with its own noise
      // (the radar's faults act on the altitude channel).
      const auto lm = a.world.measure_lateral();
      // Against the landing area's centreline (a carrier's moves with the ship), as ApproachFlight.
      const double centre = a.approach->geometry().centreline_m(static_cast<double>(n) * dt_s_);
      a.y0_m = a.world.lateral_m() - centre;
      a.psi0_rad = a.world.heading_rad();
      als_wire_LateralSample l{};
      l.aircraft_id = a.id;
      l.seq = n;
      l.measured_at_ns = a.published_ns;
      l.lateral_m = lm.measured_m - centre;
      l.range_m = s.range_m;
      a.banks.begin_interval(n, false);
      session_.send_lateral(l, stamp);
      a.last_lateral_sent.emplace(l, stamp);
    }
    a.world.begin_interval();
  }
  session_.flush_radar();
}

void Simulator::publish_truth() {
  if (!c_.sim.publish_truth) return;
  for (const auto& a : aircraft_) {
    als_wire_AircraftTruth t{};
    t.aircraft_id = a.id;
    t.seq = a.m.n;
    t.time_s = a.m.t_s;
    t.altitude_m = a.m.altitude_m;
    t.range_m = range_m(a);
    t.pitch_cmd_rad = a.cmd_rad;
    t.round_trip_ns = a.commands.rtt_ns.empty() ? -1 : a.commands.rtt_ns.back();
    session_.send_truth(t);
    if (const auto* f = a.world.airframe_flight()) {
      als_wire_AircraftAirData d{};
      d.aircraft_id = a.id;
      d.seq = a.m.n;
      d.time_s = a.m.t_s;
      d.airspeed_m_s = f->airspeed_m_s();
      d.ground_speed_m_s = f->ground_speed_m_s();
      d.headwind_m_s = f->headwind_m_s();
      session_.send_air_data(d);
    }
  }
}

void Simulator::send(Aircraft& a, const als_wire_RadarSample& s, dds_time_t stamp) {
  session_.send(s, stamp);
  a.last_sent.emplace(s, stamp);
  ++a.messages_sent;
  metrics_.samples_sent.fetch_add(1, std::memory_order_relaxed);
  if (!std::isfinite(s.altitude_m)) ++a.nonfinite_messages;
  else if (a.faults.must_not_use(s.seq)) ++a.outlier_messages;
}

std::int64_t Simulator::send_due(Aircraft& a, std::uint64_t slot, std::int64_t now_ns) {
  return a.faults.release(c_.mode, slot, now_ns,
                          [&](const als_wire_RadarSample& s, dds_time_t stamp) { send(a, s, stamp); });
}

void Simulator::take_commands() {
  std::array<als_wire_PitchCommand, 16> cmds{};
  std::array<dds_sample_info_t, 16> infos{};
  for (;;) {
    const std::size_t got = session_.take(cmds, infos);
    const std::int64_t now = runtime::monotonic_ns();
    for (std::size_t i = 0; i < got; ++i) {
      if (!infos[i].valid_data) continue;
      if (commands_dropped_ < process_faults_.drop_first_commands) {
        ++commands_dropped_;
        continue;
      }
      const auto& c = cmds[i];
      // Ids are first_aircraft_id + index; anything else is not ours.
      const std::uint64_t index = static_cast<std::uint64_t>(c.aircraft_id) - c_.sim.first_aircraft_id;
      if (c.aircraft_id < c_.sim.first_aircraft_id || index >= aircraft_.size()) continue;
      auto& a = aircraft_[index];
      if (a.finished || a.closed) continue;
      const auto timed = a.commands.rtt_ns.size();
      const auto late = a.commands.late;
      const auto v = a.commands.on_command(c, infos[i].publication_handle, c_.mode, now,
                                           a.faults.must_not_use(c.answers_seq));
      metrics_.commands_taken.fetch_add(1, std::memory_order_relaxed);
      if (a.commands.rtt_ns.size() > timed) {
        metrics_.round_trip.observe_ns(a.commands.rtt_ns.back());
        if (c_.mode == Mode::kRealtime) command_delivery_ns_.push_back(dds_time() - infos[i].source_timestamp);
      }
      if (a.commands.late > late) metrics_.late_commands.fetch_add(1, std::memory_order_relaxed);
      if (c_.mode == Mode::kRealtime && v.newer) {
        // Fly the old command up to the arrival instant, then the new one.
        fly_to_arrival(a, now);
        a.cmd_rad = fly_command(a, c, a.m.n);
        a.bank_rad = flown_bank(a);  // a coupling changes what is flown of the bank
        a.commands.fly(c.seq);
      }
    }
    if (got < cmds.size()) break;
  }
}

void Simulator::fly_to_arrival(Aircraft& a, std::int64_t now_ns) noexcept {
  const double at_s = std::clamp(to_s(now_ns - a.published_ns), a.flown_s, dt_s_);
  a.world.advance(a.cmd_rad, a.bank_rad, at_s - a.flown_s);
  a.flown_s = at_s;
}

double Simulator::flown_bank(const Aircraft& a) noexcept { return a.approach ? a.approach->bank(a.bank_cmd_rad) : 0.0; }

void Simulator::take_bank_commands() {
  std::array<als_wire_BankCommand, 16> cmds{};
  std::array<dds_sample_info_t, 16> infos{};
  for (;;) {
    const std::size_t got = session_.take_bank(cmds, infos);
    const std::int64_t now = runtime::monotonic_ns();
    for (std::size_t i = 0; i < got; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& c = cmds[i];
      const std::uint64_t index = static_cast<std::uint64_t>(c.aircraft_id) - c_.sim.first_aircraft_id;
      if (c.aircraft_id < c_.sim.first_aircraft_id || index >= aircraft_.size()) continue;
      auto& a = aircraft_[index];
      if (a.finished || a.closed || !a.lateral) continue;
      const auto v = a.banks.on_command(c, infos[i].publication_handle, c_.mode, now, false);
      if (c_.mode == Mode::kRealtime && v.newer) {
        fly_to_arrival(a, now);
        a.bank_cmd_rad = c.bank_cmd_rad;
        a.bank_rad = flown_bank(a);
        a.banks.fly(c.seq);
      }
    }
    if (got < cmds.size()) break;
  }
}

void Simulator::finish_samples(std::uint64_t slot) {
  std::vector<std::uint32_t> ended;
  for (std::size_t k = slot; k < aircraft_.size(); k += slots_) {
    auto& a = aircraft_[k];
    if (a.finished) continue;
    a.commands.end_interval();
    if (a.lateral) a.banks.end_interval();
    a.world.advance(a.cmd_rad, a.bank_rad, dt_s_ - a.flown_s);
    a.world.end_interval();
    if (a.runway_m) touch_ground(a);
    if (a.approach) {
      const auto& x = a.world;
      if (a.lateral)
        a.approach->set_lateral_interval(
            a.y0_m, x.lateral_m() - a.approach->geometry().centreline_m(static_cast<double>(a.m.n + 1) * dt_s_),
            a.psi0_rad, x.heading_rad());
      // A touchdown is reported at once; a touched-down or waved-off aircraft's track is retired.
      if (a.approach->close_interval(a.m.n, dt_s_, a.z0_m, a.climb0_m_s, x.altitude_m(), x.climb_rate_m_s()))
        report(a, a.m.n + 1);
      if (a.approach->done()) {
        a.finished = true;
        ++finished_;
        ended.push_back(a.id);
        const auto& o = a.approach->outcome();
        if (o.touched_down)
          spdlog::info("aircraft {}: touchdown at {:.1f} m, sinking {:.2f} m/s, t = {:.2f} s: {}{}", a.id,
                       o.touchdown_point_m, o.sink_rate_m_s, o.touchdown_time_s, landing_of(o, guidance_.geometry.profile),
                       a.lateral ? fmt::format(", {:.2f} m right of the centreline, crab {:.2f} deg",
                                               o.touchdown_lateral_m, o.touchdown_crab_rad * 180.0 / 3.141592653589793)
                                 : std::string());
        else
          spdlog::warn("aircraft {}: waved off ({}), {:.2f} s to go", a.id, to_string(o.waveoff_reason),
                       o.waveoff_time_to_go_s);
      }
    }
    ClosedLoop::Sample row;
    row.n = a.m.n;
    row.t_s = a.m.t_s;
    row.reference_m = a.m.reference_m;
    row.altitude_m = a.m.altitude_m;
    row.measured_m = a.m.measured_m;
    row.noise_m = a.m.noise_m;
    row.pitch_cmd_rad = a.cmd_rad;
    row.turbulence_rad = a.world.turbulence();
    const bool answered = a.commands.answered();
    if (answered) {
      const auto& ans = a.commands.answer();
      row.position_m = ans.position_m;
      row.error_m = ans.error_m;
      row.ze_m = ans.ze_m;
      row.error_rate_m_s = ans.error_rate_m_s;
      row.error_acc_m_s2 = ans.error_acc_m_s2;
    }
    // The reference in force is the tracker's: the one its answer used (an
    // approach's, from the range; a plan changed by als-plan mid-flight).
    if (answered) row.reference_m = a.commands.answer().reference_m;
    a.reference_m = row.reference_m;
    a.altitude.push_back(row.altitude_m);
    a.tracking_error.push_back(row.altitude_m - row.reference_m);
    if (csv_) {
      const double extra[] = {static_cast<double>(a.id),
                              answered ? static_cast<double>(a.commands.answer_rtt_ns()) : std::nan(""),
                              answered ? static_cast<double>(a.commands.answer().seq) : std::nan(""),
                              answered ? 0.0 : 1.0};
      csv_->write(row, extra);
    }
  }
  if (!ended.empty()) session_.retire(ended, samples_run_);
}

void Simulator::progress(std::uint64_t n) const {
  // The first aircraft still flying (an approach that ended no longer counts).
  const auto flying = std::find_if(aircraft_.begin(), aircraft_.end(), [](const Aircraft& x) { return !x.finished; });
  const auto& a = flying != aircraft_.end() ? *flying : aircraft_.front();
  spdlog::info("t = {:.1f} / {:.1f} s, {} aircraft, late {}, round trip {}", static_cast<double>(n) * dt_s_,
               static_cast<double>(samples_planned_ - 1) * dt_s_, aircraft_.size(), a.commands.late,
               runtime::percentiles(a.commands.rtt_ns).to_string());
}

double Simulator::range_m(const Aircraft& a) const {
  if (a.approach) return a.approach->range_m();
  const double t_s = a.m.t_s;
  const auto& r = a.world.params().reference;
  const bool glide = r.kind == Reference::Kind::kRamp && r.ramp_clamped && r.ramp_rate_m_s < 0.0;
  if (!glide) return c_.sim.range_m;
  const double to_go_s = r.start_time_s + (r.start_m - r.ramp_end_m) / -r.ramp_rate_m_s - t_s;
  return c_.sim.approach_speed_m_s * std::max(0.0, to_go_s);
}

Summary Simulator::summary() const {
  Summary s;
  s.mode = c_.mode;
  s.scenario = c_.sim.scenario;
  s.profile = guidance_.geometry.profile;
  s.lateral = c_.scenario_is_approach && c_.approach.lateral;
  s.dt_s = dt_s_;
  s.samples = samples_run_;
  s.stopped_early = samples_run_ < samples_planned_ && !all_finished();
  s.tracker_writers_lost_liveliness = session_.trackers_lost();
  s.tracker_deadline_misses = session_.tracker_deadline_misses();
  s.publish_lateness = runtime::percentiles(publish_lateness_ns_);
  s.command_delivery = runtime::percentiles(command_delivery_ns_);
  s.sim_overruns = sim_overruns_;
  std::vector<std::int64_t> every_rtt;
  for (const auto& a : aircraft_) every_rtt.insert(every_rtt.end(), a.commands.rtt_ns.begin(), a.commands.rtt_ns.end());
  s.round_trip = runtime::percentiles(std::move(every_rtt));
  for (const auto& a : aircraft_) {
    const auto& l = a.commands;
    AircraftSummary x;
    x.aircraft_id = a.id;
    x.on_time = l.on_time;
    x.late = l.late;
    x.coasting = l.coasting;
    x.stale = l.stale;
    x.injected_nonfinite = a.faults.injected_nonfinite();
    x.missing = l.missing;
    x.lost = l.lost;
    s.missing_commands += l.missing;
    s.lost_commands += l.lost;
    x.radar_messages_sent = a.messages_sent;
    x.nonfinite_messages = a.nonfinite_messages;
    x.outlier_messages = a.outlier_messages;
    x.finite_duplicates = a.finite_duplicates;
    x.bad_samples_used = l.bad_samples_used;
    x.max_command_gap_s = to_s(l.max_command_gap_ns);
    x.tracker_writers_seen = l.writers_seen;
    x.faults = a.faults.record();
    x.left_tracking = l.left_tracking;
    x.commands_by_state = l.by_state;
    x.round_trip = runtime::percentiles(l.rtt_ns);
    x.final_altitude_m = a.altitude.empty() ? 0.0 : a.altitude.back();
    x.runway_m = a.runway_m;
    x.touchdown = a.touchdown;
    x.final_reference_m = a.reference_m;
    if (c_.scenario == Scenario::kStep && !a.altitude.empty()) {
      const auto m = step_metrics(a.altitude, dt_s_, a.settings.step_height_m);
      x.step = AircraftSummary::Step{m.overshoot_pct, m.rise_10_90_s, m.settling_s};
    }
    x.tracking_cost_m2s = integral_square_error(a.tracking_error, dt_s_, 0.0);
    if (a.lateral) {
      const auto& b = a.banks;
      x.bank = AircraftSummary::Bank{b.on_time, b.late, b.coasting, b.lost, b.missing, runtime::percentiles(b.rtt_ns)};
      s.missing_bank_commands += b.missing;
    }
    if (a.approach) {
      x.approach = a.approach->outcome();
      x.run = a.run;
      x.tilts = a.approach->coupler().state().tilts;
    }
    s.aircraft.push_back(x);
  }
  return s;
}

}  // namespace als::sim
