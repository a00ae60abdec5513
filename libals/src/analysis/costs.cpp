#include "als/analysis/costs.hpp"

namespace als {

double integral_square_error(std::span<const double> x, double dt_s, double target) noexcept {
  if (x.size() < 2) return 0.0;
  double sum = 0.0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double d = target - x[n];
    sum += (n == 0 || n + 1 == x.size()) ? 0.5 * d * d : d * d;
  }
  return sum * dt_s;
}

}  // namespace als
