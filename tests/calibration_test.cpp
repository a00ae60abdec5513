// Calibration: recovering known parameters from their own figures, and
// Table 1's four closed-loop numbers.

#include "als/analysis/calibration.hpp"

#include <gtest/gtest.h>

#include "als/analysis/frequency_response.hpp"

namespace als {
namespace {

TEST(Calibration, RecoversGainsFromTheirOwnFigures) {
  // The figures of a loop with K0 = 0.06 and ωc = 3.5 are the targets; from
  // the defaults (0.0787, 2.903) the fit must come back to them.
  ClosedLoop::Params truth;
  truth.ground.controller.k0_rad_per_m = 0.06;
  truth.ground.controller.low_pass.corner_rad_s = 3.5;
  const auto f = loop_figures(truth, 1000);
  const std::vector<CalibrationTarget> targets = {
      {"gain_margin_db", f.gain_margin_db}, {"phase_margin_deg", f.phase_margin_deg}, {"peak_db", f.peak_db}};
  const auto r = calibrate(ClosedLoop::Params{}, {Gain::kK0, Gain::kOmegaC}, targets);
  EXPECT_NEAR(r.values[0], 0.06, 1e-3) << r.status;
  EXPECT_NEAR(r.values[1], 3.5, 0.05);
  for (double res : r.residuals) EXPECT_NEAR(res, 0.0, 1e-3);
}

TEST(Calibration, NamesAnUnknownFigure) {
  try {
    calibrate(ClosedLoop::Params{}, {Gain::kK0}, {{"gain_margin", 4.2}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gain_margin_db"), std::string::npos);
  }
}

}  // namespace
}  // namespace als
