// als-study bode: closed- and open-loop frequency response, margins and
// poles, two ways: the linearised loop (exact) and sinusoid sweeps of the
// simulation (the paper's); of the pitch axis (altitude per pitch command)
// or, with --axis lateral, of the lateral one (lateral deviation per bank
// command).

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>

#include "als/analysis/linear_loop.hpp"
#include "als/io/text_file.hpp"
#include "study.hpp"

namespace als::study {
namespace {

// Bode analysis, two ways: the linearised loop (exact) and sinusoid sweeps of
// the simulation (the paper's), on the same grid; figures from each.
nlohmann::json bode(const LoopConfig& c, std::size_t sweep_points, const std::string& csv_path,
                    const std::string& method, LoopAxis axis) {
  const auto& p = c.params;
  const auto exact = loop_figures(p, 4000, axis);
  nlohmann::json out;
  out["axis"] = axis == LoopAxis::kPitch ? "pitch" : "lateral";
  out["noise_filter"] = axis == LoopAxis::kPitch && p.ground.noise_filter_enabled;
  out["exact"] = figures_json(exact);
  const auto T = linearize(p, LoopCut::kClosed, axis);
  for (const auto& z : T.poles()) out["poles"].push_back({{"re", z.real()}, {"im", z.imag()}, {"abs", std::abs(z)}});
  if (!exact.stable || method == "exact") return out;  // an unstable loop has no figures, swept or not
  const auto L = linearize(p, LoopCut::kOpen, axis);
  const auto w = log_grid(0.02, 20.0, sweep_points);
  // The sweeps settle 120 s, as the paper's did; the lateral loop's slowest
  // pole (its position mode, often slower) ten of its time constants.
  double settle_s = 120.0;
  if (axis == LoopAxis::kLateral)
    settle_s = std::max(settle_s, -10.0 * p.ground.dt_s / std::log(std::max(T.spectral_radius(), 1e-300)));
  std::vector<std::complex<double>> te, le, ts, ls;
  for (double x : w) {
    te.push_back(T.response(x));
    le.push_back(L.response(x));
    ts.push_back(sweep_response(p, LoopCut::kClosed, x, settle_s, 10, axis));
    ls.push_back(sweep_response(p, LoopCut::kOpen, x, settle_s, 10, axis));
  }
  const auto bte = to_bode(w, te, 180.0), ble = to_bode(w, le, 0.0);
  const auto bts = to_bode(w, ts, 180.0), bls = to_bode(w, ls, 0.0);
  // The sweeps measure the response, not the poles: their section carries
  // no stability of its own (the exact section's holds, or no sweep is run).
  out["sweep"] = figures_json(figures_from(bts, bls));
  out["sweep"].erase("stable");
  out["sweep"].erase("spectral_radius");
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
    io::write_text_file(csv_path, text);
  }
  return out;
}

void print_bode(const nlohmann::json& b) {
  std::printf("als closed loop, %s axis, frequency response%s\n", b["axis"].get<std::string>().c_str(),
              b["noise_filter"].get<bool>() ? " with the noise filter" : "");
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

}  // namespace

Subcommand add_bode(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::size_t points{400};
    std::string csv, method{"both"}, axis{"pitch"};
    std::optional<std::string> json;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("bode", "closed- and open-loop frequency response, margins, poles (two ways)");
  o->common.add_to(*app, true);
  app->add_option("--points", o->points, "frequencies swept (log-spaced 0.02..20 rad/s)")->check(CLI::Range(10, 2000));
  app->add_option("--csv", o->csv, "write |T|, ∠T, |L|, ∠L (exact and swept) per frequency; - for standard output");
  app->add_option("--method", o->method, "both (default), exact (linearised loop only) or sweep")
      ->check(CLI::IsMember({"both", "exact", "sweep"}));
  app->add_option("--axis", o->axis, "pitch (altitude per pitch command) or lateral (deviation per bank command)")
      ->check(CLI::IsMember({"pitch", "lateral"}))
      ->capture_default_str();
  add_json_option(*app, o->json, "figures and poles");
  return {app, [o] {
            const auto axis = o->axis == "pitch" ? LoopAxis::kPitch : LoopAxis::kLateral;
            const auto b = bode(o->common.load(), o->points, o->csv, o->method, axis);
            const auto json = json_target(o->json);
            if (json != "-" && o->csv != "-") print_bode(b);
            if (json) io::write_text_file(*json, b.dump(2) + "\n");
            return b["exact"]["stable"].get<bool>() ? 0 : 3;
          }};
}

}  // namespace als::study
