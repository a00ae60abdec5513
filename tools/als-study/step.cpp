// als-study step: the step response's figures (Table 2) as JSON; with
// --axis lateral, the lateral loop's for a step of the course (the blocks as
// they run, limits and all: step_response()).

#include <cmath>
#include <memory>

#include "als/analysis/costs.hpp"
#include "als/analysis/linear_loop.hpp"
#include "als/analysis/step_metrics.hpp"
#include "als/io/text_file.hpp"
#include "als/loop/closed_loop.hpp"
#include "study.hpp"

namespace als::study {
namespace {

// Step metrics of one loop, keys with units.
nlohmann::json step_json(const LoopConfig& c, double duration_s, bool lateral) {
  auto sp = c.scenario;
  sp.duration_s = duration_s;
  const auto samples = static_cast<std::uint64_t>(std::llround(duration_s / c.params.ground.dt_s)) + 1;
  std::vector<double> z;
  if (lateral) {
    z = step_response(c.params, LoopAxis::kLateral, sp.step_height_m, samples);
  } else {
    ClosedLoop loop(make_scenario(Scenario::kStep, c.params, sp));
    loop.run(samples, [&](const ClosedLoop::Sample& x) { z.push_back(x.altitude_m); });
  }
  const auto m = step_metrics(z, c.params.ground.dt_s, sp.step_height_m);
  return {{"axis", lateral ? "lateral" : "pitch"},
          {"noise_filter", !lateral && c.params.ground.noise_filter_enabled},
          {"step_height_m", sp.step_height_m},
          {"duration_s", duration_s},
          {"overshoot_pct", m.overshoot_pct},
          {"peak_m", m.peak},
          {"time_to_peak_s", m.time_to_peak_s},
          {"rise_time_10_90_s", m.rise_10_90_s},
          {"rise_time_0_100_s", m.rise_0_100_s},
          {"settling_time_s", m.settling_s},
          {"steady_state_error_m", m.steady_state_error},
          {"cost_eq13_m2s", integral_square_error(z, c.params.ground.dt_s, sp.step_height_m)}};
}

}  // namespace

Subcommand add_step(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    bool noise_filter{false};
    double duration_s{60.0};
    std::string axis{"pitch"};
    std::optional<std::string> json;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("step", "step-response figures (Table 2) as JSON");
  o->common.add_to(*app, false);
  app->add_flag("--noise-filter", o->noise_filter, "with the noise-rejection filter");
  app->add_option("--duration", o->duration_s, "record length [s]")->check(CLI::Range(1.0, 1e5));
  app->add_option("--axis", o->axis, "pitch (an altitude step) or lateral (a step of the course, [m] right)")
      ->check(CLI::IsMember({"pitch", "lateral"}))
      ->capture_default_str();
  add_json_option(*app, o->json, "the figures (the default output is JSON on standard output)");
  return {app, [o] {
            auto common = o->common;
            if (o->noise_filter) common.overrides.push_back("noise_filter.enabled=true");
            io::write_text_file(json_target(o->json).value_or("-"), step_json(common.load(), o->duration_s, o->axis == "lateral").dump(2) + "\n");
            return 0;
          }};
}

}  // namespace als::study
