#pragma once
// A Monte-Carlo certification campaign of approaches: what is dispersed, the
// limits the touchdowns are judged by, and the statistics of the outcomes.
//
// Run i draws from its own stream, derive_seed(S, i + 1), so every run is
// the same whatever the thread count or the batch it falls in:
//   G, τ1, τ2      uniform within ± their dispersion (a fraction of the value)
//   offset         gaussian, σ = offset_sigma_m, from the intercept altitude
//   headwind       gaussian, mean and σ (negative: a tailwind)
//   deck phase     uniform in [0, 2π)
//   seed           the turbulence and radar-noise streams
// and after them (an airframe; the paper plant's draws above stay as they were):
//   weight, c.g.   uniform within ± mass_dispersion (a fraction of the
//                  weight) and ± cg_dispersion_mac (of c̄)
//   wind           wind = "speed-direction": speed uniform in [0, wind_speed_max]
//                  from a direction uniform around the compass, drawn again
//                  until its headwind, tailwind and crosswind are inside the
//                  demonstration envelope (AC 20-57A: 25, 10 and 15 kt); its
//                  headwind replaces the gaussian one above
//   turbulence     W20 uniform in [turbulence_w20_min, turbulence_w20_max]
//                  (both 0: the configured air's)
//   shear          with probability shear_probability the run flies the
//                  shear profile (8 kt per 100 ft below 200 ft), its headwind
//                  the wind at 200 ft
//   radar noise    σn of its white part uniform in [0, radar_sigma_max_m]
//                  (0: the configured σn)
// and last, the lateral axis's (drawn whether it flies or not):
//   lateral        the lock-on's offset from the course and heading error,
//                  gaussian (σ lateral_offset_sigma_m, heading_error_sigma_rad);
//                  wind = "headwind": a crosswind gaussian (σ crosswind_sigma_m_s)
//
// The lateral touchdown is judged by AC 20-57A's dispersion criterion: the
// touchdowns' mean ± 2σ within lateral_limit_m (27 ft) of the centreline.
//
// The limits' defaults are the automatic-landing certification criteria
// (FAA AC 120-28D, AC 20-57A): touchdown short of 60 m or beyond 823 m
// (2700 ft) from the threshold, and a sink rate above 3 m/s (10 ft/s), each
// at most 1e-6. The fitted-tail probability is the normal tail of the
// sample's mean and σ; a campaign of N runs shows an empirical probability
// no finer than 1/N, and its Clopper–Pearson interval says what that count
// demonstrates: with k events in N runs, at confidence 1 − a,
//   low  = Beta⁻¹(a/2; k, N − k + 1)       (0 when k = 0)
//   high = Beta⁻¹(1 − a/2; k + 1, N − k)   (1 when k = N)
// so no event in N runs bounds the probability by 1 − (a/2)^(1/N) ≈ 3.69/N at
// 95 %: a limit of 1e-6 takes 3.7 million event-free approaches to show.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "als/approach/approach_flight.hpp"

namespace als {

//! How a campaign draws its wind: a gaussian headwind (mean, σ), or a speed
//! and a direction inside the demonstration envelope.
enum class CampaignWind : std::uint8_t { kHeadwind, kSpeedDirection };
std::string_view to_string(CampaignWind w) noexcept;
//! "headwind" or "speed-direction"; throws std::invalid_argument naming the field.
CampaignWind parse_campaign_wind(std::string_view name);

struct CampaignParams {
  double gain_dispersion{0.2};        //!< G within ± this fraction [-], in [0, 0.9]
  double tau1_dispersion{0.2};        //!< τ1 within ± this fraction [-]
  double tau2_dispersion{0.2};        //!< τ2 within ± this fraction [-]
  double offset_sigma_m{5.0};         //!< σ of the lock-on offset [m]
  double headwind_mean_m_s{5.0};      //!< [m/s]
  double headwind_sigma_m_s{5.0};     //!< [m/s]
  bool deck_phase_dispersed{true};    //!< the deck's phase uniform in [0, 2π); false: the configured one
  double mass_dispersion{0.0};        //!< an airframe's weight within ± this fraction [-], in [0, 0.5]
  double cg_dispersion_mac{0.0};      //!< an airframe's c.g. within ± this [fraction of c̄], in [0, 0.2]
  double turbulence_w20_min_m_s{0.0};  //!< an airframe's Dryden W20 uniform from this [m/s]
  double turbulence_w20_max_m_s{0.0};  //!< ... to this [m/s] (0: not dispersed), in [min, 50]
  double shear_probability{0.0};       //!< an airframe's run flies the shear profile with this probability [-]
  double radar_sigma_max_m{0.0};       //!< the radar noise's white σn uniform up to this [m] (0: not dispersed), in [0, 100]
  CampaignWind wind{CampaignWind::kHeadwind};
  double wind_speed_max_m_s{25.0 * 1852.0 / 3600.0};  //!< speed-direction: the speed's upper end [m/s]
  double max_headwind_m_s{25.0 * 1852.0 / 3600.0};    //!< speed-direction: the envelope's headwind [m/s] (AC 20-57A)
  double max_tailwind_m_s{10.0 * 1852.0 / 3600.0};    //!< ... tailwind [m/s]
  double max_crosswind_m_s{15.0 * 1852.0 / 3600.0};   //!< ... crosswind [m/s]
  double lateral_offset_sigma_m{0.0};     //!< σ of the lock-on's offset right of the course [m], in [0, 1000]
  double heading_error_sigma_rad{0.0};    //!< σ of the lock-on's heading error [rad], in [0, 0.5]
  double crosswind_sigma_m_s{0.0};        //!< wind = "headwind": σ of a gaussian crosswind [m/s], in [0, 50]
  double lateral_limit_m{27.0 * 0.3048};  //!< the touchdowns' mean ± 2σ within this of the centreline [m] (AC 20-57A)
  double short_limit_m{60.0};         //!< touchdown short of this past the threshold: short [m]
  double long_limit_m{823.0};         //!< ... beyond it: long [m]
  double max_sink_rate_m_s{3.0};      //!< touchdown sink rate limit [m/s]
  double probability_limit{1e-6};     //!< each event at most this probability [-]
  void validate() const;
};

//! Run `index` of the campaign with master seed `seed`, about `base` (the
//! nominal aircraft).
ApproachRun draw_run(const CampaignParams& c, const AircraftModelParams& base, std::uint64_t seed,
                     std::uint64_t index);

//! Mean, σ and the 2σ band of one figure.
struct Dispersion {
  std::uint64_t count{0};
  double mean{0.0};
  double sigma{0.0};
  double low_2sigma{0.0};   //!< mean − 2σ
  double high_2sigma{0.0};  //!< mean + 2σ
  double min{0.0};
  double max{0.0};
};
Dispersion dispersion_of(std::span<const double> values);

//! The same figures of a stream, in constant memory (Welford's update).
class RunningDispersion {
 public:
  void add(double v) noexcept;
  Dispersion dispersion() const noexcept;

 private:
  std::uint64_t n_{0};
  double mean_{0.0}, m2_{0.0}, min_{0.0}, max_{0.0};
};

//! The two-sided Clopper–Pearson interval of a binomial probability from
//! count events in runs trials, at confidence (0, 1).
struct ProbabilityInterval {
  double low{0.0};
  double high{1.0};
};
ProbabilityInterval clopper_pearson(std::uint64_t count, std::uint64_t runs, double confidence = 0.95);

//! One certification event: how often it happened and its fitted tail.
struct Exceedance {
  std::uint64_t count{0};       //!< runs in which it happened
  double empirical{0.0};        //!< count / runs
  double fitted{0.0};           //!< the normal tail of the landed runs' figure
  ProbabilityInterval interval{};  //!< Clopper–Pearson, 95 %, of the empirical probability
  bool within{false};           //!< both at most probability_limit (empirical: at most one in N)
  bool demonstrated{false};     //!< the interval's high end at most probability_limit
};

struct CampaignSummary {
  std::uint64_t runs{0};
  std::uint64_t landed{0};
  std::uint64_t waved_off{0};
  std::uint64_t unfinished{0};
  std::array<std::uint64_t, kWaveOffReasons> waveoffs_by_reason{};
  Dispersion touchdown_point_m{};
  Dispersion sink_rate_m_s{};
  Dispersion touchdown_time_s{};
  //! The lateral axis (0 when it is not flown): right of the centreline, the crab.
  Dispersion touchdown_lateral_m{};
  Dispersion touchdown_crab_rad{};
  bool lateral_within{false};   //!< |mean ± 2σ| of touchdown_lateral_m at most lateral_limit_m
  Exceedance short_landing{};
  Exceedance long_landing{};
  Exceedance hard_landing{};
  //! carrier: by wire caught, [0] bolters (ramp strikes apart); the target wire's share.
  std::vector<std::uint64_t> wires{};
  //! touchdowns before the threshold (short landings) or the ramp (ramp strikes)
  std::uint64_t undershoots{0};
  double target_wire_rate{0.0};
  double any_wire_rate{0.0};
};

//! A campaign's summary as its outcomes stream in, in constant memory.
class CampaignAccumulator {
 public:
  CampaignAccumulator(const CampaignParams& c, const ApproachGeometryParams& geometry);
  void add(const ApproachOutcome& o);
  CampaignSummary summary() const;

 private:
  CampaignParams c_;
  ApproachGeometryParams geometry_;
  CampaignSummary s_{};
  RunningDispersion point_{}, sink_{}, time_{}, lateral_{}, crab_{};
};

CampaignSummary summarize(std::span<const ApproachOutcome> outcomes, const CampaignParams& c,
                          const ApproachGeometryParams& geometry);

//! P(X > x) of a normal (mean, σ); P(X < x) is upper_tail(−x) of (−mean).
double normal_upper_tail(double x, double mean, double sigma) noexcept;

}  // namespace als
