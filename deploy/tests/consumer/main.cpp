// Flies the paper's step with the installed library and prints its overshoot.
#include <cstdio>
#include <vector>

#include "als/analysis/step_metrics.hpp"
#include "als/loop/closed_loop.hpp"
#include "als/version.hpp"

int main() {
  als::ScenarioParams settings;
  als::ClosedLoop loop(als::make_scenario(als::Scenario::kStep, als::ClosedLoop::Params{}, settings));
  std::vector<double> z;
  loop.run(1201, [&](const als::ClosedLoop::Sample& s) { z.push_back(s.altitude_m); });
  const auto m = als::step_metrics(z, 0.05, settings.step_height_m);
  std::printf("als %s: step overshoot %.1f %%\n", als::kVersion, m.overshoot_pct);
  return 0;
}
