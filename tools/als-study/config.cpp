// als-study config: the effective parameter set, as JSON or as a commented
// TOML file that loads back with --config.

#include <iostream>
#include <memory>

#include "als/io/text_file.hpp"
#include "study.hpp"

namespace als::study {

Subcommand add_config(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::optional<std::string> json;
    bool toml{false};
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("config", "print the effective parameter set (JSON by default)");
  o->common.add_to(*app, false);
  add_json_option(*app, o->json, "{section: {key: {value, unit, description}}}");
  app->add_flag("--toml", o->toml, "as a commented TOML file to start a config from");
  return {app, [o] {
            const auto c = o->common.load();
            if (o->toml) std::cout << loop_parameter_table().to_toml(c);
            else io::write_text_file(json_target(o->json).value_or("-"), loop_parameter_table().to_json(c).dump(2) + "\n");
            return 0;
          }};
}

}  // namespace als::study
