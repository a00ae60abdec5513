// als-study optimize: the paper's steepest descent of a cost over chosen
// gains (Tables 3-5), or the constrained optimum (NLopt COBYLA); with
// --axis lateral, the lateral law's gains on its step cost, constrained.

#include <cmath>
#include <cstdio>
#include <memory>

#include "als/analysis/constrained_optimum.hpp"
#include "als/analysis/montecarlo.hpp"
#include "als/analysis/steepest_descent.hpp"
#include "als/config/approach_config.hpp"
#include "als/io/text_file.hpp"
#include "study.hpp"

namespace als::study {
namespace {

// The approach cost (beyond the paper): the mean over a small campaign of
// what each approach costs, [m²]: a landing within the certification limits
// its largest |e| in the wave-off window, squared; a failure (a wave-off, or
// a touchdown short, long or too hard) as much as an error of twice the
// wave-off limit, so no point is cheap by waving off early. The approach
// and its campaign (profile, geometry, dispersions, limits) are the
// configuration's [approach], [waveoff], [montecarlo] and [certification],
// the air and the radar its loop sections'. With approach.lateral, both
// axes: each landing adds its lateral touchdown squared (beyond the lateral
// limit: twice the limit, squared), so --axis lateral tunes the lateral law
// on the same campaign.
struct ApproachCost {
  std::uint64_t runs{64};
  std::uint64_t seed{1};
};

CostFunction approach_cost(const StudyConfig& c, const ApproachCost& a) {
  // The approach's derived settings follow the aircraft and Δt, not the
  // gains a point varies: finalised once (load_study_config did), flown per point.
  return [c, a](const ClosedLoop::Params& p) {
    LoopConfig lc = c.loop;
    lc.params = p;
    const ApproachConfig& ac = c.approach;
    CampaignRun run;
    run.flight = ac.flight(lc);
    run.campaign = ac.campaign;
    run.aircraft = p.aircraft;
    run.runs = a.runs;
    run.seed = a.seed;
    run.batched = p.airframe.paper();
    const double failure = std::pow(2.0 * ac.guidance.max_altitude_error_m, 2);
    const auto& k = ac.campaign;
    // Both axes (approach.lateral): a landing also costs its distance from
    // the centreline squared, and one beyond the lateral limit fails.
    const double lateral_failure = std::pow(2.0 * k.lateral_limit_m, 2);
    double sum = 0.0;
    run_campaign(run, [&](const ApproachOutcome& o) {
      const bool landed = o.touched_down && !o.waved_off && o.touchdown_point_m >= k.short_limit_m &&
                          o.touchdown_point_m <= k.long_limit_m && o.sink_rate_m_s <= k.max_sink_rate_m_s;
      sum += landed ? o.max_abs_error_window_m * o.max_abs_error_window_m : failure;
      if (ac.lateral) {
        const double y = o.touchdown_lateral_m;
        sum += landed && std::abs(y) <= k.lateral_limit_m ? y * y : lateral_failure;
      }
    });
    return sum / static_cast<double>(a.runs);
  };
}

// The paper's optimisation (Tables 3–5): steepest descent of a cost over the
// chosen gains, from the configured loop.
nlohmann::json optimize(const StudyConfig& sc, const std::string& cost_name, const std::vector<std::string>& vars,
                        double weight, double horizon_s, int max_iterations, const std::string& method,
                        const ConstraintSettings& constraints, const ApproachCost& approach) {
  const LoopConfig& c = sc.loop;
  const auto& start = c.params;
  CostSettings cs;
  cs.horizon_s = horizon_s;
  cs.seed = c.scenario.seed;
  cs.weight = weight;
  cs.validate();
  if (cost_name == "combined") cs = normalised_at_original(cs, start.ground.noise_filter_enabled);
  const bool on_approach = cost_name == "approach";
  const bool lateral = constraints.axis == LoopAxis::kLateral;
  if (lateral && ((cost_name != "lateral" && cost_name != "approach") || method == "descent"))
    throw std::invalid_argument("--axis lateral: with --cost lateral or approach and --method constrained (the unit "
                                "step's and a 1 m/s crosswind's squared deviation, or a campaign in both axes; the "
                                "other costs are the pitch axis's)");
  if (lateral && on_approach && !sc.approach.lateral)
    throw std::invalid_argument("--axis lateral --cost approach: with approach.lateral = true (the campaign must fly "
                                "the lateral axis)");
  if (!lateral && cost_name == "lateral") throw std::invalid_argument("--cost lateral: with --axis lateral");
  if (on_approach && method == "descent")
    throw std::invalid_argument("--cost approach: with --method constrained (a campaign per point, no lanes)");
  const auto kind = on_approach || lateral ? CostKind{} : parse_cost_kind(cost_name);
  const CostFunction cost = on_approach ? approach_cost(sc, approach)
                            : lateral     ? CostFunction([&](const ClosedLoop::Params& p) { return lateral_cost(p, cs); })
                                        : CostFunction([&](const ClosedLoop::Params& p) { return cost_of(kind, p, cs); });
  DescentSettings ds;
  ds.variables.clear();
  for (const auto& v : vars) ds.variables.push_back(parse_gain(v));
  ds.max_iterations = max_iterations;
  if (method == "nlopt" || method == "constrained") {
    auto cons = constraints;
    cons.variables = ds.variables;
    cons.max_evaluations = max_iterations;
    const auto r = constrained_optimum(start, cost, cons);
    const double j0 = cost(start);
    nlohmann::json out = {{"method", "nlopt LN_COBYLA"}, {"axis", lateral ? "lateral" : "pitch"},
                          {"cost", cost_name}, {"weight", weight},
                          {"horizon_s", horizon_s}, {"noise_filter", start.ground.noise_filter_enabled},
                          {"initial_cost", j0}, {"final_cost", r.cost}, {"ratio", r.cost / j0},
                          {"evaluations", r.evaluations}, {"stop_reason", r.status}, {"feasible", r.feasible},
                          {"overshoot_pct", r.overshoot_pct}, {"optimum_step", step_json(r.step)},
                          {"approach_cost",
                           on_approach ? nlohmann::json({{"runs", approach.runs}, {"seed", approach.seed},
                                                         {"of", "mean of (max |e| in the wave-off window)^2 per landing, (2 x the wave-off limit)^2 per failure [m^2]"}})
                                       : nlohmann::json()},
                          {"constraints", constraints_json(cons)}};
    for (std::size_t i = 0; i < vars.size(); ++i) {
      out["start"][vars[i]] = gain_value(start, ds.variables[i], cons.axis);
      out["optimum"][vars[i]] = r.values[i];
    }
    out["optimum_margins"] = figures_json(r.figures);
    return out;
  }
  // The gradient's probes kBatchLanes loops per step (batch_costs).
  const auto r = steepest_descent(start, batched(kind, cs), ds,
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
    out["start"][vars[i]] = gain_value(start, ds.variables[i]);
    out["optimum"][vars[i]] = r.values[i];
  }
  const auto f = loop_figures(r.params);
  out["optimum_stable"] = f.stable;
  out["optimum_margins"] = figures_json(f);
  return out;
}

}  // namespace

Subcommand add_optimize(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::string cost{"turbulence"}, method{"descent"}, axis{"pitch"};
    std::optional<std::string> json;
    std::vector<std::string> vars{"kd", "ki"};
    std::vector<double> start;
    double weight{0.5}, horizon_s{60.0};
    int iterations{100};
    bool noise_filter{false};
    ConstraintSettings constraints;
    ApproachCost approach;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("optimize", "steepest descent of a cost over chosen gains (Tables 3-5)");
  o->common.add_to(*app, false);
  app->add_option("--cost", o->cost,
                  "turbulence (eq 12), step (eq 13), combined, or approach (a runway campaign's mean squared "
                  "largest error in the wave-off window; --method constrained), or lateral (--axis lateral: a unit "
                  "step's and a 1 m/s crosswind's squared lateral deviation)")
      ->check(CLI::IsMember({"turbulence", "step", "combined", "approach", "lateral"}));
  app->add_option("--approach-runs", o->approach.runs, "approach cost: approaches per point")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000}));
  app->add_option("--approach-seed", o->approach.seed, "approach cost: the campaign's master seed");
  app->add_option("--vars", o->vars, "gains to vary: k0 kp ki kd kdd alpha beta gamma omega_c")->delimiter(',');
  app->add_option("--weight", o->weight, "w of the combined cost, normalised at the original gains (model.md's set)")
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--horizon", o->horizon_s, "T of eqs 12-13 [s]");
  app->add_option("--max-iterations", o->iterations, "stop after this many steps")->check(CLI::Range(1, 100000));
  app->add_flag("--noise-filter", o->noise_filter, "with the noise-rejection filter");
  app->add_option("--start", o->start, "start values of --vars, in their units (e.g. 1,15 for kd,ki)")->delimiter(',');
  add_json_option(*app, o->json, "the result (it is printed as JSON either way)");
  app->add_option("--method", o->method, "descent (the paper's steepest descent) or constrained (NLopt COBYLA; also: nlopt)")
      ->check(CLI::IsMember({"descent", "constrained", "nlopt"}));
  add_constraint_options(*app, o->constraints, "nlopt: ");
  app->add_option("--axis", o->axis, "pitch, or lateral (the lateral law's gains, --cost lateral; [lateral] keys)")
      ->check(CLI::IsMember({"pitch", "lateral"}))
      ->capture_default_str();
  return {app, [o] {
            auto common = o->common;
            if (o->noise_filter) common.overrides.push_back("noise_filter.enabled=true");
            auto sc = common.load_all();
            auto& c = sc.loop;
            o->constraints.axis = o->axis == "lateral" ? LoopAxis::kLateral : LoopAxis::kPitch;
            if (!o->start.empty()) {
              if (o->start.size() != o->vars.size())
                throw std::invalid_argument("--start has " + std::to_string(o->start.size()) + " values for " +
                                            std::to_string(o->vars.size()) + " --vars");
              for (std::size_t i = 0; i < o->vars.size(); ++i)
                gain_ref(c.params, parse_gain(o->vars[i]), o->constraints.axis) = o->start[i];
              c.params.validate();
            }
            const auto r = optimize(sc, o->cost, o->vars, o->weight, o->horizon_s, o->iterations, o->method,
                                    o->constraints, o->approach);
            const auto json = json_target(o->json);
            if (json != "-") std::printf("%s\n", r.dump(2).c_str());
            if (json) io::write_text_file(*json, r.dump(2) + "\n");
            return 0;
          }};
}

}  // namespace als::study
