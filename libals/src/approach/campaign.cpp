#include "als/approach/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <boost/math/special_functions/beta.hpp>

#include "als/blocks/parameter_error.hpp"
#include "als/blocks/random.hpp"

namespace als {

void CampaignParams::validate() const {
  require_closed("gain_dispersion", gain_dispersion, 0.0, 0.9);
  require_closed("tau1_dispersion", tau1_dispersion, 0.0, 0.9);
  require_closed("tau2_dispersion", tau2_dispersion, 0.0, 0.9);
  require_closed("offset_sigma_m", offset_sigma_m, 0.0, 1e3);
  require_closed("headwind_mean_m_s", headwind_mean_m_s, -100.0, 100.0);
  require_closed("headwind_sigma_m_s", headwind_sigma_m_s, 0.0, 50.0);
  require_closed("mass_dispersion", mass_dispersion, 0.0, 0.5);
  require_closed("cg_dispersion_mac", cg_dispersion_mac, 0.0, 0.2);
  require_closed("wind_speed_max_m_s", wind_speed_max_m_s, 0.0, 50.0);
  require_closed("max_headwind_m_s", max_headwind_m_s, 0.0, 50.0);
  require_closed("max_tailwind_m_s", max_tailwind_m_s, 0.0, 50.0);
  require_closed("max_crosswind_m_s", max_crosswind_m_s, 0.0, 50.0);
  require_closed("turbulence_w20_min_m_s", turbulence_w20_min_m_s, 0.0, 50.0);
  require_closed("turbulence_w20_max_m_s", turbulence_w20_max_m_s, turbulence_w20_min_m_s, 50.0);
  require_closed("shear_probability", shear_probability, 0.0, 1.0);
  require_closed("radar_sigma_max_m", radar_sigma_max_m, 0.0, 100.0);
  require_closed("lateral_offset_sigma_m", lateral_offset_sigma_m, 0.0, 1e3);
  require_closed("heading_error_sigma_rad", heading_error_sigma_rad, 0.0, 0.5);
  require_closed("crosswind_sigma_m_s", crosswind_sigma_m_s, 0.0, 50.0);
  require_open_closed("lateral_limit_m", lateral_limit_m, 0.0, 1e3);
  require_closed("short_limit_m", short_limit_m, -1e4, 1e4);
  require_closed("long_limit_m", long_limit_m, short_limit_m, 1e4);
  require_open_closed("max_sink_rate_m_s", max_sink_rate_m_s, 0.0, 100.0);
  require_open_closed("probability_limit", probability_limit, 0.0, 1.0);
}

ApproachRun draw_run(const CampaignParams& c, const AircraftModelParams& base, std::uint64_t seed,
                     std::uint64_t index) {
  Xoshiro256ss rng(derive_seed(seed, index + 1));
  const auto spread = [&](double value, double fraction) { return value * (1.0 + fraction * (2.0 * rng.uniform() - 1.0)); };
  ApproachRun r;
  r.index = index;
  r.aircraft.gain_m_per_rad_s = spread(base.gain_m_per_rad_s, c.gain_dispersion);
  r.aircraft.tau1_s = spread(base.tau1_s, c.tau1_dispersion);
  r.aircraft.tau2_s = spread(base.tau2_s, c.tau2_dispersion);
  r.initial_offset_m = c.offset_sigma_m * rng.gaussian();
  r.headwind_m_s = c.headwind_mean_m_s + c.headwind_sigma_m_s * rng.gaussian();
  const double phase_draw = 2.0 * std::numbers::pi * rng.uniform();
  r.deck_phase_rad = c.deck_phase_dispersed ? phase_draw : 0.0;
  r.seed = rng.next_u64();
  // Drawn after the paper plant's: its campaigns' runs stay as they were.
  r.mass_scale = 1.0 + c.mass_dispersion * (2.0 * rng.uniform() - 1.0);
  r.cg_shift_mac = c.cg_dispersion_mac * (2.0 * rng.uniform() - 1.0);
  if (c.wind == CampaignWind::kSpeedDirection) {
    // Inside the envelope by rejection; at most a few draws (a still wind
    // is always inside it), bounded all the same.
    for (int tries = 0; tries < 1000; ++tries) {
      const double speed = c.wind_speed_max_m_s * rng.uniform();
      const double from = 2.0 * std::numbers::pi * rng.uniform();  // from the runway's heading, clockwise
      const double head = speed * std::cos(from), cross = speed * std::sin(from);
      r.headwind_m_s = head;
      r.crosswind_m_s = cross;
      if (head <= c.max_headwind_m_s && -head <= c.max_tailwind_m_s && std::abs(cross) <= c.max_crosswind_m_s) break;
      r.headwind_m_s = r.crosswind_m_s = 0.0;
    }
  }
  const double turbulence_draw = rng.uniform(), shear_draw = rng.uniform();
  if (c.turbulence_w20_max_m_s > 0.0)
    r.w20_m_s = c.turbulence_w20_min_m_s + (c.turbulence_w20_max_m_s - c.turbulence_w20_min_m_s) * turbulence_draw;
  r.shear = shear_draw < c.shear_probability;
  const double radar_draw = rng.uniform();
  if (c.radar_sigma_max_m > 0.0) r.radar_sigma_m = c.radar_sigma_max_m * radar_draw;
  // The lateral axis's, last.
  r.lateral_offset_m = c.lateral_offset_sigma_m * rng.gaussian();
  r.heading_error_rad = c.heading_error_sigma_rad * rng.gaussian();
  const double cross_draw = rng.gaussian();
  if (c.wind == CampaignWind::kHeadwind) r.crosswind_m_s = c.crosswind_sigma_m_s * cross_draw;
  return r;
}

std::string_view to_string(CampaignWind w) noexcept {
  return w == CampaignWind::kSpeedDirection ? "speed-direction" : "headwind";
}

CampaignWind parse_campaign_wind(std::string_view name) {
  if (name == "headwind") return CampaignWind::kHeadwind;
  if (name == "speed-direction") return CampaignWind::kSpeedDirection;
  throw std::invalid_argument("wind = \"" + std::string(name) + "\": expected one of headwind, speed-direction");
}

Dispersion dispersion_of(std::span<const double> values) {
  Dispersion d;
  d.count = values.size();
  if (values.empty()) return d;
  double sum = 0.0;
  for (double v : values) sum += v;
  d.mean = sum / static_cast<double>(values.size());
  double ss = 0.0;
  for (double v : values) ss += (v - d.mean) * (v - d.mean);
  d.sigma = values.size() > 1 ? std::sqrt(ss / static_cast<double>(values.size() - 1)) : 0.0;
  d.low_2sigma = d.mean - 2.0 * d.sigma;
  d.high_2sigma = d.mean + 2.0 * d.sigma;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  d.min = *lo;
  d.max = *hi;
  return d;
}

double normal_upper_tail(double x, double mean, double sigma) noexcept {
  if (!(sigma > 0.0)) return x < mean ? 1.0 : 0.0;
  return 0.5 * std::erfc((x - mean) / (sigma * std::numbers::sqrt2));
}

void RunningDispersion::add(double v) noexcept {
  ++n_;
  const double d = v - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (v - mean_);
  min_ = n_ == 1 ? v : std::min(min_, v);
  max_ = n_ == 1 ? v : std::max(max_, v);
}

Dispersion RunningDispersion::dispersion() const noexcept {
  Dispersion d;
  d.count = n_;
  if (n_ == 0) return d;
  d.mean = mean_;
  d.sigma = n_ > 1 ? std::sqrt(m2_ / static_cast<double>(n_ - 1)) : 0.0;
  d.low_2sigma = d.mean - 2.0 * d.sigma;
  d.high_2sigma = d.mean + 2.0 * d.sigma;
  d.min = min_;
  d.max = max_;
  return d;
}

ProbabilityInterval clopper_pearson(std::uint64_t count, std::uint64_t runs, double confidence) {
  if (runs == 0 || count > runs || !(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("clopper_pearson: count <= runs, runs > 0 and confidence in (0, 1) expected");
  const double a = 1.0 - confidence;
  const auto k = static_cast<double>(count), n = static_cast<double>(runs);
  ProbabilityInterval i;
  i.low = count == 0 ? 0.0 : boost::math::ibeta_inv(k, n - k + 1.0, a / 2.0);
  i.high = count == runs ? 1.0 : boost::math::ibeta_inv(k + 1.0, n - k, 1.0 - a / 2.0);
  return i;
}

CampaignAccumulator::CampaignAccumulator(const CampaignParams& c, const ApproachGeometryParams& geometry)
    : c_(c), geometry_(geometry) {
  s_.wires.assign(geometry.profile == ApproachProfile::kCarrier ? geometry.wire_count + 1 : 0, 0);
}

void CampaignAccumulator::add(const ApproachOutcome& o) {
  ++s_.runs;
  if (o.waved_off) {
    ++s_.waved_off;
    ++s_.waveoffs_by_reason[static_cast<std::size_t>(o.waveoff_reason)];
  } else if (o.touched_down) {
    ++s_.landed;
    point_.add(o.touchdown_point_m);
    sink_.add(o.sink_rate_m_s);
    time_.add(o.touchdown_time_s);
    lateral_.add(o.touchdown_lateral_m);
    crab_.add(o.touchdown_crab_rad);
    if (o.touchdown_point_m < c_.short_limit_m) ++s_.short_landing.count;
    if (o.touchdown_point_m > c_.long_limit_m) ++s_.long_landing.count;
    if (o.sink_rate_m_s > c_.max_sink_rate_m_s) ++s_.hard_landing.count;
    if (o.undershoot) ++s_.undershoots;
    else if (geometry_.profile == ApproachProfile::kCarrier)
      ++s_.wires[std::min<std::size_t>(o.wire, geometry_.wire_count)];
  } else {
    ++s_.unfinished;
  }
}

CampaignSummary CampaignAccumulator::summary() const {
  CampaignSummary s = s_;
  s.touchdown_point_m = point_.dispersion();
  s.sink_rate_m_s = sink_.dispersion();
  s.touchdown_time_s = time_.dispersion();
  s.touchdown_lateral_m = lateral_.dispersion();
  s.touchdown_crab_rad = crab_.dispersion();
  s.lateral_within = s.landed > 0 && std::abs(s.touchdown_lateral_m.low_2sigma) <= c_.lateral_limit_m &&
                     std::abs(s.touchdown_lateral_m.high_2sigma) <= c_.lateral_limit_m;
  const double runs = static_cast<double>(std::max<std::uint64_t>(s.runs, 1));
  const auto judge = [&](Exceedance& e, double fitted) {
    e.empirical = static_cast<double>(e.count) / runs;
    e.fitted = fitted;
    if (s.runs > 0) e.interval = clopper_pearson(e.count, s.runs);
    e.within = e.empirical <= c_.probability_limit && e.fitted <= c_.probability_limit;
    e.demonstrated = s.runs > 0 && e.interval.high <= c_.probability_limit;
  };
  const auto& p = s.touchdown_point_m;
  judge(s.short_landing, normal_upper_tail(-c_.short_limit_m, -p.mean, p.sigma));
  judge(s.long_landing, normal_upper_tail(c_.long_limit_m, p.mean, p.sigma));
  judge(s.hard_landing, normal_upper_tail(c_.max_sink_rate_m_s, s.sink_rate_m_s.mean, s.sink_rate_m_s.sigma));
  if (geometry_.profile == ApproachProfile::kCarrier && s.landed > 0) {
    s.target_wire_rate = static_cast<double>(s.wires[geometry_.target_wire]) / static_cast<double>(s.landed);
    s.any_wire_rate = 1.0 - static_cast<double>(s.wires[0] + s.undershoots) / static_cast<double>(s.landed);
  }
  return s;
}

CampaignSummary summarize(std::span<const ApproachOutcome> outcomes, const CampaignParams& c,
                          const ApproachGeometryParams& geometry) {
  CampaignAccumulator a(c, geometry);
  for (const auto& o : outcomes) a.add(o);
  return a.summary();
}

}  // namespace als
