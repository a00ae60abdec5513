#include "als/analysis/frequency_response.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace als {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Where v falls through level between grid points i−1 and i (first such i at
// or after start), interpolated in log ω; also the value of other there.
struct Crossing {
  double omega{kNaN};
  double other{kNaN};
};
Crossing falling_through(const std::vector<double>& w, const std::vector<double>& v, double level,
                         const std::vector<double>& other, std::size_t start = 1) {
  for (std::size_t i = std::max<std::size_t>(start, 1); i < v.size(); ++i) {
    if (v[i - 1] > level && v[i] <= level) {
      const double f = (v[i - 1] - level) / (v[i - 1] - v[i]);
      const double lw = std::log(w[i - 1]) + f * (std::log(w[i]) - std::log(w[i - 1]));
      return {std::exp(lw), other[i - 1] + f * (other[i] - other[i - 1])};
    }
  }
  return {};
}

}  // namespace

std::vector<double> log_grid(double lo, double hi, std::size_t n) {
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i)
    w[i] = lo * std::pow(hi / lo, static_cast<double>(i) / static_cast<double>(n - 1));
  return w;
}

Bode to_bode(const std::vector<double>& omega, const std::vector<std::complex<double>>& h, double first_max) {
  Bode b;
  b.omega_rad_s = omega;
  double prev = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    b.magnitude_db.push_back(20.0 * std::log10(std::abs(h[i])));
    double ph = std::arg(h[i]) * 180.0 / std::numbers::pi;
    if (i == 0) {
      while (ph > first_max) ph -= 360.0;
      while (ph <= first_max - 360.0) ph += 360.0;
    } else {
      while (ph - prev > 180.0) ph -= 360.0;
      while (ph - prev <= -180.0) ph += 360.0;
    }
    b.phase_deg.push_back(ph);
    prev = ph;
  }
  return b;
}

LoopFigures figures_from(const Bode& T, const Bode& L) {
  LoopFigures f;
  const auto& w = T.omega_rad_s;
  // Open loop.
  const auto gc = falling_through(w, L.magnitude_db, 0.0, L.phase_deg);
  f.gain_crossover_rad_s = gc.omega;
  f.phase_margin_deg = 180.0 + gc.other;
  const auto pc = falling_through(w, L.phase_deg, -180.0, L.magnitude_db);
  f.phase_crossover_rad_s = pc.omega;
  f.gain_margin_db = -pc.other;
  // Closed-loop reading.
  std::size_t peak = 0;
  for (std::size_t i = 1; i < w.size(); ++i)
    if (T.magnitude_db[i] > T.magnitude_db[peak]) peak = i;
  f.peak_db = T.magnitude_db[peak];
  f.peak_rad_s = w[peak];
  const auto cpc = falling_through(w, T.phase_deg, -180.0, T.magnitude_db);
  f.cl_phase_crossover_rad_s = cpc.omega;
  f.cl_gain_margin_db = -cpc.other;
  const auto cgc = falling_through(w, T.magnitude_db, 0.0, T.phase_deg, peak + 1);
  f.cl_gain_crossover_rad_s = cgc.omega;
  f.cl_phase_margin_deg = 180.0 + cgc.other;
  f.bandwidth_rad_s = falling_through(w, T.magnitude_db, -3.0, T.phase_deg).omega;
  return f;
}

LoopFigures loop_figures(const ClosedLoop::Params& params, std::size_t points, LoopAxis axis) {
  const auto closed = linearize(params, LoopCut::kClosed, axis);
  LoopFigures f;
  f.spectral_radius = closed.spectral_radius();
  f.stable = f.spectral_radius < 1.0;
  if (!f.stable) {
    const double r = f.spectral_radius;
    f = LoopFigures{false, r, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
    return f;
  }
  const auto open = linearize(params, LoopCut::kOpen, axis);
  const auto w = log_grid(0.01, std::numbers::pi / params.ground.dt_s * 0.999, points);
  std::vector<std::complex<double>> t, l;
  for (double x : w) {
    t.push_back(closed.response(x));
    l.push_back(open.response(x));
  }
  auto figures = figures_from(to_bode(w, t, 180.0), to_bode(w, l, 0.0));
  figures.stable = true;
  figures.spectral_radius = f.spectral_radius;
  return figures;
}

}  // namespace als
