// Configuration: every kind of mistake names the key, the value and what was
// expected; overrides and files compose; the dump reads back.

#include "als/config/config.hpp"

#include <fstream>

#include <gtest/gtest.h>

namespace als {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

LoopConfig from_toml(const std::string& text) {
  LoopConfig c;
  c.explicitly_set = loop_parameter_table().apply_toml(c, text, "test.toml");
  c.finalize();
  return c;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "in: " << (haystack)

TEST(Config, DefaultsAreModelMd) {
  const auto c = load_loop_config(std::nullopt, {});
  EXPECT_EQ(c.params.ground.dt_s, 0.05);
  EXPECT_EQ(c.params.ground.controller.k0_rad_per_m, 0.0787);
  EXPECT_EQ(c.params.ground.controller.kp, 1.0705);
  EXPECT_EQ(c.params.ground.controller.kd_s, 1.0);
  EXPECT_EQ(c.params.ground.controller.ki_s, 15.0);
  EXPECT_EQ(c.params.ground.controller.kdd_s2, 0.001);
  EXPECT_EQ(c.params.ground.tracker.alpha, 0.6834);
  EXPECT_EQ(c.params.ground.tracker.beta, 0.0360);
  EXPECT_EQ(c.params.ground.tracker.gamma, 0.005);
  EXPECT_EQ(c.params.ground.controller.low_pass.corner_rad_s, 2.903);
  EXPECT_EQ(c.params.aircraft.gain_m_per_rad_s, 5.0);
  EXPECT_EQ(c.params.ground.noise_filter.phi_s, 1.4);
}

TEST(Config, FileAndOverridesApplyInOrder) {
  const auto c = from_toml("[controller]\nkd_s = 4\nki_s = 21.0\n[noise_filter]\nenabled = true\n");
  EXPECT_EQ(c.params.ground.controller.kd_s, 4.0);  // an integer is taken as a number
  EXPECT_EQ(c.params.ground.controller.ki_s, 21.0);
  EXPECT_TRUE(c.params.ground.noise_filter_enabled);
  LoopConfig d;
  loop_parameter_table().apply_assignment(d, "controller.kd_s=2.5");
  loop_parameter_table().apply_assignment(d, "scenario.seed=17");
  loop_parameter_table().apply_assignment(d, "controller.limit_enabled=on");
  d.finalize();
  EXPECT_EQ(d.params.ground.controller.kd_s, 2.5);
  EXPECT_EQ(d.params.seed, 17U);
  EXPECT_TRUE(d.params.ground.controller.limit_enabled);
}

TEST(Config, OnboardModelFollowsTheAircraftUnlessSet) {
  auto c = from_toml("[aircraft]\ntau1_s = 2.0\n");
  EXPECT_EQ(c.params.ground.onboard_model.tau1_s, 2.0);
  c = from_toml("[aircraft]\ntau1_s = 2.0\n[onboard_model]\ntau1_s = 1.5\n");
  EXPECT_EQ(c.params.ground.onboard_model.tau1_s, 1.5);
  EXPECT_EQ(c.params.aircraft.tau1_s, 2.0);
}

TEST(Config, UnknownTableIsNamed) {
  const auto e = error_of([] { from_toml("[controler]\nkp = 1\n"); });
  EXPECT_CONTAINS(e, "test.toml:1");
  EXPECT_CONTAINS(e, "unknown table [controler]");
  EXPECT_CONTAINS(e, "controller");
}

TEST(Config, UnknownKeyIsNamedWithTheKeysThatExist) {
  const auto e = error_of([] { from_toml("[controller]\nkq = 1\n"); });
  EXPECT_CONTAINS(e, "test.toml:2");
  EXPECT_CONTAINS(e, "unknown key 'controller.kq'");
  EXPECT_CONTAINS(e, "kp");
}

TEST(Config, WrongTypeIsNamed) {
  auto e = error_of([] { from_toml("[tracker]\nalpha = \"high\"\n"); });
  EXPECT_CONTAINS(e, "tracker.alpha");
  EXPECT_CONTAINS(e, "expected a number");
  e = error_of([] { from_toml("[noise_filter]\nenabled = 1\n"); });
  EXPECT_CONTAINS(e, "noise_filter.enabled");
  EXPECT_CONTAINS(e, "true or false");
  e = error_of([] { from_toml("[scenario]\nseed = -3\n"); });
  EXPECT_CONTAINS(e, "scenario.seed");
  EXPECT_CONTAINS(e, "non-negative integer");
  e = error_of([] { from_toml("controller = 3\n"); });
  EXPECT_CONTAINS(e, "must be a table");
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  auto e = error_of([] { from_toml("[tracker]\nalpha = 2.5\n"); });
  EXPECT_CONTAINS(e, "tracker.alpha = 2.5");
  EXPECT_CONTAINS(e, "(0, 2)");
  e = error_of([] { from_toml("[controller]\nki_s = 0\n"); });
  EXPECT_CONTAINS(e, "controller.ki_s = 0");
  e = error_of([] { from_toml("[loop]\ndt_s = -0.05\n"); });
  EXPECT_CONTAINS(e, "loop.dt_s = -0.05");
  e = error_of([] { from_toml("[controller]\nomega_c_rad_s = 0\n"); });
  EXPECT_CONTAINS(e, "controller.omega_c_rad_s = 0");
  e = error_of([] { from_toml("[onboard_model]\ntau2_s = 0\n"); });
  EXPECT_CONTAINS(e, "onboard_model.tau2_s = 0");
  e = error_of([] { from_toml("[radar_noise]\nwhite_sigma_m = -1\n"); });
  EXPECT_CONTAINS(e, "radar_noise.white_sigma_m = -1");
}

TEST(Config, SyntaxErrorNamesFileLineAndColumn) {
  const auto e = error_of([] { from_toml("[controller]\nkp = = 1\n"); });
  EXPECT_CONTAINS(e, "test.toml:2:");
}

TEST(Config, BadOverridesAreNamed) {
  LoopConfig c;
  const auto& t = loop_parameter_table();
  EXPECT_CONTAINS(error_of([&] { t.apply_assignment(c, "controller.kp"); }), "expected section.key=value");
  EXPECT_CONTAINS(error_of([&] { t.apply_assignment(c, "kp=1"); }), "expected section.key=value");
  EXPECT_CONTAINS(error_of([&] { t.apply_assignment(c, "controller.kx=1"); }), "unknown key 'controller.kx'");
  EXPECT_CONTAINS(error_of([&] { t.apply_assignment(c, "control.kp=1"); }), "unknown table 'control'");
  EXPECT_CONTAINS(error_of([&] { t.apply_assignment(c, "controller.kp=1.2.3"); }), "expected a number");
  EXPECT_CONTAINS(error_of([&] { t.apply_assignment(c, "controller.kp=nan"); }), "expected a number");
  EXPECT_CONTAINS(error_of([&] { t.apply_assignment(c, "noise_filter.enabled=yes please"); }), "true or false");
  t.apply_assignment(c, "controller.kp=-1");
  EXPECT_CONTAINS(error_of([&] { c.finalize(); }), "controller.kp = -1 is out of range");
}

TEST(Config, MissingFileIsNamed) {
  EXPECT_CONTAINS(error_of([] { load_loop_config(std::string("/nonexistent/als.toml"), {}); }),
                  "/nonexistent/als.toml");
}

TEST(Config, TomlDumpReadsBackToTheSameSet) {
  LoopConfig c;
  loop_parameter_table().apply_assignment(c, "controller.kd_s=3.25");
  loop_parameter_table().apply_assignment(c, "noise_filter.enabled=true");
  c.finalize();
  const std::string text = loop_parameter_table().to_toml(c);
  const auto back = from_toml(text);
  EXPECT_EQ(loop_parameter_table().to_json(back), loop_parameter_table().to_json(c));
}

TEST(Config, JsonHasValueAndUnitForEveryKey) {
  const auto j = loop_parameter_table().to_json(load_loop_config(std::nullopt, {}));
  std::size_t n = 0;
  for (const auto& [section, keys] : j.items())
    for (const auto& [key, entry] : keys.items()) {
      EXPECT_TRUE(entry.contains("value")) << section << "." << key;
      EXPECT_FALSE(entry["unit"].get<std::string>().empty()) << section << "." << key;
      ++n;
    }
  EXPECT_EQ(n, loop_parameter_table().entries().size());
  EXPECT_EQ(j["controller"]["ki_s"]["unit"], "s");
}

}  // namespace
}  // namespace als
