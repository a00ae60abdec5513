#include "als/analysis/steepest_descent.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace als {

DescentResult steepest_descent(const ClosedLoop::Params& start, const BatchCostFunction& cost, DescentSettings s,
                               const std::function<void(int, double, const std::vector<double>&)>& progress) {
  const std::size_t n = s.variables.size();
  if (n == 0) throw std::invalid_argument("steepest_descent: no variables to optimise");
  std::vector<double> x0(n);
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = gain_value(start, s.variables[i]);
    if (!(x0[i] > 0.0))
      throw std::invalid_argument("steepest_descent: " + std::string(to_string(s.variables[i])) +
                                  " starts at " + std::to_string(x0[i]) + "; scaling needs a positive start");
  }
  if (s.lower.empty()) for (double v : x0) s.lower.push_back(0.01 * v);
  if (s.upper.empty()) for (double v : x0) s.upper.push_back(100.0 * v);
  if (s.lower.size() != n || s.upper.size() != n)
    throw std::invalid_argument("steepest_descent: one lower and one upper bound per variable");

  DescentResult r;
  // x_i = x_i,0 · e^(u_i): u is the log of the relative change
  auto value = [&](const std::vector<double>& u, std::size_t i) { return x0[i] * std::exp(u[i]); };
  auto at = [&](const std::vector<double>& u) {
    ClosedLoop::Params p = start;
    for (std::size_t i = 0; i < n; ++i) gain_ref(p, s.variables[i]) = value(u, i);
    return p;
  };
  auto inside = [&](const std::vector<double>& u) {
    for (std::size_t i = 0; i < n; ++i)
      if (value(u, i) < s.lower[i] || value(u, i) > s.upper[i]) return false;
    return true;
  };
  auto clamp = [&](std::vector<double>& u) {
    for (std::size_t i = 0; i < n; ++i) u[i] = std::clamp(u[i], std::log(s.lower[i] / x0[i]), std::log(s.upper[i] / x0[i]));
  };
  // J at each of the points us, the ones inside the bounds in one call.
  auto J_all = [&](const std::vector<std::vector<double>>& us) {
    std::vector<double> j(us.size(), std::numeric_limits<double>::infinity());
    std::vector<ClosedLoop::Params> sets;
    std::vector<std::size_t> where;
    for (std::size_t k = 0; k < us.size(); ++k)
      if (inside(us[k])) {
        sets.push_back(at(us[k]));
        where.push_back(k);
      }
    std::vector<double> costs(sets.size());
    if (!sets.empty()) cost(sets, costs);
    for (std::size_t m = 0; m < sets.size(); ++m) j[where[m]] = costs[m];
    r.evaluations += static_cast<int>(us.size());
    return j;
  };
  auto J = [&](const std::vector<double>& u) { return J_all({u})[0]; };

  std::vector<double> u(n, 0.0);
  double j = J(u);
  if (!std::isfinite(j)) throw std::invalid_argument("steepest_descent: the start is unstable or out of bounds");
  r.initial_cost = j;
  double step = s.initial_step;
  const double h = s.gradient_step;
  for (r.iterations = 0; r.iterations < s.max_iterations; ++r.iterations) {
    std::vector<std::vector<double>> probes;
    for (std::size_t i = 0; i < n; ++i) {
      auto up = u, dn = u;
      up[i] += h;
      dn[i] -= h;
      probes.push_back(std::move(up));
      probes.push_back(std::move(dn));
    }
    const auto jprobe = J_all(probes);
    std::vector<double> g(n);
    double norm = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double jp = jprobe[2 * i], jm = jprobe[2 * i + 1];
      if (std::isfinite(jp) && std::isfinite(jm)) g[i] = (jp - jm) / (2 * h);
      else if (std::isfinite(jp)) g[i] = (jp - j) / h;
      else if (std::isfinite(jm)) g[i] = (j - jm) / h;
      else g[i] = 0.0;
      norm += g[i] * g[i];
    }
    norm = std::sqrt(norm);
    if (norm == 0.0) {
      r.stop_reason = "zero gradient";
      break;
    }
    bool accepted = false;
    while (step >= s.min_step) {
      auto next = u;
      for (std::size_t i = 0; i < n; ++i) next[i] -= step * g[i] / norm;
      clamp(next);
      const double jn = J(next);  // +inf for an unstable loop: rejected below
      if (jn < j) {
        const double gain = (j - jn) / j;
        u = next;
        j = jn;
        step *= 1.5;
        accepted = true;
        r.cost_history.push_back(j);
        if (progress) {
          std::vector<double> values(n);
          for (std::size_t i = 0; i < n; ++i) values[i] = value(u, i);
          progress(r.iterations, j, values);
        }
        if (gain < s.rel_tolerance) r.stop_reason = "relative improvement below tolerance";
        break;
      }
      step *= 0.5;
    }
    if (!accepted) {
      r.stop_reason = "step below min_step (no descent direction left)";
      break;
    }
    if (!r.stop_reason.empty()) break;
  }
  if (r.stop_reason.empty()) r.stop_reason = "max_iterations";
  r.params = at(u);
  r.cost = j;
  for (std::size_t i = 0; i < n; ++i) r.values.push_back(value(u, i));
  return r;
}

DescentResult steepest_descent(const ClosedLoop::Params& start, const CostFunction& cost, DescentSettings s,
                               const std::function<void(int, double, const std::vector<double>&)>& progress) {
  return steepest_descent(start, batched(cost), std::move(s), progress);
}

}  // namespace als
