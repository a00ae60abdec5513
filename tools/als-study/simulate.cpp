// als-study simulate: one scenario, every sample as CSV.

#include <cstdio>
#include <memory>

#include "als/io/csv_writer.hpp"
#include "als/loop/closed_loop.hpp"
#include "study.hpp"

namespace als::study {

Subcommand add_simulate(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::string scenario, csv_path, turbulence = "scenario", radar_noise = "scenario";
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("simulate", "run one scenario and write every sample as CSV");
  o->common.add_to(*app, true);
  app->add_option("--scenario", o->scenario, "step, turbulence, sine, ramp, open-loop-step or glide")->required();
  app->add_option("--csv", o->csv_path, "output CSV file, or - for standard output")->required();
  app->add_option("--turbulence", o->turbulence, "turbulence: scenario (default), on or off")
      ->check(CLI::IsMember({"scenario", "on", "off"}));
  app->add_option("--radar-noise", o->radar_noise, "radar noise: scenario (default), on or off")
      ->check(CLI::IsMember({"scenario", "on", "off"}));
  return {app, [o] {
            const auto scenario = parse_scenario(o->scenario);
            const auto c = o->common.load();
            const DisturbanceOverride dist{parse_disturbance_mode(o->turbulence), parse_disturbance_mode(o->radar_noise)};
            ClosedLoop loop(make_scenario(scenario, c.params, c.scenario, dist));
            io::CsvWriter csv(o->csv_path);
            loop.run(sample_count(c), [&](const ClosedLoop::Sample& s) { csv.write(s); });
            csv.close();
            if (o->csv_path != "-")
              std::fprintf(stderr, "als-study: %s, %llu samples -> %s\n", o->scenario.c_str(),
                           static_cast<unsigned long long>(sample_count(c)), o->csv_path.c_str());
            return 0;
          }};
}

}  // namespace als::study
