#pragma once
// Dryden turbulence, low altitude (MIL-F-8785C §3.7.2.3 and §3.7.2.4;
// MIL-HDBK-1797 appendix A), the gust velocities ug, vg, wg [m/s] an
// aircraft flying at airspeed V through a frozen field meets in time.
//
// Spatial PSDs (one-sided in Ω [rad/m]; ∫₀^∞ Φ dΩ = σ²):
//   Φu(Ω) = σu² (2 Lu / π) / (1 + (Lu Ω)²)
//   Φw(Ω) = σw² (Lw / π) (1 + 3 (Lw Ω)²) / (1 + (Lw Ω)²)²      (Φv: Lv, σv)
// MIL-HDBK-1797 writes the w and v forms with 2 Lw, 2 Lv and halves the
// lengths (Lw = h/2, Lv = Lu/2): the same spectra, other numbers in a table.
// In time, ω = Ω V and Φ(ω) = Φ(ω / V) / V.
//
// Scales below 1000 ft (h in ft, clipped at 10 ft; W20 the wind at 20 ft):
//   Lu = Lv = h / (0.177 + 0.000823 h)^1.2,  Lw = h           (8785C)
//   σw = 0.1 W20,  σu = σv = σw / (0.177 + 0.000823 h)^0.4
//
// Forming filters, each exact at the sample: with a = V / L,
//   u:  x' = −a x + n,                          ug = σu √(2a) x
//   w:  x1' = −a x1 + n, x2' = −a x2 + a x1,    wg = σw √a (√3 x1 + (1 − √3) x2)
// (wg / n = σw √a (√3 s + a) / (s + a)², the Dryden form; both outputs have
// variance σ² for unit-intensity white n). One step advances x by the exact
// transition e^(AΔt) and adds a Gaussian draw with the exact covariance
// Qd = ∫₀^Δt e^(As) B Bᵀ e^(Aᵀs) ds, so the sampled process has the
// autocorrelation of the continuous one at every lag nΔt. The scales follow
// the altitude each step (the filters' states carry over).

#include <cstdint>
#include <string_view>

#include "als/blocks/random.hpp"

namespace als {

enum class DrydenSpec : std::uint8_t { kMilF8785C, kMilHdbk1797 };
std::string_view to_string(DrydenSpec s) noexcept;

//! W20 of the named intensities (MIL-F-8785C fig. 11): light 15 kt,
//! moderate 30 kt, severe 45 kt [m/s].
double w20_light_m_s() noexcept;
double w20_moderate_m_s() noexcept;
double w20_severe_m_s() noexcept;

struct DrydenScales {
  double sigma_u_m_s, sigma_v_m_s, sigma_w_m_s;  //!< intensities [m/s]
  double length_u_m, length_v_m, length_w_m;     //!< scale lengths as the spec tabulates them [m]
};

//! The low-altitude scales at altitude_m above ground [m] (clipped to
//! [10 ft, 1000 ft]) for the wind at 20 ft w20_m_s [m/s].
DrydenScales dryden_low_altitude(double altitude_m, double w20_m_s, DrydenSpec spec = DrydenSpec::kMilF8785C);

//! The length the 8785C w and v forms take: the tabulated one (8785C), or
//! twice it (1797 tabulates them halved) [m]. The filters' corner is V / it.
double dryden_form_length_v(const DrydenScales& s, DrydenSpec spec) noexcept;
double dryden_form_length_w(const DrydenScales& s, DrydenSpec spec) noexcept;

//! The one-sided temporal PSDs of the header at ω [rad/s] for airspeed V
//! [m/s], in (m/s)² per (rad/s).
double dryden_psd_u(const DrydenScales& s, double airspeed_m_s, double omega_rad_s, DrydenSpec spec);
double dryden_psd_v(const DrydenScales& s, double airspeed_m_s, double omega_rad_s, DrydenSpec spec);
double dryden_psd_w(const DrydenScales& s, double airspeed_m_s, double omega_rad_s, DrydenSpec spec);

struct DrydenTurbulenceParams {
  double w20_m_s{30.0 * 1852.0 / 3600.0};  //!< W20, the wind at 20 ft [m/s] (moderate), in [0, 50]
  DrydenSpec spec{DrydenSpec::kMilF8785C};
  //! Form vg as well; off for an aircraft without a lateral axis (vg stays
  //! 0, and its two draws per sample are not taken).
  bool lateral{true};
  void validate() const;
  bool operator==(const DrydenTurbulenceParams&) const = default;
};

//! The gusts of one sample [m/s]: along the flight path (u, a tailwind
//! gust positive), to the right (v) and down (w).
struct Gust {
  double u_m_s{0.0};
  double v_m_s{0.0};
  double w_m_s{0.0};
};

class DrydenTurbulence {
 public:
  using Params = DrydenTurbulenceParams;

  DrydenTurbulence() : DrydenTurbulence(Params{}, 0.05, 1) {}
  //! Validates params and dt_s (0 < Δt <= 10 s); throws ParameterError.
  DrydenTurbulence(const Params& params, double dt_s, std::uint64_t seed);

  //! The filters at rest, the stream reseeded. From rest the first samples
  //! have less than σ: start_stationary() draws the states from their
  //! stationary distribution instead.
  void reset(std::uint64_t seed) noexcept;
  void start_stationary(double altitude_m, double airspeed_m_s) noexcept;

  //! The gusts of the next sample at altitude_m [m] and airspeed_m_s [m/s]
  //! (> 0); five Gaussian draws per call (u, v, v, w, w), three without
  //! the lateral gust (u, w, w).
  Gust step(double altitude_m, double airspeed_m_s) noexcept;

  const Gust& gust() const noexcept { return gust_; }
  const Params& params() const noexcept { return params_; }

 private:
  struct SecondOrder {
    double x1{0.0}, x2{0.0};
  };
  double step_first(double& x, double a) noexcept;
  double step_second(SecondOrder& s, double a) noexcept;

  Params params_;
  double dt_s_;
  Xoshiro256ss rng_;
  double xu_{0.0};
  SecondOrder v_{}, w_{};
  Gust gust_{};
};

}  // namespace als
