// als-study calibrate: fit chosen gains to target figures (e.g. Table 1's
// four numbers) with BOBYQA.

#include <cstdio>
#include <memory>

#include "als/analysis/calibration.hpp"
#include "als/io/text_file.hpp"
#include "study.hpp"

namespace als::study {

Subcommand add_calibrate(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::vector<std::string> vars{"k0", "kp", "omega_c", "alpha"}, targets;
    bool noise_filter{false};
    int evaluations{400};
    std::optional<std::string> json;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("calibrate", "fit chosen gains to target figures (e.g. Table 1)");
  o->common.add_to(*app, false);
  app->add_option("--vars", o->vars, "gains to fit")->delimiter(',');
  app->add_option("--target", o->targets, "FIGURE=VALUE (repeatable), e.g. cl_gain_margin_db=4.2")
      ->required()
      ->allow_extra_args(false);
  app->add_option("--max-evaluations", o->evaluations, "stop after this many evaluations")
      ->check(CLI::Range(1, 100000));
  app->add_flag("--noise-filter", o->noise_filter, "with the noise-rejection filter");
  add_json_option(*app, o->json, "the fitted set and residuals");
  return {app, [o] {
            auto common = o->common;
            const auto json = json_target(o->json);
            if (o->noise_filter) common.overrides.push_back("noise_filter.enabled=true");
            const auto c = common.load();
            std::vector<CalibrationTarget> targets;
            for (const auto& t : o->targets) {
              const auto eq = t.find('=');
              if (eq == std::string::npos) throw std::invalid_argument("--target '" + t + "': expected FIGURE=VALUE");
              targets.push_back({t.substr(0, eq), std::stod(t.substr(eq + 1))});
            }
            std::vector<Gain> vars;
            for (const auto& v : o->vars) vars.push_back(parse_gain(v));
            const auto r = calibrate(c.params, vars, targets, o->evaluations, [&](int evals, double best) {
              if (progress_wanted() && evals % 50 == 0)
                std::fprintf(stderr, "als-study calibrate: %d / %d evaluations, best objective %.3g\n", evals,
                             o->evaluations, best);
            });
            nlohmann::json out = {{"status", r.status}, {"evaluations", r.evaluations}, {"objective", r.objective}};
            std::printf("calibration: %s after %d evaluations, objective %.3g\n", r.status.c_str(), r.evaluations,
                        r.objective);
            for (std::size_t i = 0; i < vars.size(); ++i) {
              out["fitted"][o->vars[i]] = r.values[i];
              std::printf("  %-10s %.6g (start %.6g)\n", o->vars[i].c_str(), r.values[i], gain_value(c.params, vars[i]));
            }
            for (std::size_t k = 0; k < targets.size(); ++k) {
              out["targets"].push_back({{"figure", targets[k].figure},
                                        {"target", targets[k].value},
                                        {"achieved", r.achieved[k]},
                                        {"residual", r.residuals[k]}});
              std::printf("  %-22s target %9.4g  achieved %9.4g  residual %+9.3g\n", targets[k].figure.c_str(),
                          targets[k].value, r.achieved[k], r.residuals[k]);
            }
            if (json) io::write_text_file(*json, out.dump(2) + "\n");
            return 0;
          }};
}

}  // namespace als::study
