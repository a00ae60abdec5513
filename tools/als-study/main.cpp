// als-study: the offline study of the paper's loop.
//
//   als-study simulate --scenario step --csv out.csv
//   als-study config --json
//   als-study summary
//
// Every subcommand takes --config FILE and --set section.key=value; the
// effective set is what `als-study config --json` prints.

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <unistd.h>
#include <iostream>
#include <optional>
#include <thread>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "als/analysis/costs.hpp"
#include "als/analysis/calibration.hpp"
#include "als/analysis/constrained_optimum.hpp"
#include "als/analysis/frequency_response.hpp"
#include "als/analysis/steepest_descent.hpp"
#include "als/analysis/surface.hpp"
#include "als/analysis/step_metrics.hpp"
#include "als/config/config.hpp"
#include "als/io/csv_writer.hpp"
#include "als/io/text_file.hpp"
#include "als/loop/closed_loop.hpp"

namespace {

using als::DisturbanceOverride;

// Progress lines for long work go to a terminal only: piped or redirected,
// the tool stays quiet on stderr.
bool progress_wanted() { return isatty(fileno(stderr)) != 0; }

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

  als::LoopConfig load() const {
    std::vector<std::string> all = overrides;
    if (duration_s) all.push_back("scenario.duration_s=" + std::to_string(*duration_s));
    if (seed) all.push_back("scenario.seed=" + std::to_string(*seed));
    if (noise_filter) all.push_back("noise_filter.enabled=true");
    return als::load_loop_config(config_path, all);
  }
};

std::uint64_t sample_count(const als::LoopConfig& c) {
  return static_cast<std::uint64_t>(std::llround(c.scenario.duration_s / c.loop.ground.dt_s)) + 1;
}

DisturbanceOverride::Mode parse_mode(const std::string& s) {
  if (s == "on") return DisturbanceOverride::Mode::kOn;
  if (s == "off") return DisturbanceOverride::Mode::kOff;
  return DisturbanceOverride::Mode::kScenario;
}

// Runs a scenario and keeps the altitude trace.
std::vector<double> altitude_trace(const als::LoopConfig& c, als::Scenario scenario, bool noise_filter) {
  auto base = c.loop;
  base.ground.noise_filter_enabled = noise_filter;
  als::ClosedLoop loop(als::make_scenario(scenario, base, c.scenario));
  std::vector<double> z;
  z.reserve(sample_count(c));
  loop.run(sample_count(c), [&](const als::ClosedLoop::Sample& s) { z.push_back(s.altitude_m); });
  return z;
}

nlohmann::json summarize(const als::LoopConfig& c) {
  nlohmann::json out;
  out["duration_s"] = c.scenario.duration_s;
  out["seed"] = c.scenario.seed;
  for (bool nrf : {false, true}) {
    const auto step = altitude_trace(c, als::Scenario::kStep, nrf);
    const auto turb = altitude_trace(c, als::Scenario::kTurbulence, nrf);
    const double dt = c.loop.ground.dt_s;
    const auto m = als::step_metrics(step, dt, c.scenario.step_height_m);
    nlohmann::json j;
    j["step"] = {{"overshoot_pct", m.overshoot_pct},   {"rise_10_90_s", m.rise_10_90_s},
                 {"rise_0_100_s", m.rise_0_100_s},     {"time_to_peak_s", m.time_to_peak_s},
                 {"settling_5pct_s", m.settling_s},    {"steady_state_error_m", m.steady_state_error},
                 {"cost_eq13_m2s", als::integral_square_error(step, dt, c.scenario.step_height_m)}};
    j["turbulence"] = {{"cost_eq12_m2s", als::integral_square_error(turb, dt, 0.0)}};
    out[nrf ? "noise_filter" : "regular"] = j;
  }
  out["turbulence_cost_ratio_filter_over_regular"] =
      out["noise_filter"]["turbulence"]["cost_eq12_m2s"].get<double>() /
      out["regular"]["turbulence"]["cost_eq12_m2s"].get<double>();
  return out;
}

// One row of a two-column figure table: the same key of two JSON groups.
void print_row(const char* label, int label_width, const nlohmann::json& left, const nlohmann::json& right,
               const char* group, const char* key, const char* fmt, int width) {
  char a[32], b[32];
  std::snprintf(a, sizeof a, fmt, left[group][key].get<double>());
  std::snprintf(b, sizeof b, fmt, right[group][key].get<double>());
  std::printf("%-*s %*s %*s\n", label_width, label, width, a, width + 2, b);
}

nlohmann::json figures_json(const als::LoopFigures& f) {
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

// Bode analysis, two ways: the linearised loop (exact) and sinusoid sweeps of
// the simulation (the paper's), on the same grid; figures from each.
nlohmann::json bode(const als::LoopConfig& c, std::size_t sweep_points, const std::string& csv_path,
                    const std::string& method) {
  const auto& p = c.loop;
  const auto exact = als::loop_figures(p);
  nlohmann::json out;
  out["noise_filter"] = p.ground.noise_filter_enabled;
  out["exact"] = figures_json(exact);
  const auto T = als::linearize(p, als::LoopCut::kClosed);
  for (const auto& z : T.poles()) out["poles"].push_back({{"re", z.real()}, {"im", z.imag()}, {"abs", std::abs(z)}});
  if (!exact.stable || method == "exact") return out;  // an unstable loop has no figures, swept or not
  const auto L = als::linearize(p, als::LoopCut::kOpen);
  const auto w = als::log_grid(0.02, 20.0, sweep_points);
  std::vector<std::complex<double>> te, le, ts, ls;
  for (double x : w) {
    te.push_back(T.response(x));
    le.push_back(L.response(x));
    ts.push_back(als::sweep_response(p, als::LoopCut::kClosed, x));
    ls.push_back(als::sweep_response(p, als::LoopCut::kOpen, x));
  }
  const auto bte = als::to_bode(w, te, 180.0), ble = als::to_bode(w, le, 0.0);
  const auto bts = als::to_bode(w, ts, 180.0), bls = als::to_bode(w, ls, 0.0);
  out["sweep"] = figures_json(als::figures_from(bts, bls));
  double worst = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) worst = std::max(worst, std::abs(ts[i] - te[i]) / std::abs(te[i]));
  out["sweep_vs_exact_worst_relative_difference"] = worst;
  if (!csv_path.empty()) {
    std::string text =
        "omega_rad_s,T_mag_db,T_phase_deg,L_mag_db,L_phase_deg,T_sweep_mag_db,T_sweep_phase_deg,L_sweep_mag_db,"
        "L_sweep_phase_deg\n";
    char line[512];
    for (std::size_t i = 0; i < w.size(); ++i) {
      std::snprintf(line, sizeof line, "%.6g,%.6f,%.4f,%.6f,%.4f,%.6f,%.4f,%.6f,%.4f\n", w[i], bte.magnitude_db[i],
                    bte.phase_deg[i], ble.magnitude_db[i], ble.phase_deg[i], bts.magnitude_db[i], bts.phase_deg[i],
                    bls.magnitude_db[i], bls.phase_deg[i]);
      text += line;
    }
    als::io::write_text_file(csv_path, text);
  }
  return out;
}

void print_bode(const nlohmann::json& b) {
  std::printf("als closed loop, frequency response%s\n", b["noise_filter"].get<bool>() ? " with the noise filter" : "");
  const auto& e = b["exact"];
  if (!e["stable"].get<bool>()) {
    std::printf("UNSTABLE: largest |pole| %.6f >= 1; no margins reported\n", e["spectral_radius"].get<double>());
    return;
  }
  std::printf("stable: largest |pole| %.6f\n", e["spectral_radius"].get<double>());
  const bool swept = b.contains("sweep");
  std::printf("%-44s %12s %14s\n", "", "exact", swept ? "sweep" : "");
  auto row = [&](const char* label, const char* group, const char* key, const char* fmt) {
    if (swept) {
      print_row(label, 44, e, b["sweep"], group, key, fmt, 12);
      return;
    }
    char a[32];
    std::snprintf(a, sizeof a, fmt, e[group][key].get<double>());
    std::printf("%-44s %12s\n", label, a);
  };
  row("open-loop gain margin [dB]", "open_loop", "gain_margin_db", "%.2f");
  row("  at phase crossover [rad/s]", "open_loop", "phase_crossover_rad_s", "%.3f");
  row("open-loop phase margin [deg]", "open_loop", "phase_margin_deg", "%.1f");
  row("  at gain crossover [rad/s]", "open_loop", "gain_crossover_rad_s", "%.3f");
  row("closed-loop reading: gain margin [dB]", "closed_loop_reading", "gain_margin_db", "%.2f");
  row("closed-loop reading: phase margin [deg]", "closed_loop_reading", "phase_margin_deg", "%.1f");
  row("closed-loop peak [dB]", "closed_loop_reading", "peak_db", "%.2f");
  row("  at [rad/s]", "closed_loop_reading", "peak_rad_s", "%.3f");
  row("bandwidth (-3 dB) [rad/s]", "closed_loop_reading", "bandwidth_rad_s", "%.3f");
  if (swept)
    std::printf("sweeps vs exact response: worst relative difference %.2g\n",
                b["sweep_vs_exact_worst_relative_difference"].get<double>());
}

// The paper's optimisation (Tables 3–5): steepest descent of a cost over the
// chosen gains, from the configured loop.
nlohmann::json optimize(const als::LoopConfig& c, const std::string& cost_name, const std::vector<std::string>& vars,
                        double weight, double horizon_s, int max_iterations, const std::string& method,
                        const als::ConstraintSettings& constraints) {
  const auto& start = c.loop;
  als::CostSettings cs;
  cs.horizon_s = horizon_s;
  cs.seed = c.scenario.seed;
  cs.weight = weight;
  cs.validate();
  if (cost_name == "combined") {
    cs.turbulence_norm = als::turbulence_cost(start, cs);
    cs.step_norm = als::step_cost(start, cs);
  }
  const auto kind = als::parse_cost_kind(cost_name);
  const als::CostFunction cost = [&](const als::ClosedLoop::Params& p) { return als::cost_of(kind, p, cs); };
  als::DescentSettings ds;
  ds.variables.clear();
  for (const auto& v : vars) ds.variables.push_back(als::parse_gain(v));
  ds.max_iterations = max_iterations;
  if (method == "nlopt" || method == "constrained") {
    auto cons = constraints;
    cons.variables = ds.variables;
    cons.max_evaluations = max_iterations;
    const auto r = als::constrained_optimum(start, cost, cons);
    const double j0 = cost(start);
    nlohmann::json out = {{"method", "nlopt LN_COBYLA"}, {"cost", cost_name}, {"weight", weight},
                          {"horizon_s", horizon_s}, {"noise_filter", start.ground.noise_filter_enabled},
                          {"initial_cost", j0}, {"final_cost", r.cost}, {"ratio", r.cost / j0},
                          {"evaluations", r.evaluations}, {"stop_reason", r.status}, {"feasible", r.feasible},
                          {"overshoot_pct", r.overshoot_pct},
                          {"constraints", {{"min_gain_margin_db", cons.min_gain_margin_db},
                                           {"min_phase_margin_deg", cons.min_phase_margin_deg},
                                           {"max_overshoot_pct", cons.max_overshoot_pct}}}};
    for (std::size_t i = 0; i < vars.size(); ++i) {
      out["start"][vars[i]] = als::gain_value(start, ds.variables[i]);
      out["optimum"][vars[i]] = r.values[i];
    }
    out["optimum_margins"] = figures_json(r.figures);
    return out;
  }
  // The gradient's probes kBatchLanes loops per step (batch_costs).
  const auto r = als::steepest_descent(start, als::batched(kind, cs), ds,
                                       [&](int it, double j, const std::vector<double>& x) {
    if (!progress_wanted()) return;
    std::fprintf(stderr, "als-study optimize: iteration %d, J = %.6g,", it, j);
    for (std::size_t i = 0; i < x.size(); ++i) std::fprintf(stderr, " %s = %.4g", vars[i].c_str(), x[i]);
    std::fprintf(stderr, "\n");
  });
  nlohmann::json out = {{"method", "steepest descent"}, {"cost", cost_name}, {"weight", weight}, {"horizon_s", horizon_s},
                        {"noise_filter", start.ground.noise_filter_enabled}, {"initial_cost", r.initial_cost},
                        {"final_cost", r.cost}, {"ratio", r.cost / r.initial_cost}, {"iterations", r.iterations},
                        {"evaluations", r.evaluations}, {"stop_reason", r.stop_reason},
                        {"rule", {{"initial_step", ds.initial_step}, {"min_step", ds.min_step},
                                  {"gradient_step", ds.gradient_step}, {"rel_tolerance", ds.rel_tolerance},
                                  {"max_iterations", ds.max_iterations}}}};
  for (std::size_t i = 0; i < vars.size(); ++i) {
    out["start"][vars[i]] = als::gain_value(start, ds.variables[i]);
    out["optimum"][vars[i]] = r.values[i];
  }
  const auto f = als::loop_figures(r.params);
  out["optimum_stable"] = f.stable;
  out["optimum_margins"] = figures_json(f);
  return out;
}

// "ki:0:15:31" → Axis{KI, 0, 15, 31 points}.
als::Axis parse_axis(const std::string& spec) {
  std::vector<std::string> f;
  std::size_t start = 0;
  for (std::size_t pos; (pos = spec.find(':', start)) != std::string::npos; start = pos + 1)
    f.push_back(spec.substr(start, pos - start));
  f.push_back(spec.substr(start));
  if (f.size() != 4)
    throw std::invalid_argument("axis '" + spec + "': expected NAME:LO:HI:POINTS, e.g. ki:0:15:31");
  try {
    const double lo = std::stod(f[1]), hi = std::stod(f[2]);
    const auto n = static_cast<std::size_t>(std::stoul(f[3]));
    if (!(hi > lo) || n < 2 || n > 1000) throw std::invalid_argument("range");
    return als::Axis{als::parse_gain(f[0]), lo, hi, n};
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("unknown parameter", 0) == 0) throw;
    throw std::invalid_argument("axis '" + spec + "': LO < HI numbers and 2..1000 POINTS expected");
  }
}

// Step metrics of one loop, keys with units (issue 3).
nlohmann::json step_json(const als::LoopConfig& c, double duration_s) {
  auto sp = c.scenario;
  sp.duration_s = duration_s;
  als::ClosedLoop loop(als::make_scenario(als::Scenario::kStep, c.loop, sp));
  std::vector<double> z;
  loop.run(static_cast<std::uint64_t>(std::llround(duration_s / c.loop.ground.dt_s)) + 1,
           [&](const als::ClosedLoop::Sample& x) { z.push_back(x.altitude_m); });
  const auto m = als::step_metrics(z, c.loop.ground.dt_s, sp.step_height_m);
  return {{"noise_filter", c.loop.ground.noise_filter_enabled},
          {"step_height_m", sp.step_height_m},
          {"duration_s", duration_s},
          {"overshoot_pct", m.overshoot_pct},
          {"peak_m", m.peak},
          {"time_to_peak_s", m.time_to_peak_s},
          {"rise_time_10_90_s", m.rise_10_90_s},
          {"rise_time_0_100_s", m.rise_0_100_s},
          {"settling_time_s", m.settling_s},
          {"steady_state_error_m", m.steady_state_error},
          {"cost_eq13_m2s", als::integral_square_error(z, c.loop.ground.dt_s, sp.step_height_m)}};
}

void print_summary(const nlohmann::json& s) {
  std::printf("als closed loop, offline (model.md defaults), %.0f s, seed %llu\n",
              s["duration_s"].get<double>(), static_cast<unsigned long long>(s["seed"].get<std::uint64_t>()));
  std::printf("%-34s %12s %14s\n", "", "regular", "noise filter");
  auto row = [&](const char* label, const char* group, const char* key, const char* fmt) {
    print_row(label, 34, s["regular"], s["noise_filter"], group, key, fmt, 12);
  };
  row("step overshoot [%]", "step", "overshoot_pct", "%.1f");
  row("step rise 10-90 % [s]", "step", "rise_10_90_s", "%.2f");
  row("step rise 0-100 % [s]", "step", "rise_0_100_s", "%.2f");
  row("step time to peak [s]", "step", "time_to_peak_s", "%.2f");
  row("step settling +-5 % [s]", "step", "settling_5pct_s", "%.2f");
  row("step cost, eq 13 [m^2 s]", "step", "cost_eq13_m2s", "%.3f");
  row("turbulence cost, eq 12 [m^2 s]", "turbulence", "cost_eq12_m2s", "%.3f");
  std::printf("turbulence cost ratio, filter / regular: %.3f (paper: about 2)\n",
              s["turbulence_cost_ratio_filter_over_regular"].get<double>());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"als-study: offline study of the Roemer (1990) automatic landing system loop"};
  app.require_subcommand(1);

  auto* simulate = app.add_subcommand("simulate", "run one scenario and write every sample as CSV");
  CommonOptions sim_opts;
  sim_opts.add_to(*simulate, true);
  std::string scenario_name;
  std::string csv_path;
  std::string turbulence_mode = "scenario";
  std::string noise_mode = "scenario";
  simulate->add_option("--scenario", scenario_name, "step, turbulence, sine, ramp, open-loop-step or glide")->required();
  simulate->add_option("--csv", csv_path, "output CSV file, or - for standard output")->required();
  simulate->add_option("--turbulence", turbulence_mode, "turbulence: scenario (default), on or off")
      ->check(CLI::IsMember({"scenario", "on", "off"}));
  simulate->add_option("--radar-noise", noise_mode, "radar noise: scenario (default), on or off")
      ->check(CLI::IsMember({"scenario", "on", "off"}));

  auto* config = app.add_subcommand("config", "print the effective parameter set");
  CommonOptions cfg_opts;
  cfg_opts.add_to(*config, false);
  bool as_json = false;
  bool as_toml = false;
  config->add_flag("--json", as_json, "as JSON: {section: {key: {value, unit, description}}}");
  config->add_flag("--toml", as_toml, "as a commented TOML file to start a config from");

  auto* summary = app.add_subcommand("summary", "step and turbulence figures with and without the noise filter");
  CommonOptions sum_opts;
  sum_opts.add_to(*summary, true);
  std::string summary_json;
  summary->add_option("--json", summary_json, "also write the figures as JSON to this file");

  auto* bode_cmd = app.add_subcommand("bode", "closed- and open-loop frequency response, margins, poles (two ways)");
  CommonOptions bode_opts;
  bode_opts.add_to(*bode_cmd, true);
  std::size_t sweep_points = 400;
  std::string bode_csv, bode_json;
  bode_cmd->add_option("--points", sweep_points, "frequencies swept (log-spaced 0.02..20 rad/s)")
      ->check(CLI::Range(10, 2000));
  bode_cmd->add_option("--csv", bode_csv, "write |T|, ∠T, |L|, ∠L (exact and swept) per frequency");
  std::string bode_method = "both";
  bode_cmd->add_option("--method", bode_method, "both (default), exact (linearised loop only) or sweep")
      ->check(CLI::IsMember({"both", "exact", "sweep"}));
  bode_cmd->add_option("--json", bode_json, "write figures and poles as JSON");

  auto* opt_cmd = app.add_subcommand("optimize", "steepest descent of a cost over chosen gains (Tables 3-5)");
  CommonOptions opt_opts;
  opt_opts.add_to(*opt_cmd, false);
  std::string opt_cost = "turbulence", opt_json;
  std::vector<std::string> opt_vars{"kd", "ki"};
  double opt_weight = 0.5, opt_horizon = 60.0;
  int opt_iterations = 100;
  bool opt_nrf = false;
  opt_cmd->add_option("--cost", opt_cost, "turbulence (eq 12), step (eq 13) or combined")
      ->check(CLI::IsMember({"turbulence", "step", "combined"}));
  opt_cmd->add_option("--vars", opt_vars, "gains to vary: k0 kp ki kd kdd alpha beta gamma omega_c")->delimiter(',');
  opt_cmd->add_option("--weight", opt_weight, "w of the combined cost")->check(CLI::Range(0.0, 1.0));
  opt_cmd->add_option("--horizon", opt_horizon, "T of eqs 12-13 [s]");
  opt_cmd->add_option("--max-iterations", opt_iterations, "stop after this many steps")->check(CLI::Range(1, 100000));
  opt_cmd->add_flag("--noise-filter", opt_nrf, "with the noise-rejection filter");
  std::vector<double> opt_start;
  opt_cmd->add_option("--start", opt_start, "start values of --vars, in their units (e.g. 1,15 for kd,ki)")
      ->delimiter(',');
  opt_cmd->add_option("--json", opt_json, "write the result as JSON");
  std::string opt_method = "descent";
  als::ConstraintSettings constraints;
  opt_cmd->add_option("--method", opt_method,
                      "descent (the paper's steepest descent) or constrained (NLopt COBYLA; also: nlopt)")
      ->check(CLI::IsMember({"descent", "constrained", "nlopt"}));
  opt_cmd->add_option("--min-gm", constraints.min_gain_margin_db, "nlopt: minimum open-loop gain margin [dB]");
  opt_cmd->add_option("--min-pm", constraints.min_phase_margin_deg, "nlopt: minimum open-loop phase margin [deg]");
  opt_cmd->add_option("--max-overshoot", constraints.max_overshoot_pct, "nlopt: maximum step overshoot [%]");

  auto* pareto_cmd = app.add_subcommand("pareto", "Pareto front of J_turb against J_step as w runs from 0 to 1");
  CommonOptions par_opts;
  par_opts.add_to(*pareto_cmd, false);
  int par_points = 11;
  bool par_nrf = false;
  std::string par_csv;
  std::vector<std::string> par_vars{"kd", "ki"};
  pareto_cmd->add_option("--points", par_points, "weights from 0 to 1")->check(CLI::Range(2, 101));
  pareto_cmd->add_option("--vars", par_vars, "gains to vary")->delimiter(',');
  pareto_cmd->add_flag("--noise-filter", par_nrf, "with the noise-rejection filter");
  pareto_cmd->add_option("--min-gm", constraints.min_gain_margin_db, "minimum open-loop gain margin [dB]");
  pareto_cmd->add_option("--min-pm", constraints.min_phase_margin_deg, "minimum open-loop phase margin [deg]");
  pareto_cmd->add_option("--max-overshoot", constraints.max_overshoot_pct, "maximum step overshoot [%]");
  pareto_cmd->add_option("--csv", par_csv, "write weight, J_turb, J_step and the gains per point");

  auto* surf_cmd = app.add_subcommand("surface", "a cost over a 2-D grid of two gains (Figures 12-13)");
  CommonOptions surf_opts;
  surf_opts.add_to(*surf_cmd, false);
  std::string surf_x = "ki:0:15:31", surf_y = "kd:0:15:31", surf_cost = "turbulence", surf_csv;
  unsigned surf_threads = std::max(1U, std::thread::hardware_concurrency());
  bool surf_nrf = false;
  double surf_horizon = 60.0;
  surf_cmd->add_option("--x", surf_x, "NAME:LO:HI:POINTS (default ki:0:15:31, Figure 12)");
  surf_cmd->add_option("--y", surf_y, "NAME:LO:HI:POINTS (default kd:0:15:31; Figure 13: alpha:0.1:1.5:29, beta:0.01:0.15:29)");
  surf_cmd->add_option("--cost", surf_cost, "turbulence (eq 12) or step (eq 13)")
      ->check(CLI::IsMember({"turbulence", "step"}));
  surf_cmd->add_option("--horizon", surf_horizon, "T of eqs 12-13 [s]");
  surf_cmd->add_option("--threads", surf_threads, "worker threads (default: every core)")->check(CLI::Range(1, 256));
  surf_cmd->add_flag("--noise-filter", surf_nrf, "with the noise-rejection filter");
  surf_cmd->add_option("--csv", surf_csv, "write x, y, valid, stable, cost per point")->required();
  std::vector<std::string> surf_vars, surf_ranges;
  std::size_t surf_grid = 0;
  std::string surf_png;
  surf_cmd->add_option("--vars", surf_vars, "the two gains, e.g. ki,kd (with --ranges and --grid)")->delimiter(',');
  surf_cmd->add_option("--ranges", surf_ranges, "their ranges, e.g. 0:15,0:15")->delimiter(',');
  surf_cmd->add_option("--grid", surf_grid, "points per axis")->check(CLI::Range(2, 1000));
  surf_cmd->add_option("--png", surf_png, "also draw the surface as a heat map (gnuplot), unstable points marked");

  auto* cal_cmd = app.add_subcommand("calibrate", "fit chosen gains to target figures (e.g. Table 1)");
  CommonOptions cal_opts;
  cal_opts.add_to(*cal_cmd, false);
  std::vector<std::string> cal_vars{"k0", "kp", "omega_c", "alpha"}, cal_targets;
  bool cal_nrf = false;
  int cal_evals = 400;
  std::string cal_json;
  cal_cmd->add_option("--vars", cal_vars, "gains to fit")->delimiter(',');
  cal_cmd->add_option("--target", cal_targets, "FIGURE=VALUE (repeatable), e.g. cl_gain_margin_db=4.2")
      ->required()
      ->allow_extra_args(false);
  cal_cmd->add_option("--max-evaluations", cal_evals, "stop after this many evaluations")->check(CLI::Range(1, 100000));
  cal_cmd->add_flag("--noise-filter", cal_nrf, "with the noise-rejection filter");
  cal_cmd->add_option("--json", cal_json, "write the fitted set and residuals as JSON");

  auto* step_cmd = app.add_subcommand("step", "step-response figures (Table 2) as JSON");
  CommonOptions step_opts;
  step_opts.add_to(*step_cmd, false);
  bool step_nrf = false, step_as_json = false;
  double step_duration = 60.0;
  step_cmd->add_flag("--noise-filter", step_nrf, "with the noise-rejection filter");
  step_cmd->add_option("--duration", step_duration, "record length [s]")->check(CLI::Range(1.0, 1e5));
  step_cmd->add_flag("--json", step_as_json, "JSON (the default output is JSON too; the flag is accepted for symmetry)");

  auto* cost_cmd = app.add_subcommand("cost", "one cost of the configured loop: eq 12, eq 13 or the combined cost");
  CommonOptions cost_opts;
  cost_opts.add_to(*cost_cmd, false);
  std::string cost_name = "turbulence";
  double cost_weight = 0.5, cost_horizon = 60.0;
  bool cost_nrf = false, cost_as_json = false;
  cost_cmd->add_option("--cost", cost_name, "turbulence, step or combined")
      ->check(CLI::IsMember({"turbulence", "step", "combined"}));
  cost_cmd->add_option("--weight", cost_weight, "w of the combined cost (normalised at the configured gains)")
      ->check(CLI::Range(0.0, 1.0));
  cost_cmd->add_option("--horizon", cost_horizon, "T of eqs 12-13 [s]");
  cost_cmd->add_flag("--noise-filter", cost_nrf, "with the noise-rejection filter");
  cost_cmd->add_flag("--json", cost_as_json, "JSON (the default output is JSON too)");

  auto* repro_cmd = app.add_subcommand("reproduce", "the paper reproduced: DIR/reproduction.md and every figure");
  std::string repro_out = "out/reproduction";
  repro_cmd->add_option("--out", repro_out, "output folder (created)");

  CLI11_PARSE(app, argc, argv);

  try {
    if (repro_cmd->parsed()) {
      // The driver (tools/reproduce/reproduce.py) calls this same binary for
      // every number and gnuplot for every figure.
      std::string script = ALS_REPRODUCE_SOURCE;
      if (access(script.c_str(), R_OK) != 0) script = ALS_REPRODUCE_INSTALLED;
      if (access(script.c_str(), R_OK) != 0)
        throw std::runtime_error("reproduction driver not found (" + std::string(ALS_REPRODUCE_SOURCE) + ", " +
                                 ALS_REPRODUCE_INSTALLED + ")");
      char self[4096];
      const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
      if (n <= 0) throw std::runtime_error("cannot find this program's own path (/proc/self/exe)");
      self[n] = '\0';
      const std::string cmd = "python3 '" + script + "' --study '" + std::string(self) + "' --out '" + repro_out + "'";
      const int rc = std::system(cmd.c_str());
      if (rc != 0) throw std::runtime_error("reproduction failed (" + cmd + ")");
      std::printf("reproduction: %s/reproduction.md\n", repro_out.c_str());
    } else if (simulate->parsed()) {
      const auto scenario = als::parse_scenario(scenario_name);
      const auto c = sim_opts.load();
      const DisturbanceOverride dist{parse_mode(turbulence_mode), parse_mode(noise_mode)};
      als::ClosedLoop loop(als::make_scenario(scenario, c.loop, c.scenario, dist));
      als::io::CsvWriter csv(csv_path);
      loop.run(sample_count(c), [&](const als::ClosedLoop::Sample& s) { csv.write(s); });
      csv.close();
      if (csv_path != "-")
        std::fprintf(stderr, "als-study: %s, %llu samples -> %s\n", scenario_name.c_str(),
                     static_cast<unsigned long long>(sample_count(c)), csv_path.c_str());
    } else if (config->parsed()) {
      const auto c = cfg_opts.load();
      if (as_toml) std::cout << als::loop_parameter_table().to_toml(c);
      else std::cout << als::loop_parameter_table().to_json(c).dump(2) << "\n";
    } else if (bode_cmd->parsed()) {
      const auto c = bode_opts.load();
      const auto b = bode(c, sweep_points, bode_csv, bode_method);
      print_bode(b);
      if (!bode_json.empty()) {
        als::io::write_text_file(bode_json, b.dump(2) + "\n");
      }
      if (!b["exact"]["stable"].get<bool>()) return 3;
    } else if (opt_cmd->parsed()) {
      if (opt_nrf) opt_opts.overrides.push_back("noise_filter.enabled=true");
      auto c = opt_opts.load();
      if (!opt_start.empty()) {
        if (opt_start.size() != opt_vars.size())
          throw std::invalid_argument("--start has " + std::to_string(opt_start.size()) + " values for " +
                                      std::to_string(opt_vars.size()) + " --vars");
        for (std::size_t i = 0; i < opt_vars.size(); ++i) als::gain_ref(c.loop, als::parse_gain(opt_vars[i])) = opt_start[i];
        c.loop.validate();
      }
      const auto r = optimize(c, opt_cost, opt_vars, opt_weight, opt_horizon, opt_iterations, opt_method, constraints);
      std::printf("%s\n", r.dump(2).c_str());
      if (!opt_json.empty()) {
        als::io::write_text_file(opt_json, r.dump(2) + "\n");
      }
    } else if (surf_cmd->parsed()) {
      if (surf_nrf) surf_opts.overrides.push_back("noise_filter.enabled=true");
      const auto c = surf_opts.load();
      if (!surf_vars.empty() || !surf_ranges.empty() || surf_grid != 0) {
        // The spelling: --vars ki,kd --ranges 0:15,0:15 --grid N.
        if (surf_vars.size() != 2 || surf_ranges.size() != 2 || surf_grid == 0)
          throw std::invalid_argument("--vars A,B --ranges LO:HI,LO:HI --grid N go together (two of each)");
        surf_x = surf_vars[0] + ":" + surf_ranges[0] + ":" + std::to_string(surf_grid);
        surf_y = surf_vars[1] + ":" + surf_ranges[1] + ":" + std::to_string(surf_grid);
      }
      const auto x = parse_axis(surf_x), y = parse_axis(surf_y);
      als::CostSettings cs;
      cs.horizon_s = surf_horizon;
      cs.seed = c.scenario.seed;
      cs.validate();
      // kBatchLanes grid points per loop step (ClosedLoopT<BatchScalar>).
      const auto kind = surf_cost == "step" ? als::CostKind::kStep : als::CostKind::kTurbulence;
      if (progress_wanted())
        std::fprintf(stderr, "als-study surface: %zu x %zu points on %u threads\n", x.points, y.points, surf_threads);
      std::size_t last_pct = 0;
      const auto pts = als::cost_surface(c.loop, kind, cs, x, y, surf_threads, [&](std::size_t done, std::size_t total) {
        const std::size_t pct = done * 100 / total;
        if (progress_wanted() && pct >= last_pct + 10) {
          std::fprintf(stderr, "als-study surface: %zu %% (%zu of %zu points)\n", pct, done, total);
          last_pct = pct;
        }
      });
      std::string text = std::string(als::to_string(x.gain)) + "," + std::string(als::to_string(y.gain)) +
                         ",valid,stable,cost_m2s\n";
      std::size_t unstable = 0, invalid = 0;
      const als::SurfacePoint* best = nullptr;
      char line[160];
      for (const auto& pt : pts) {
        // A refused or unstable point has no cost: an empty field, never a number.
        std::snprintf(line, sizeof line, "%.6g,%.6g,%d,%d,", pt.x, pt.y, pt.valid ? 1 : 0, pt.stable ? 1 : 0);
        text += line;
        if (pt.stable) {
          std::snprintf(line, sizeof line, "%.8g", pt.cost);
          text += line;
          if (!best || pt.cost < best->cost) best = &pt;
        }
        text += "\n";
        unstable += pt.valid && !pt.stable ? 1 : 0;
        invalid += pt.valid ? 0 : 1;
      }
      als::io::write_text_file(surf_csv, text);
      if (!surf_png.empty()) {
        // gnuplot, run as a program: stable points coloured by cost, the rest marked.
        const std::string xs(als::to_string(x.gain)), ys(als::to_string(y.gain));
        const std::string script =
            "set terminal pngcairo size 1000,700 noenhanced\nset output '" + surf_png + "'\n"
            "set title '" + surf_cost + " cost over " + xs + " x " + ys + " (x: unstable, +: refused)'\n"
            "set datafile separator ','\nset datafile missing ''\nset xlabel '" + xs + "'\nset ylabel '" + ys +
            "'\nset cblabel 'cost [m^2 s]'\nset logscale cb\n"
            "plot '" + surf_csv + "' skip 1 using 1:2:($4 == 1 ? $5 : 1/0) with points pt 5 ps 1.5 palette notitle, "
            "'' skip 1 using 1:($3 == 1 && $4 == 0 ? $2 : 1/0) with points pt 2 lc rgb 'red' title 'unstable', "
            "'' skip 1 using 1:($3 == 0 ? $2 : 1/0) with points pt 1 lc rgb 'black' title 'refused'\n";
        std::FILE* gp = popen("gnuplot", "w");
        if (!gp) throw std::runtime_error("cannot run gnuplot for --png (apt-get install gnuplot-nox)");
        std::fputs(script.c_str(), gp);
        if (pclose(gp) != 0) throw std::runtime_error("gnuplot failed to draw '" + surf_png + "'");
      }
      std::printf("surface: %zu points, %zu unstable, %zu refused by the blocks' ranges", pts.size(), unstable, invalid);
      if (best)
        std::printf("; lowest %s cost %.5g m^2 s at %s = %.4g, %s = %.4g", surf_cost.c_str(), best->cost,
                    std::string(als::to_string(x.gain)).c_str(), best->x, std::string(als::to_string(y.gain)).c_str(),
                    best->y);
      std::printf("\n");
    } else if (step_cmd->parsed()) {
      if (step_nrf) step_opts.overrides.push_back("noise_filter.enabled=true");
      std::printf("%s\n", step_json(step_opts.load(), step_duration).dump(2).c_str());
    } else if (cost_cmd->parsed()) {
      if (cost_nrf) cost_opts.overrides.push_back("noise_filter.enabled=true");
      const auto c = cost_opts.load();
      als::CostSettings cs;
      cs.horizon_s = cost_horizon;
      cs.seed = c.scenario.seed;
      cs.weight = cost_weight;
      cs.validate();
      const double jt = als::turbulence_cost(c.loop, cs), js = als::step_cost(c.loop, cs);
      nlohmann::json out = {{"cost", cost_name}, {"horizon_s", cost_horizon}, {"seed", cs.seed},
                            {"stable", als::is_stable(c.loop)}, {"turbulence_cost_m2s", jt}, {"step_cost_m2s", js}};
      if (cost_name == "combined") {
        // Normalised by the original gains (model.md's set, same filter setting): J_turb,0 and J_step,0.
        als::ClosedLoop::Params original;
        original.ground.noise_filter_enabled = c.loop.ground.noise_filter_enabled;
        cs.turbulence_norm = als::turbulence_cost(original, cs);
        cs.step_norm = als::step_cost(original, cs);
        out["weight"] = cost_weight;
        out["turbulence_norm_m2s"] = cs.turbulence_norm;
        out["step_norm_m2s"] = cs.step_norm;
        out["combined_cost"] = als::combined_cost(c.loop, cs);
      }
      out["value"] = cost_name == "turbulence" ? jt : cost_name == "step" ? js : out["combined_cost"].get<double>();
      std::printf("%s\n", out.dump(2).c_str());
    } else if (cal_cmd->parsed()) {
      if (cal_nrf) cal_opts.overrides.push_back("noise_filter.enabled=true");
      const auto c = cal_opts.load();
      std::vector<als::CalibrationTarget> targets;
      for (const auto& t : cal_targets) {
        const auto eq = t.find('=');
        if (eq == std::string::npos) throw std::invalid_argument("--target '" + t + "': expected FIGURE=VALUE");
        targets.push_back({t.substr(0, eq), std::stod(t.substr(eq + 1))});
      }
      std::vector<als::Gain> vars;
      for (const auto& v : cal_vars) vars.push_back(als::parse_gain(v));
      const auto r = als::calibrate(c.loop, vars, targets, cal_evals, [&](int evals, double best) {
        if (progress_wanted() && evals % 50 == 0)
          std::fprintf(stderr, "als-study calibrate: %d / %d evaluations, best objective %.3g\n", evals, cal_evals, best);
      });
      nlohmann::json out = {{"status", r.status}, {"evaluations", r.evaluations}, {"objective", r.objective}};
      std::printf("calibration: %s after %d evaluations, objective %.3g\n", r.status.c_str(), r.evaluations, r.objective);
      for (std::size_t i = 0; i < vars.size(); ++i) {
        out["fitted"][cal_vars[i]] = r.values[i];
        std::printf("  %-10s %.6g (start %.6g)\n", cal_vars[i].c_str(), r.values[i], als::gain_value(c.loop, vars[i]));
      }
      for (std::size_t k = 0; k < targets.size(); ++k) {
        out["targets"].push_back({{"figure", targets[k].figure}, {"target", targets[k].value},
                                  {"achieved", r.achieved[k]}, {"residual", r.residuals[k]}});
        std::printf("  %-22s target %9.4g  achieved %9.4g  residual %+9.3g\n", targets[k].figure.c_str(),
                    targets[k].value, r.achieved[k], r.residuals[k]);
      }
      if (!cal_json.empty()) als::io::write_text_file(cal_json, out.dump(2) + "\n");
    } else if (pareto_cmd->parsed()) {
      if (par_nrf) par_opts.overrides.push_back("noise_filter.enabled=true");
      const auto c = par_opts.load();
      als::CostSettings cs;
      cs.seed = c.scenario.seed;
      auto cons = constraints;
      cons.variables.clear();
      for (const auto& v : par_vars) cons.variables.push_back(als::parse_gain(v));
      const auto front = als::pareto_front(c.loop, cs, cons, par_points, [](int done, int total) {
        if (progress_wanted()) std::fprintf(stderr, "als-study pareto: %d / %d weights\n", done, total);
      });
      std::string text = "weight,turbulence_cost_m2s,step_cost_m2s,feasible,overshoot_pct";
      for (const auto& v : par_vars) text += "," + v;
      text += "\n";
      std::printf("%8s %14s %14s %9s %10s", "w", "J_turb [m2s]", "J_step [m2s]", "feasible", "overshoot");
      for (const auto& v : par_vars) std::printf(" %10s", v.c_str());
      std::printf("\n");
      for (const auto& pt : front) {
        char line[256];
        std::snprintf(line, sizeof line, "%.4f,%.6g,%.6g,%d,%.3f", pt.weight, pt.turbulence_cost, pt.step_cost,
                      pt.result.feasible ? 1 : 0, pt.result.overshoot_pct);
        text += line;
        std::printf("%8.3f %14.5g %14.5g %9s %9.1f%%", pt.weight, pt.turbulence_cost, pt.step_cost,
                    pt.result.feasible ? "yes" : "no", pt.result.overshoot_pct);
        for (double v : pt.result.values) {
          std::snprintf(line, sizeof line, ",%.6g", v);
          text += line;
          std::printf(" %10.4g", v);
        }
        text += "\n";
        std::printf("\n");
      }
      if (!par_csv.empty()) als::io::write_text_file(par_csv, text);
    } else if (summary->parsed()) {
      const auto c = sum_opts.load();
      const auto s = summarize(c);
      print_summary(s);
      if (!summary_json.empty()) {
        als::io::write_text_file(summary_json, s.dump(2) + "\n");
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "als-study: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
