// als-study montecarlo: a certification campaign of approaches. N runs with
// dispersed aircraft (G, τ1, τ2; an airframe's weight and c.g.), lock-on
// offsets, winds (a headwind, or a speed and a direction), deck phases and
// turbulence and radar-noise seeds, flown eight per loop step on every core;
// the touchdowns against the certification limits, the wave-offs by reason,
// every run as CSV, the summary as JSON, histograms and a scatter as PNG and
// SVG (gnuplot).

#include "als/analysis/montecarlo.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>
#include <thread>

#include "als/config/approach_config.hpp"
#include "als/io/approach_csv.hpp"
#include "als/io/text_file.hpp"
#include "study.hpp"

namespace als::study {

namespace {


nlohmann::json dispersion_json(const Dispersion& d) {
  return {{"count", d.count}, {"mean", d.mean}, {"sigma", d.sigma}, {"low_2sigma", d.low_2sigma},
          {"high_2sigma", d.high_2sigma}, {"min", d.min}, {"max", d.max}};
}

nlohmann::json exceedance_json(const Exceedance& e) {
  return {{"count", e.count},
          {"empirical", e.empirical},
          {"clopper_pearson_95", {{"low", e.interval.low}, {"high", e.interval.high}}},
          {"fitted", e.fitted},
          {"within", e.within},
          {"demonstrated", e.demonstrated}};
}

// The runs' CSV as they end: to a ".part" file renamed when the campaign is
// done (a campaign stopped half-way leaves no file that looks whole), or to
// standard output.
class CsvStream {
 public:
  explicit CsvStream(std::string path) : path_(std::move(path)) {
    if (path_.empty()) return;
    file_ = path_ == "-" ? stdout : std::fopen((path_ + ".part").c_str(), "w");
    if (!file_) throw std::runtime_error("cannot write " + path_ + ".part: " + std::strerror(errno));
    write(io::approach_runs_csv_header());
  }
  ~CsvStream() {
    if (file_ && file_ != stdout) std::fclose(file_);
  }
  CsvStream(const CsvStream&) = delete;
  CsvStream& operator=(const CsvStream&) = delete;
  bool open() const noexcept { return file_ != nullptr; }
  void write(const std::string& line) {
    if (std::fputs(line.c_str(), file_) < 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }
  void finish() {
    if (!file_) return;
    if (file_ == stdout) {
      std::fflush(stdout);
      return;
    }
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || std::rename((path_ + ".part").c_str(), path_.c_str()) != 0)
      throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }

 private:
  std::string path_;
  std::FILE* file_{nullptr};
};

void plot(const std::string& dir, const std::string& csv, const CampaignSummary& s, const CampaignParams& c,
          const std::string& profile, bool lateral) {
  const std::string where = profile == "carrier" ? "past the ramp" : "past the threshold";
  for (const char* term : {"png", "svg"}) {
    const std::string ext = term;
    const std::string setup = ext == "png" ? "set terminal pngcairo size 900,600 noenhanced\n"
                                           : "set terminal svg size 900,600 noenhanced\n";
    const auto bin = [](const Dispersion& d) { return d.sigma > 0.0 ? d.sigma / 5.0 : 1.0; };
    // The lateral plots span the limit (and every touchdown beyond it).
    const double lateral_span = 1.2 * std::max({c.lateral_limit_m, std::abs(s.touchdown_lateral_m.min),
                                                std::abs(s.touchdown_lateral_m.max)});
    std::ostringstream script;
    script.precision(10);
    script << setup << "set datafile separator ','\n"
           << "set output '" << dir << "/touchdown_point." << ext << "'\n"
           << "set title '" << profile << ": touchdown point, " << s.landed << " landings'\n"
           << "set xlabel 'touchdown point [m " << where << "]'\nset ylabel 'landings'\n"
           << "set arrow from " << c.short_limit_m << ", graph 0 to " << c.short_limit_m
           << ", graph 1 nohead lc rgb 'red'\n"
           << "set arrow from " << c.long_limit_m << ", graph 0 to " << c.long_limit_m
           << ", graph 1 nohead lc rgb 'red'\n"
           << "w = " << bin(s.touchdown_point_m) << "\n"
           << "plot '" << csv << "' skip 1 using (($2 == 1 && $3 == 0) ? w * floor($7 / w) + w / 2 : 1/0):(1.0) "
              "smooth frequency with boxes fill solid 0.5 title 'landings'\n"
           << "unset arrow\n"
           << "set output '" << dir << "/sink_rate." << ext << "'\n"
           << "set title '" << profile << ": sink rate at touchdown'\n"
           << "set xlabel 'sink rate [m/s]'\n"
           << "set arrow from " << c.max_sink_rate_m_s << ", graph 0 to " << c.max_sink_rate_m_s
           << ", graph 1 nohead lc rgb 'red'\n"
           << "w = " << bin(s.sink_rate_m_s) << "\n"
           << "plot '" << csv << "' skip 1 using (($2 == 1 && $3 == 0) ? w * floor($8 / w) + w / 2 : 1/0):(1.0) "
              "smooth frequency with boxes fill solid 0.5 title 'landings'\n"
           << "unset arrow\n"
           << "set output '" << dir << "/touchdown_scatter." << ext << "'\n"
           << "set title '" << profile << ": touchdowns'\n"
           << "set xlabel 'touchdown point [m " << where << "]'\nset ylabel 'sink rate [m/s]'\n"
           << "plot '" << csv << "' skip 1 using ($3 == 0 && $2 == 1 ? $7 : 1/0):8 with points pt 7 ps 0.3 "
              "title 'landing'\n";
    if (lateral)  // both axes: the footprint on the runway, and the lateral histogram (CSV column 29)
      script << "set output '" << dir << "/touchdown_footprint." << ext << "'\n"
             << "set title '" << profile << ": touchdown footprint, " << s.landed << " landings'\n"
             << "set xlabel 'touchdown point [m " << where << "]'\nset ylabel 'right of the centreline [m]'\n"
             << "set yrange [" << -lateral_span << ":" << lateral_span << "]\n"
             << "set arrow from graph 0, first " << c.lateral_limit_m << " to graph 1, first " << c.lateral_limit_m
             << " nohead lc rgb 'red'\n"
             << "set arrow from graph 0, first " << -c.lateral_limit_m << " to graph 1, first " << -c.lateral_limit_m
             << " nohead lc rgb 'red'\n"
             << "plot '" << csv << "' skip 1 using ($3 == 0 && $2 == 1 ? $7 : 1/0):29 with points pt 7 ps 0.3 "
                "title 'landing'\n"
             << "unset arrow\nset autoscale y\n"
             << "set output '" << dir << "/touchdown_lateral." << ext << "'\n"
             << "set xrange [" << -lateral_span << ":" << lateral_span << "]\n"
             << "set title '" << profile << ": lateral touchdown (limit: the 2 sigma band within +-" << c.lateral_limit_m
             << " m, AC 20-57A)'\n"
             << "set xlabel 'right of the centreline [m]'\nset ylabel 'landings'\n"
             << "set arrow from " << c.lateral_limit_m << ", graph 0 to " << c.lateral_limit_m
             << ", graph 1 nohead lc rgb 'red'\n"
             << "set arrow from " << -c.lateral_limit_m << ", graph 0 to " << -c.lateral_limit_m
             << ", graph 1 nohead lc rgb 'red'\n"
             << "w = " << bin(s.touchdown_lateral_m) << "\n"
             << "plot '" << csv << "' skip 1 using (($2 == 1 && $3 == 0) ? w * floor($29 / w) + w / 2 : 1/0):(1.0) "
                "smooth frequency with boxes fill solid 0.5 title 'landings'\n";
    std::FILE* gp = popen("gnuplot", "w");
    if (!gp) throw std::runtime_error("cannot run gnuplot for --plots (apt-get install gnuplot-nox)");
    std::fputs(script.str().c_str(), gp);
    if (pclose(gp) != 0) throw std::runtime_error("gnuplot failed to draw into '" + dir + "'");
  }
}

}  // namespace

Subcommand add_montecarlo(CLI::App& parent) {
  struct Options {
    std::optional<std::string> config_path, json, profile;
    std::vector<std::string> overrides;
    std::uint64_t runs{1000}, seed{1};
    unsigned threads{std::max(1U, std::thread::hardware_concurrency())};
    bool one_lane{false};
    std::string csv, plots;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("montecarlo", "a Monte-Carlo certification campaign of approaches");
  app->add_option("--config", o->config_path, "TOML configuration file")->check(CLI::ExistingFile);
  app->add_option("--set", o->overrides, "override one parameter: section.key=value (repeatable)")
      ->allow_extra_args(false);
  app->add_option("--profile", o->profile, "runway or carrier (approach.profile)")
      ->check(CLI::IsMember({"runway", "carrier"}));
  app->add_option("--runs", o->runs, "approaches to fly")->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}));
  app->add_option("--seed", o->seed, "master seed: run i draws from its own stream of it");
  app->add_option("--threads", o->threads, "worker threads (default: every core)")->check(CLI::Range(1, 256));
  app->add_flag("--one-lane", o->one_lane, "one approach per loop step instead of eight (the same outcomes, slower)");
  app->add_option("--csv", o->csv, "every run as CSV to FILE (- for standard output)");
  app->add_option("--plots", o->plots, "histograms and the touchdown scatter as PNG and SVG into DIR");
  add_json_option(*app, o->json, "the summary");
  return {app, [o] {
            auto overrides = o->overrides;
            if (o->profile) overrides.insert(overrides.begin(), "approach.profile=" + *o->profile);
            const StudyConfig c = load_study_config(o->config_path, overrides);

            CampaignRun run;
            run.flight = c.approach.flight(c.loop);
            run.campaign = c.approach.campaign;
            run.aircraft = c.loop.params.aircraft;
            run.runs = o->runs;
            run.seed = o->seed;
            run.threads = o->threads;
            run.batched = !o->one_lane && run.flight.airframe.paper();  // lanes fly eq 1 only
            const auto json_to = json_target(o->json);
            std::FILE* out = (json_to == "-" || o->csv == "-") ? stderr : stdout;

            std::string csv_path = o->csv;
            if (csv_path.empty() && !o->plots.empty()) csv_path = o->plots + "/runs.csv";
            if (!o->plots.empty()) std::filesystem::create_directories(o->plots);
            CsvStream csv(csv_path);
            const auto& geometry = run.flight.guidance.geometry;
            CampaignAccumulator accumulator(run.campaign, geometry);
            const auto sink = [&](const ApproachOutcome& x) {
              accumulator.add(x);
              if (csv.open()) csv.write(io::approach_run_csv_row(x, draw_run(run.campaign, run.aircraft, run.seed, x.index)));
            };

            const auto start = std::chrono::steady_clock::now();
            std::uint64_t last_pct = 0;
            const bool progress = progress_wanted();
            run_campaign(run, sink, [&](std::uint64_t done, std::uint64_t total) {
              const std::uint64_t pct = done * 100 / total;
              if (progress && pct >= last_pct + 5) {
                last_pct = pct;
                const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                std::fprintf(stderr, "\rmontecarlo: %llu / %llu approaches (%llu %%), %.1f s", static_cast<unsigned long long>(done),
                             static_cast<unsigned long long>(total), static_cast<unsigned long long>(pct), s);
              }
            });
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (progress) std::fprintf(stderr, "\n");
            csv.finish();
            const auto s = accumulator.summary();
            const auto& cp = run.campaign;

            std::fprintf(out, "montecarlo: %s, %llu approaches (seed %llu), %u threads, %s: %.2f s (%.0f approaches/s)\n",
                         c.approach.profile.c_str(), static_cast<unsigned long long>(s.runs),
                         static_cast<unsigned long long>(run.seed), run.threads,
                         run.batched ? "8 per loop step" : "1 per loop step", elapsed,
                         static_cast<double>(s.runs) / elapsed);
            std::fprintf(out, "landed %llu, waved off %llu (%.3g %%), unfinished %llu\n",
                         static_cast<unsigned long long>(s.landed), static_cast<unsigned long long>(s.waved_off),
                         100.0 * static_cast<double>(s.waved_off) / static_cast<double>(s.runs),
                         static_cast<unsigned long long>(s.unfinished));
            for (std::size_t r = 1; r < kWaveOffReasons; ++r)
              if (s.waveoffs_by_reason[r] > 0)
                std::fprintf(out, "  wave-off %-14s %llu\n", std::string(to_string(static_cast<WaveOffReason>(r))).c_str(),
                             static_cast<unsigned long long>(s.waveoffs_by_reason[r]));
            const bool carrier = geometry.profile == ApproachProfile::kCarrier;
            const char* datum = carrier ? "ramp" : "threshold";
            const auto row = [&](const char* what, const Dispersion& d) {
              std::fprintf(out, "%-30s mean %8.2f  σ %7.2f  2σ band [%8.2f, %8.2f]  min %8.2f  max %8.2f\n", what, d.mean,
                           d.sigma, d.low_2sigma, d.high_2sigma, d.min, d.max);
            };
            row(carrier ? "touchdown point [m past ramp]" : "touchdown point [m past thr.]", s.touchdown_point_m);
            row("sink rate at touchdown [m/s]", s.sink_rate_m_s);
            row("touchdown time [s]", s.touchdown_time_s);
            if (c.approach.lateral) {
              row("right of the centreline [m]", s.touchdown_lateral_m);
              Dispersion crab = s.touchdown_crab_rad;
              for (double* v : {&crab.mean, &crab.sigma, &crab.low_2sigma, &crab.high_2sigma, &crab.min, &crab.max})
                *v /= kDegree_rad;
              row("crab at touchdown [deg]", crab);
              std::fprintf(out, "lateral: the 2σ band within ±%.2f m of the centreline (AC 20-57A, 27 ft): %s\n",
                           cp.lateral_limit_m, s.lateral_within ? "within" : "EXCEEDED");
            }
            std::fprintf(out, "%-32s %8s %12s %23s %12s   limit %.0e\n", "certification", "count", "empirical",
                         "95 % interval", "fitted tail", cp.probability_limit);
            const auto judge = [&](const std::string& what, const Exceedance& e) {
              char interval[48];
              std::snprintf(interval, sizeof interval, "[%.3g, %.3g]", e.interval.low, e.interval.high);
              std::fprintf(out, "%-32s %8llu %12.3g %23s %12.3g   %s%s\n", what.c_str(),
                           static_cast<unsigned long long>(e.count), e.empirical, interval, e.fitted,
                           e.within ? "within" : "EXCEEDED", e.demonstrated ? ", demonstrated" : "");
            };
            char buf[96];
            std::snprintf(buf, sizeof buf, "short of %.0f m past the %s", cp.short_limit_m, datum);
            judge(buf, s.short_landing);
            std::snprintf(buf, sizeof buf, "long beyond %.0f m", cp.long_limit_m);
            judge(buf, s.long_landing);
            std::snprintf(buf, sizeof buf, "sink rate above %.2g m/s", cp.max_sink_rate_m_s);
            judge(buf, s.hard_landing);
            if (carrier) {
              std::fprintf(out, "wires caught:");
              for (std::size_t w = 1; w < s.wires.size(); ++w)
                std::fprintf(out, " %zu: %llu", w, static_cast<unsigned long long>(s.wires[w]));
              std::fprintf(out, ", bolters: %llu, ramp strikes: %llu; the target wire (%llu) %.1f %%, any wire %.1f %%\n",
                           static_cast<unsigned long long>(s.wires[0]), static_cast<unsigned long long>(s.undershoots),
                           static_cast<unsigned long long>(geometry.target_wire), 100.0 * s.target_wire_rate,
                           100.0 * s.any_wire_rate);
            }
            if (s.runs > 0 && clopper_pearson(0, s.runs).high > cp.probability_limit)
              std::fprintf(out, "(%llu runs: no event bounds a probability by %.1e at 95 %% at best, "
                                "\"demonstrated\" needs that below the limit; the fitted tail extrapolates the normal fit)\n",
                           static_cast<unsigned long long>(s.runs), clopper_pearson(0, s.runs).high);
            if (!o->plots.empty()) {
              plot(o->plots, csv_path, s, cp, c.approach.profile, c.approach.lateral);
              std::fprintf(out, "plots: %s/{touchdown_point,sink_rate,touchdown_scatter%s}.{png,svg}\n", o->plots.c_str(),
                           c.approach.lateral ? ",touchdown_footprint,touchdown_lateral" : "");
            }
            if (json_to) {
              nlohmann::json reasons;
              for (std::size_t r = 1; r < kWaveOffReasons; ++r)
                reasons[std::string(to_string(static_cast<WaveOffReason>(r)))] = s.waveoffs_by_reason[r];
              nlohmann::json j = {
                  {"profile", c.approach.profile}, {"runs", s.runs}, {"seed", run.seed}, {"threads", run.threads},
                  {"batched", run.batched}, {"elapsed_s", elapsed},
                  {"approaches_per_s", static_cast<double>(s.runs) / elapsed}, {"landed", s.landed},
                  {"waved_off", s.waved_off}, {"unfinished", s.unfinished}, {"waveoffs_by_reason", reasons},
                  {"touchdown_point_m", dispersion_json(s.touchdown_point_m)},
                  {"sink_rate_m_s", dispersion_json(s.sink_rate_m_s)},
                  {"touchdown_time_s", dispersion_json(s.touchdown_time_s)},
                  {"lateral", c.approach.lateral},
                  {"touchdown_lateral_m", dispersion_json(s.touchdown_lateral_m)},
                  {"touchdown_crab_rad", dispersion_json(s.touchdown_crab_rad)},
                  {"lateral_within", s.lateral_within},
                  {"limits", {{"short_limit_m", cp.short_limit_m}, {"long_limit_m", cp.long_limit_m},
                              {"max_sink_rate_m_s", cp.max_sink_rate_m_s}, {"probability_limit", cp.probability_limit},
                              {"lateral_limit_m", cp.lateral_limit_m}}},
                  {"short_landing", exceedance_json(s.short_landing)},
                  {"long_landing", exceedance_json(s.long_landing)},
                  {"hard_landing", exceedance_json(s.hard_landing)},
                  {"config", study_parameter_table().to_json(c)}};
              j["undershoots"] = s.undershoots;
              if (carrier)
                j["wires"] = {{"caught", s.wires}, {"target_wire", geometry.target_wire},
                              {"target_wire_rate", s.target_wire_rate}, {"any_wire_rate", s.any_wire_rate}};
              const std::string text = j.dump(2) + "\n";
              if (*json_to == "-") std::fputs(text.c_str(), stdout);
              else io::write_text_file(*json_to, text);
            }
            return 0;
          }};
}

}  // namespace als::study
