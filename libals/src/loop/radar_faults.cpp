#include "als/loop/radar_faults.hpp"

#include <cmath>
#include <limits>

#include "als/blocks/parameter_error.hpp"

namespace als {

void RadarFaults::Params::validate() const {
  for (auto [name, p] : {std::pair{"drop_probability", drop_probability}, {"burst_probability", burst_probability},
                         {"freeze_probability", freeze_probability}, {"nonfinite_probability", nonfinite_probability},
                         {"outlier_probability", outlier_probability}, {"duplicate_probability", duplicate_probability},
                         {"delay_probability", delay_probability}, {"reorder_probability", reorder_probability}})
    require_closed(name, p, 0.0, 1.0);
  require_closed("burst_min_samples", static_cast<double>(burst_min_samples), 1.0, 1e6);
  require_closed("burst_max_samples", static_cast<double>(burst_max_samples), static_cast<double>(burst_min_samples), 1e6);
  require_closed("freeze_samples", static_cast<double>(freeze_samples), 1.0, 1e6);
  require_open_closed("outlier_m", outlier_m, 0.0, 1e6);
  require_closed("delay_s", delay_s, 0.0, 60.0);
  require_closed("jitter_s", jitter_s, 0.0, 60.0);
  require_closed("stop_at_s", stop_at_s, -1.0, 1e9);
  require_closed("from_s", from_s, 0.0, 1e9);
  require_closed("stop_for_s", stop_for_s, 0.0, 1e9);
}

bool RadarFaults::Params::any() const noexcept {
  return drop_probability > 0 || burst_probability > 0 || freeze_probability > 0 || nonfinite_probability > 0 ||
         outlier_probability > 0 || duplicate_probability > 0 || delay_probability > 0 || reorder_probability > 0 ||
         (stop_at_s >= 0 && stop_for_s > 0);
}

RadarFaults::RadarFaults(const Params& params) : p_((params.validate(), params)), rng_(params.seed) {}

RadarFaults::Decision RadarFaults::decide(double t_s, double measured_m) noexcept {
  ++record_.samples;
  Decision d;
  d.altitude_m = measured_m;
  // Every draw is made whatever the outcome, so one fault's setting does not
  // shift the others' streams.
  const double u_burst = rng_.uniform(), u_len = rng_.uniform(), u_drop = rng_.uniform(), u_freeze = rng_.uniform(),
               u_nonfinite = rng_.uniform(), u_outlier = rng_.uniform(), u_sign = rng_.uniform(),
               u_dup = rng_.uniform(), u_delay = rng_.uniform(), u_jitter = rng_.uniform(), u_reorder = rng_.uniform();
  if (t_s < p_.from_s) return d;  // the track's acquisition is left alone
  if (p_.stop_at_s >= 0.0 && t_s >= p_.stop_at_s && t_s < p_.stop_at_s + p_.stop_for_s) {
    ++record_.stopped;
    d.send = false;
    return d;
  }
  if (burst_left_ == 0 && u_burst < p_.burst_probability) {
    const auto span = p_.burst_max_samples - p_.burst_min_samples + 1;
    burst_left_ = p_.burst_min_samples + std::min(span - 1, static_cast<std::uint64_t>(u_len * static_cast<double>(span)));
    ++record_.bursts;
  }
  if (burst_left_ > 0) {
    --burst_left_;
    ++record_.burst_dropped;
    d.send = false;
    return d;
  }
  if (u_drop < p_.drop_probability) {
    ++record_.dropped;
    d.send = false;
    return d;
  }
  if (freeze_left_ == 0 && sent_any_ && u_freeze < p_.freeze_probability) freeze_left_ = p_.freeze_samples;
  if (freeze_left_ > 0) {
    --freeze_left_;
    ++record_.frozen;
    d.altitude_m = last_sent_m_;
    d.corrupted = true;
  } else if (u_nonfinite < p_.nonfinite_probability) {
    ++record_.nonfinite;
    d.altitude_m = (record_.nonfinite % 2 == 1) ? std::numeric_limits<double>::quiet_NaN()
                                                : std::numeric_limits<double>::infinity();
    d.corrupted = d.must_not_be_used = true;
  } else if (u_outlier < p_.outlier_probability) {
    ++record_.outliers;
    d.altitude_m = measured_m + (u_sign < 0.5 ? -p_.outlier_m : p_.outlier_m);
    d.corrupted = d.must_not_be_used = true;
  }
  if (!d.corrupted) {
    last_sent_m_ = d.altitude_m;
    sent_any_ = true;
  }
  if (u_dup < p_.duplicate_probability) {
    ++record_.duplicates;
    d.duplicate = true;
  }
  if (u_delay < p_.delay_probability) {
    ++record_.delayed;
    d.delay_s = p_.delay_s + u_jitter * p_.jitter_s;
  } else if (u_reorder < p_.reorder_probability) {
    ++record_.reordered;
    d.reorder = true;
  }
  return d;
}

}  // namespace als
