// als-study surface: a cost over a 2-D grid of two gains (Figures 12-13),
// on every core, eight grid points per loop step.

#include "als/analysis/surface.hpp"

#include <cstdio>
#include <memory>
#include <thread>

#include "als/io/text_file.hpp"
#include "study.hpp"

namespace als::study {
namespace {

// "ki:0:15:31" → Axis{KI, 0, 15, 31 points}.
Axis parse_axis(const std::string& spec) {
  std::vector<std::string> f;
  std::size_t start = 0;
  for (std::size_t pos; (pos = spec.find(':', start)) != std::string::npos; start = pos + 1)
    f.push_back(spec.substr(start, pos - start));
  f.push_back(spec.substr(start));
  if (f.size() != 4) throw std::invalid_argument("axis '" + spec + "': expected NAME:LO:HI:POINTS, e.g. ki:0:15:31");
  try {
    const double lo = std::stod(f[1]), hi = std::stod(f[2]);
    const auto n = static_cast<std::size_t>(std::stoul(f[3]));
    if (!(hi > lo) || n < 2 || n > 1000) throw std::invalid_argument("range");
    return Axis{parse_gain(f[0]), lo, hi, n};
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("unknown parameter", 0) == 0) throw;
    throw std::invalid_argument("axis '" + spec + "': LO < HI numbers and 2..1000 POINTS expected");
  }
}

}  // namespace

Subcommand add_surface(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::string x{"ki:0:15:31"}, y{"kd:0:15:31"}, cost{"turbulence"}, csv, png;
    unsigned threads{std::max(1U, std::thread::hardware_concurrency())};
    bool noise_filter{false};
    double horizon_s{60.0};
    std::vector<std::string> vars, ranges;
    std::size_t grid{0};
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("surface", "a cost over a 2-D grid of two gains (Figures 12-13)");
  o->common.add_to(*app, false);
  app->add_option("--x", o->x, "NAME:LO:HI:POINTS (default ki:0:15:31, Figure 12)");
  app->add_option("--y", o->y,
                  "NAME:LO:HI:POINTS (default kd:0:15:31; Figure 13: alpha:0.1:1.5:29, beta:0.01:0.15:29)");
  app->add_option("--cost", o->cost, "turbulence (eq 12) or step (eq 13)")
      ->check(CLI::IsMember({"turbulence", "step"}));
  app->add_option("--horizon", o->horizon_s, "T of eqs 12-13 [s]");
  app->add_option("--threads", o->threads, "worker threads (default: every core)")->check(CLI::Range(1, 256));
  app->add_flag("--noise-filter", o->noise_filter, "with the noise-rejection filter");
  app->add_option("--csv", o->csv, "write x, y, valid, stable, cost per point; - for standard output")->required();
  app->add_option("--vars", o->vars, "the two gains, e.g. ki,kd (with --ranges and --grid)")->delimiter(',');
  app->add_option("--ranges", o->ranges, "their ranges, e.g. 0:15,0:15")->delimiter(',');
  app->add_option("--grid", o->grid, "points per axis")->check(CLI::Range(2, 1000));
  app->add_option("--png", o->png, "also draw the surface as a heat map (gnuplot), unstable points marked");
  return {app, [o] {
            // With the CSV on standard output, the table goes to standard error.
            std::FILE* out = o->csv == "-" ? stderr : stdout;

            auto common = o->common;
            std::string xs_spec = o->x, ys_spec = o->y;
            if (o->noise_filter) common.overrides.push_back("noise_filter.enabled=true");
            const auto c = common.load();
            if (!o->vars.empty() || !o->ranges.empty() || o->grid != 0) {
              // The spelling: --vars ki,kd --ranges 0:15,0:15 --grid N.
              if (o->vars.size() != 2 || o->ranges.size() != 2 || o->grid == 0)
                throw std::invalid_argument("--vars A,B --ranges LO:HI,LO:HI --grid N go together (two of each)");
              xs_spec = o->vars[0] + ":" + o->ranges[0] + ":" + std::to_string(o->grid);
              ys_spec = o->vars[1] + ":" + o->ranges[1] + ":" + std::to_string(o->grid);
            }
            const auto x = parse_axis(xs_spec), y = parse_axis(ys_spec);
            if (x.gain == y.gain)
              throw std::invalid_argument("--x and --y name the same gain (" + std::string(to_string(x.gain)) +
                                          "): a surface needs two different ones");
            CostSettings cs;
            cs.horizon_s = o->horizon_s;
            cs.seed = c.scenario.seed;
            cs.validate();
            // kBatchLanes grid points per loop step (ClosedLoopT<BatchScalar>).
            const auto kind = o->cost == "step" ? CostKind::kStep : CostKind::kTurbulence;
            if (progress_wanted())
              std::fprintf(stderr, "als-study surface: %zu x %zu points on %u threads\n", x.points, y.points,
                           o->threads);
            std::size_t last_pct = 0;
            const auto pts = cost_surface(c.params, kind, cs, x, y, o->threads, [&](std::size_t done, std::size_t total) {
              const std::size_t pct = done * 100 / total;
              if (progress_wanted() && pct >= last_pct + 10) {
                std::fprintf(stderr, "als-study surface: %zu %% (%zu of %zu points)\n", pct, done, total);
                last_pct = pct;
              }
            });
            std::string text =
                std::string(to_string(x.gain)) + "," + std::string(to_string(y.gain)) + ",valid,stable,cost_m2s\n";
            std::size_t unstable = 0, invalid = 0;
            const SurfacePoint* best = nullptr;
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
            io::write_text_file(o->csv, text);
            if (!o->png.empty()) {
              // gnuplot, run as a program: stable points coloured by cost, the rest marked.
              const std::string xs(to_string(x.gain)), ys(to_string(y.gain));
              const std::string script =
                  "set terminal pngcairo size 1000,700 noenhanced\nset output '" + o->png +
                  "'\n"
                  "set title '" +
                  o->cost + " cost over " + xs + " x " + ys +
                  " (x: unstable, +: refused)'\n"
                  "set datafile separator ','\nset datafile missing ''\nset xlabel '" +
                  xs + "'\nset ylabel '" + ys +
                  "'\nset cblabel 'cost [m^2 s]'\nset logscale cb\n"
                  "plot '" +
                  o->csv +
                  "' skip 1 using 1:2:($4 == 1 ? $5 : 1/0) with points pt 5 ps 1.5 palette notitle, "
                  "'' skip 1 using 1:($3 == 1 && $4 == 0 ? $2 : 1/0) with points pt 2 lc rgb 'red' title 'unstable', "
                  "'' skip 1 using 1:($3 == 0 ? $2 : 1/0) with points pt 1 lc rgb 'black' title 'refused'\n";
              std::FILE* gp = popen("gnuplot", "w");
              if (!gp) throw std::runtime_error("cannot run gnuplot for --png (apt-get install gnuplot-nox)");
              std::fputs(script.c_str(), gp);
              if (pclose(gp) != 0) throw std::runtime_error("gnuplot failed to draw '" + o->png + "'");
            }
            std::fprintf(out, "surface: %zu points, %zu unstable, %zu refused by the blocks' ranges", pts.size(),
                         unstable, invalid);
            if (best)
              std::fprintf(out, "; lowest %s cost %.5g m^2 s at %s = %.4g, %s = %.4g", o->cost.c_str(), best->cost,
                           std::string(to_string(x.gain)).c_str(), best->x, std::string(to_string(y.gain)).c_str(),
                           best->y);
            std::fprintf(out, "\n");
            return 0;
          }};
}

}  // namespace als::study
