#include "als/approach/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
  return r;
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

CampaignSummary summarize(std::span<const ApproachOutcome> outcomes, const CampaignParams& c,
                          const ApproachGeometryParams& geometry) {
  CampaignSummary s;
  s.runs = outcomes.size();
  std::vector<double> point, sink, time;
  const bool carrier = geometry.profile == ApproachProfile::kCarrier;
  s.wires.assign(carrier ? geometry.wire_count + 1 : 0, 0);
  for (const auto& o : outcomes) {
    if (o.waved_off) {
      ++s.waved_off;
      ++s.waveoffs_by_reason[static_cast<std::size_t>(o.waveoff_reason)];
    } else if (o.touched_down) {
      ++s.landed;
      point.push_back(o.touchdown_point_m);
      sink.push_back(o.sink_rate_m_s);
      time.push_back(o.touchdown_time_s);
      if (o.touchdown_point_m < c.short_limit_m) ++s.short_landing.count;
      if (o.touchdown_point_m > c.long_limit_m) ++s.long_landing.count;
      if (o.sink_rate_m_s > c.max_sink_rate_m_s) ++s.hard_landing.count;
      if (o.undershoot) ++s.undershoots;
      else if (carrier) ++s.wires[std::min<std::size_t>(o.wire, geometry.wire_count)];
    } else {
      ++s.unfinished;
    }
  }
  s.touchdown_point_m = dispersion_of(point);
  s.sink_rate_m_s = dispersion_of(sink);
  s.touchdown_time_s = dispersion_of(time);
  const double runs = static_cast<double>(std::max<std::uint64_t>(s.runs, 1));
  const auto judge = [&](Exceedance& e, double fitted) {
    e.empirical = static_cast<double>(e.count) / runs;
    e.fitted = fitted;
    e.within = e.empirical <= c.probability_limit && e.fitted <= c.probability_limit;
  };
  const auto& p = s.touchdown_point_m;
  judge(s.short_landing, normal_upper_tail(-c.short_limit_m, -p.mean, p.sigma));
  judge(s.long_landing, normal_upper_tail(c.long_limit_m, p.mean, p.sigma));
  judge(s.hard_landing, normal_upper_tail(c.max_sink_rate_m_s, s.sink_rate_m_s.mean, s.sink_rate_m_s.sigma));
  if (carrier && s.landed > 0) {
    s.target_wire_rate = static_cast<double>(s.wires[geometry.target_wire]) / static_cast<double>(s.landed);
    s.any_wire_rate =
        1.0 - static_cast<double>(s.wires[0] + s.undershoots) / static_cast<double>(s.landed);
  }
  return s;
}

}  // namespace als
