#include "study.hpp"

#include "als/analysis/costs.hpp"
#include "als/analysis/cost_functions.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace als::study {

bool progress_wanted() { return isatty(fileno(stderr)) != 0; }

const ParameterTable<StudyConfig>& study_parameter_table() {
  static const auto table = [] {
    ParameterTable<StudyConfig> t;
    t.add_all<LoopConfig>(loop_parameter_table(), [](StudyConfig& c) -> LoopConfig& { return c.loop; });
    t.add_all<ApproachConfig>(approach_parameter_table(), [](StudyConfig& c) -> ApproachConfig& { return c.approach; });
    return t;
  }();
  return table;
}

StudyConfig load_study_config(const std::optional<std::string>& config_path, const std::vector<std::string>& overrides) {
  StudyConfig c;
  const auto set_keys = load_settings(study_parameter_table(), c, config_path, overrides);
  c.loop.explicitly_set = set_keys;
  c.loop.finalize();
  c.approach.explicitly_set = set_keys;
  c.approach.finalize(c.loop);
  return c;
}

StudyConfig CommonOptions::load_all() const {
  std::vector<std::string> all = overrides;
  if (duration_s) all.push_back("scenario.duration_s=" + std::to_string(*duration_s));
  if (seed) all.push_back("scenario.seed=" + std::to_string(*seed));
  if (noise_filter) all.push_back("noise_filter.enabled=true");
  return load_study_config(config_path, all);
}

std::uint64_t sample_count(const LoopConfig& c) {
  return static_cast<std::uint64_t>(std::llround(c.scenario.duration_s / c.params.ground.dt_s)) + 1;
}

void add_constraint_options(CLI::App& app, ConstraintSettings& c, const std::string& what) {
  app.add_option("--min-gm", c.min_gain_margin_db, what + "minimum open-loop gain margin [dB]");
  app.add_option("--min-pm", c.min_phase_margin_deg, what + "minimum open-loop phase margin [deg]");
  app.add_option("--max-overshoot", c.max_overshoot_pct, what + "maximum step overshoot [%]");
  app.add_option("--min-bandwidth", c.min_bandwidth_rad_s, what + "minimum closed-loop bandwidth, -3 dB [rad/s] (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-settling", c.max_settling_s, what + "maximum unit-step settling time, +-5 % [s] (default: none)")
      ->check(CLI::PositiveNumber);
}

nlohmann::json constraints_json(const ConstraintSettings& c) {
  nlohmann::json j = {{"min_gain_margin_db", c.min_gain_margin_db},
                      {"min_phase_margin_deg", c.min_phase_margin_deg},
                      {"max_overshoot_pct", c.max_overshoot_pct}};
  if (c.min_bandwidth_rad_s > 0.0) j["min_bandwidth_rad_s"] = c.min_bandwidth_rad_s;
  if (std::isfinite(c.max_settling_s)) j["max_settling_s"] = c.max_settling_s;
  return j;
}

nlohmann::json step_json(const StepMetrics& m) {
  return {{"overshoot_pct", m.overshoot_pct},
          {"rise_10_90_s", m.rise_10_90_s},
          {"time_to_peak_s", m.time_to_peak_s},
          {"settling_s", std::isfinite(m.settling_s) ? nlohmann::json(m.settling_s) : nlohmann::json()},
          {"steady_state_error", m.steady_state_error}};
}

void print_row(const char* label, int label_width, const nlohmann::json& left, const nlohmann::json& right,
               const char* group, const char* key, const char* fmt, int width) {
  char a[32], b[32];
  std::snprintf(a, sizeof a, fmt, left[group][key].get<double>());
  std::snprintf(b, sizeof b, fmt, right[group][key].get<double>());
  std::printf("%-*s %*s %*s\n", label_width, label, width, a, width + 2, b);
}

nlohmann::json figures_json(const LoopFigures& f) {
  return {{"stable", f.stable},
          {"spectral_radius", f.spectral_radius},
          {"open_loop", {{"gain_margin_db", f.gain_margin_db}, {"phase_crossover_rad_s", f.phase_crossover_rad_s},
                         {"phase_margin_deg", f.phase_margin_deg}, {"gain_crossover_rad_s", f.gain_crossover_rad_s}}},
          {"closed_loop_reading",
           {{"gain_margin_db", f.cl_gain_margin_db}, {"phase_crossover_rad_s", f.cl_phase_crossover_rad_s},
            {"phase_margin_deg", f.cl_phase_margin_deg}, {"gain_crossover_rad_s", f.cl_gain_crossover_rad_s},
            {"bandwidth_rad_s", f.bandwidth_rad_s}, {"peak_db", f.peak_db}, {"max_gain_db", f.peak_db},
            {"peak_rad_s", f.peak_rad_s}}}};
}

CLI::Option* add_json_option(CLI::App& app, std::optional<std::string>& path, const std::string& what) {
  return app.add_option("--json", path, what + " as JSON to FILE; - or no FILE: standard output")->expected(0, 1);
}

std::optional<std::string> json_target(const std::optional<std::string>& path) {
  if (!path) return std::nullopt;
  return path->empty() ? std::string("-") : *path;
}

CostSettings normalised_at_original(CostSettings cs, bool noise_filter) {
  ClosedLoop::Params original;
  original.ground.noise_filter_enabled = noise_filter;
  cs.turbulence_norm = turbulence_cost(original, cs);
  cs.step_norm = step_cost(original, cs);
  return cs;
}

}  // namespace als::study
