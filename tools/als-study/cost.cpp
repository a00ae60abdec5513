// als-study cost: one cost of the configured loop: eq 12, eq 13 or the
// combined cost, normalised at the original gains like optimize's.

#include <memory>

#include "als/analysis/cost_functions.hpp"
#include "als/io/text_file.hpp"
#include "study.hpp"

namespace als::study {

Subcommand add_cost(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::string cost{"turbulence"};
    double weight{0.5}, horizon_s{60.0};
    bool noise_filter{false};
    std::optional<std::string> json;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("cost", "one cost of the configured loop: eq 12, eq 13 or the combined cost");
  o->common.add_to(*app, false);
  app->add_option("--cost", o->cost, "turbulence, step or combined")
      ->check(CLI::IsMember({"turbulence", "step", "combined"}));
  app->add_option("--weight", o->weight, "w of the combined cost, normalised at the original gains (model.md's set)")
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--horizon", o->horizon_s, "T of eqs 12-13 [s]");
  app->add_flag("--noise-filter", o->noise_filter, "with the noise-rejection filter");
  add_json_option(*app, o->json, "the cost (the default output is JSON on standard output)");
  return {app, [o] {
            auto common = o->common;
            if (o->noise_filter) common.overrides.push_back("noise_filter.enabled=true");
            const auto c = common.load();
            CostSettings cs;
            cs.horizon_s = o->horizon_s;
            cs.seed = c.scenario.seed;
            cs.weight = o->weight;
            cs.validate();
            const double jt = turbulence_cost(c.params, cs), js = step_cost(c.params, cs);
            nlohmann::json out = {{"cost", o->cost},           {"horizon_s", o->horizon_s},
                                  {"seed", cs.seed},           {"stable", is_stable(c.params)},
                                  {"turbulence_cost_m2s", jt}, {"step_cost_m2s", js}};
            if (o->cost == "combined") {
              cs = normalised_at_original(cs, c.params.ground.noise_filter_enabled);
              out["weight"] = o->weight;
              out["turbulence_norm_m2s"] = cs.turbulence_norm;
              out["step_norm_m2s"] = cs.step_norm;
              out["combined_cost"] = combined_cost(c.params, cs);
            }
            out["value"] = o->cost == "turbulence" ? jt : o->cost == "step" ? js : out["combined_cost"].get<double>();
            io::write_text_file(json_target(o->json).value_or("-"), out.dump(2) + "\n");
            return 0;
          }};
}

}  // namespace als::study
