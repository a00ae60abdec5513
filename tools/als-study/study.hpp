#pragma once
// What the subcommands of als-study share: the options every one takes
// (--config, --set; the run options), progress lines, the figures as JSON.
// Each subcommand lives in its own file with its options beside its code
// and registers itself with add_<name>().

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "als/analysis/constrained_optimum.hpp"
#include "als/analysis/cost_functions.hpp"
#include "als/analysis/frequency_response.hpp"
#include "als/config/approach_config.hpp"
#include "als/config/config.hpp"

namespace als::study {

//! Progress lines for long work go to a terminal only: piped or redirected,
//! the tool stays quiet on stderr.
bool progress_wanted();

//! The configuration file as every command reads it: the loop's sections
//! and the approach's ([approach], [waveoff], [montecarlo], [certification]),
//! so the one file the tracker and the simulator take serves each command.
struct StudyConfig {
  LoopConfig loop;
  ApproachConfig approach;
};
const ParameterTable<StudyConfig>& study_parameter_table();
//! Loads and finalises both (the approach against the loop).
StudyConfig load_study_config(const std::optional<std::string>& config_path, const std::vector<std::string>& overrides);

struct CommonOptions {
  std::optional<std::string> config_path;
  std::vector<std::string> overrides;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  bool noise_filter{false};

  void add_to(CLI::App& app, bool with_run_options) {
    app.add_option("--config", config_path, "TOML configuration file")->check(CLI::ExistingFile);
    app.add_option("--set", overrides, "override one parameter: section.key=value (repeatable)")
        ->allow_extra_args(false);
    if (with_run_options) {
      app.add_option("--duration", duration_s, "run length [s] (default: scenario.duration_s)");
      app.add_option("--seed", seed, "master seed of the disturbances (default: scenario.seed)");
      app.add_flag("--noise-filter", noise_filter, "enable the noise-rejection filter (noise_filter.enabled)");
    }
  }

  StudyConfig load_all() const;
  LoopConfig load() const { return load_all().loop; }
};

std::uint64_t sample_count(const LoopConfig& c);
nlohmann::json figures_json(const LoopFigures& f);
//! One row of a two-column figure table: the same key of two JSON groups.
void print_row(const char* label, int label_width, const nlohmann::json& left, const nlohmann::json& right,
               const char* group, const char* key, const char* fmt, int width);

//! The constrained optimum's limits, one set of options for optimize and
//! pareto: --min-gm, --min-pm, --max-overshoot, --min-bandwidth,
//! --max-settling; what (e.g. "nlopt: ") leads each description.
void add_constraint_options(CLI::App& app, ConstraintSettings& c, const std::string& what);
nlohmann::json constraints_json(const ConstraintSettings& c);
//! The unit step's figures of a result (the settling time null when the
//! response did not settle in the record).
nlohmann::json step_json(const StepMetrics& m);

//! --json [FILE]: one meaning in every subcommand.
CLI::Option* add_json_option(CLI::App& app, std::optional<std::string>& path, const std::string& what);
//! Where --json writes: nullopt when not given, "-" for standard output.
std::optional<std::string> json_target(const std::optional<std::string>& path);

//! The combined cost's normalisation, w J_turb / J_turb,0 + (1 − w) J_step /
//! J_step,0, at the original gains (model.md's set, the same filter
//! setting): `cost` and `optimize` both use it.
CostSettings normalised_at_original(CostSettings cs, bool noise_filter);

//! A subcommand: its CLI11 app and what runs it (returns the exit code).
struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};

Subcommand add_simulate(CLI::App& parent);
Subcommand add_config(CLI::App& parent);
Subcommand add_summary(CLI::App& parent);
Subcommand add_bode(CLI::App& parent);
Subcommand add_optimize(CLI::App& parent);
Subcommand add_pareto(CLI::App& parent);
Subcommand add_surface(CLI::App& parent);
Subcommand add_calibrate(CLI::App& parent);
Subcommand add_step(CLI::App& parent);
Subcommand add_cost(CLI::App& parent);
Subcommand add_reproduce(CLI::App& parent);
Subcommand add_recording(CLI::App& parent);
Subcommand add_aircraft(CLI::App& parent);
Subcommand add_turbulence(CLI::App& parent);
Subcommand add_montecarlo(CLI::App& parent);

}  // namespace als::study
