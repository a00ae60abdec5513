#include "als/config/track_config.hpp"

#include "als/config/config.hpp"

namespace als {

namespace {

ParameterTable<TrackConfig> make_track_table() {
  using C = TrackConfig;
  ParameterTable<C> t;
  t.add("track", "acquire_samples", "-", "used samples in acquiring before tracking",
        [](C& c) { return &c.track.acquire_samples; });
  t.add("track", "lost_after_s", "s", "coasting this long makes the track lost (ACLS disconnects at 2 s)",
        [](C& c) { return &c.track.lost_after_s; });
  t.add("track", "expire_after_s", "s", "silent this long: the track is dropped (its accounting stays)",
        [](C& c) { return &c.track.expire_after_s; });
  t.add("track", "lost_policy", "-", "hold-decaying (last command decays to level flight) or wave-off",
        [](C& c) { return &c.lost_policy; });
  t.add("track", "hold_decay_tau_s", "s", "time constant of the decay to level flight",
        [](C& c) { return &c.track.hold_decay_tau_s; });
  t.add("track", "level_pitch_rad", "rad", "the level-flight command the decay ends at",
        [](C& c) { return &c.track.level_pitch_rad; });
  t.add("track", "wave_off_pitch_rad", "rad", "the wave-off command (nose up)",
        [](C& c) { return &c.track.wave_off_pitch_rad; });
  t.add("validation", "min_altitude_m", "m", "samples below are rejected",
        [](C& c) { return &c.track.validation.min_altitude_m; });
  t.add("validation", "max_altitude_m", "m", "samples above are rejected",
        [](C& c) { return &c.track.validation.max_altitude_m; });
  t.add("validation", "max_range_m", "m", "samples farther are rejected",
        [](C& c) { return &c.track.validation.max_range_m; });
  t.add("validation", "max_age_s", "s", "samples older on arrival are rejected as stale (0: no check)",
        [](C& c) { return &c.track.validation.max_age_s; });
  t.add("validation", "max_future_s", "s",
        "samples stamped this much after their arrival are rejected as future (clock offset allowance; 0: no check)",
        [](C& c) { return &c.track.validation.max_future_s; });
  t.add("validation", "max_lateral_m", "m",
        "lateral samples farther from the approach course (either side) are rejected as out-of-range",
        [](C& c) { return &c.max_lateral_m; });
  t.add("validation", "accept_unknown", "-", "track aircraft without an approach plan",
        [](C& c) { return &c.accept_unknown; });
  t.add("track", "radar_sigma_m", "m", "the radar's altitude noise σr (sets the gate)",
        [](C& c) { return &c.track.radar_sigma_m; });
  t.add("track", "gate_sigmas", "-", "innovation gate in σ of the innovation (0: no gating)",
        [](C& c) { return &c.track.gate_sigmas; });
  t.add("track", "max_unmodelled_accel_m_s2", "m/s²", "the gate's allowance for coasting",
        [](C& c) { return &c.track.max_unmodelled_accel_m_s2; });
  t.add("track", "outlier_reacquire_after", "-", "this many outliers in a row: re-acquire on them",
        [](C& c) { return &c.track.outlier_reacquire_after; });
  t.add("track", "max_vertical_speed_m_s", "m/s", "acquiring: the gate's allowance against the previous sample",
        [](C& c) { return &c.track.max_vertical_speed_m_s; });
  t.add("track", "frozen_after", "-", "identical altitudes in a row: frozen from this one (0: off)",
        [](C& c) { return &c.track.frozen_after; });
  return t;
}

}  // namespace

const ParameterTable<TrackConfig>& track_parameter_table() {
  static const auto table = make_track_table();
  return table;
}

AircraftTrack::Params TrackConfig::params(const GroundController::Params& control) const {
  AircraftTrack::Params p = track;
  p.control = control;
  return p;
}

AircraftTrack::Params TrackConfig::lateral_params(const GroundController::Params& lateral_control) const {
  AircraftTrack::Params p = params(lateral_control);
  p.validation.min_altitude_m = -max_lateral_m;
  p.validation.max_altitude_m = max_lateral_m;
  p.level_pitch_rad = 0.0;
  p.wave_off_pitch_rad = 0.0;
  p.frozen_after = 0;
  return p;
}

void TrackConfig::finalize(const GroundController::Params& control) {
  validate_section("validation", [&] {
    track.validation.validate();
    require_open_closed("max_lateral_m", max_lateral_m, 0.0, 1e5);
  });
  validate_section("track", [&] {
    require_one_of("track.lost_policy", lost_policy, {"hold-decaying", "wave-off"});
    track.lost_policy =
        lost_policy == "wave-off" ? AircraftTrack::LostPolicy::kWaveOff : AircraftTrack::LostPolicy::kHoldDecaying;
    params(control).validate();
  });
}

}  // namespace als
