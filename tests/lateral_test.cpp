// The lateral axis: the 747's lateral-directional model against the header's
// equations and its physics (weathercock, crab), the coupler's bank and roll
// limits, the paper plant's lateral counterpart, and the lateral loop the
// ground closes, linearised and flown.
#include <cmath>

#include <gtest/gtest.h>

#include "als/airframe/airframe_data.hpp"
#include "als/airframe/coupled_lateral_airframe.hpp"
#include "als/analysis/constrained_optimum.hpp"
#include "als/analysis/cost_functions.hpp"
#include "als/analysis/frequency_response.hpp"
#include "als/analysis/linear_loop.hpp"
#include "als/blocks/lateral_plant.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/loop/airframe_choice.hpp"
#include "als/loop/closed_loop.hpp"
#include "als/loop/ground_controller.hpp"

namespace als {
namespace {

constexpr double kSample_s = 0.05;

TEST(LateralAirframe, DimensionalDerivativesFollowTheHeader) {
  const auto p = boeing747_approach_lateral();
  const auto d = dimensional_derivatives(p);
  const double U = p.flight.airspeed_m_s, qS = 0.5 * p.flight.density_kg_m3 * U * U * p.flight.wing_area_m2;
  const double b = p.span_m;
  EXPECT_DOUBLE_EQ(d.yv, p.derivatives.cy_beta * qS / (p.flight.mass_kg * U));
  EXPECT_DOUBLE_EQ(d.lp, p.derivatives.cl_p * qS * b * b / (2.0 * d.ix * U));
  EXPECT_DOUBLE_EQ(d.n_rudder, p.derivatives.cn_rudder * qS * b / d.iz);
  // Turned by 8.5° nose up, the stability x axis lies below the body's
  // principal direction: Izx comes out negative and |Izx| grows (Etkin &
  // Reid eq 4.9,10 with Roskam's Ixz = +0.83e6 slug ft²).
  EXPECT_LT(d.izx, 0.0);
  EXPECT_GT(d.ix, p.roll_inertia_body_kg_m2);
  EXPECT_NEAR(d.ix + d.iz, p.roll_inertia_body_kg_m2 + p.yaw_inertia_body_kg_m2, 1e-6 * d.iz);  // the trace
}

TEST(LateralAirframe, The747HasARollADutchRollAndAStableSpiral) {
  const auto modes = lateral_modes(lateral_model(boeing747_approach_lateral()));
  ASSERT_EQ(modes.size(), 3u);
  EXPECT_EQ(modes[0].name, "roll");
  EXPECT_EQ(modes[1].name, "dutch-roll");
  EXPECT_EQ(modes[2].name, "spiral");
  // An airliner in approach: roll subsidence near 1 s, a lightly damped
  // Dutch roll of 8 s or so, a slow spiral (the numbers: tests/airframe_check.py
  // recomputes them independently).
  EXPECT_GT(modes[0].wn_rad_s, 0.5);
  EXPECT_LT(modes[0].wn_rad_s, 3.0);
  EXPECT_GT(modes[1].zeta, 0.0);
  EXPECT_LT(modes[1].zeta, 0.3);
  EXPECT_GT(2.0 * 3.14159265358979 / modes[1].roots[0].imag(), 5.0);
  EXPECT_LT(modes[2].wn_rad_s, 0.1);
  EXPECT_EQ(modes[2].zeta, 1.0);  // stable
}

TEST(LateralAirframe, RefusesAnUnphysicalInertia) {
  auto p = boeing747_approach_lateral();
  p.product_inertia_body_kg_m2 = 2.0 * p.yaw_inertia_body_kg_m2;
  try {
    p.validate();
    FAIL() << "no throw";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "product_inertia_body_kg_m2");
  }
  p = boeing747_approach_lateral();
  p.span_m = 0.0;
  EXPECT_THROW(p.validate(), ParameterError);
}

TEST(CoupledLateralAirframe, WeathercocksIntoACrosswindAndDriftsWithoutTheGround) {
  // Wings held level, a crosswind from the left: the sideslip dies out (the
  // fin turns the nose into the relative wind) and the aircraft drifts
  // downwind, to the right.
  CoupledLateralAirframe a({}, kSample_s);
  const double vg = 5.0;
  for (int n = 0; n < 1200; ++n) a.step({0.0, vg});
  EXPECT_NEAR(a.sideslip_rad(), 0.0, 2e-3);
  EXPECT_LT(a.heading_rad(), 0.0);  // turned left, into the wind
  EXPECT_GT(a.lateral_m(), 10.0);
  EXPECT_NEAR(a.bank_rad(), 0.0, 1e-2);
}

TEST(CoupledLateralAirframe, TheCouplerBoundsTheBankAndItsRate) {
  CoupledLateralAirframe a({}, kSample_s);
  const auto& p = a.params();
  double fastest = 0.0, prev = 0.0;
  for (int n = 0; n < 400; ++n) {
    a.step({40.0 * kDegree_rad, 0.0});
    const double c = a.state()[CoupledLateralAirframe::kBankCommand];
    fastest = std::max(fastest, (c - prev) / kSample_s);
    prev = c;
  }
  EXPECT_NEAR(a.state()[CoupledLateralAirframe::kBankCommand], p.bank_cmd_limit_rad, 1e-9);
  // The bank hold has no integrator: held a little short of its command in
  // the turn (the roll moments of yaw rate and sideslip), never beyond it.
  EXPECT_LT(a.bank_rad(), p.bank_cmd_limit_rad);
  EXPECT_GT(a.bank_rad(), 0.9 * p.bank_cmd_limit_rad);
  EXPECT_LE(fastest, p.bank_cmd_rate_limit_rad_s * (1.0 + 1e-9));
  EXPECT_GT(fastest, 0.99 * p.bank_cmd_rate_limit_rad_s);
  EXPECT_LE(std::abs(a.state()[CoupledLateralAirframe::kAileron]), p.aileron_limit_rad + 1e-12);
}

TEST(CoupledLateralAirframe, LinearizedIsTheSimulationForASmallInput) {
  CoupledLateralAirframe a({}, kSample_s);
  const auto s = a.linearize();
  // ẋ = A x + B u at a small state and input against derivative() itself.
  CoupledLateralAirframe::State x;
  for (int i = 0; i < CoupledLateralAirframe::kStates; ++i) x[i] = 1e-5 * std::sin(1.0 + i);
  const CoupledLateralAirframe::Input in{2e-5, -3e-5};
  const Eigen::VectorXd lin = s.a * x + s.b * Eigen::Vector2d(in.bank_cmd_rad, in.gust_v_m_s);
  const Eigen::VectorXd nonlin = a.derivative(x, in);
  EXPECT_LT((lin - nonlin).cwiseAbs().maxCoeff(), 1e-9 * nonlin.cwiseAbs().maxCoeff() + 1e-15);
  // Two integrators (heading, lateral position), every other root stable.
  int still = 0;
  for (const auto& r : s.poles()) {
    if (std::abs(r) < 1e-6) ++still;
    else EXPECT_LT(r.real(), 0.0);
  }
  EXPECT_EQ(still, 2);
}

TEST(LateralPlant, TurnsAtGTimesTheBankOverTheSpeed) {
  LateralPlant p({}, kSample_s);
  const double phi = 0.02;
  for (int n = 0; n < 400; ++n) p.step(phi);  // 20 s: 20 bank time constants
  EXPECT_NEAR(p.bank_rad(), phi, 1e-9);
  const double psi0 = p.heading_rad();
  p.step(phi);
  EXPECT_NEAR((p.heading_rad() - psi0) / kSample_s, kStandardGravity_m_s2 * phi / p.params().airspeed_m_s, 1e-9);
  LateralPlant drift({}, kSample_s);
  for (int n = 0; n < 20; ++n) drift.step(0.0, 3.0);
  EXPECT_NEAR(drift.lateral_m(), 3.0 * 20 * kSample_s, 1e-12);  // the air mass carries it
  EXPECT_THROW(LateralPlant({0.0, 70.0}, kSample_s), ParameterError);
}

// The ground's lateral law closing the loop on an aircraft in a crosswind:
// the deviation goes to zero and the aircraft crabs, ψ = −vg / U.
template <class Plant, class Step>
void holds_the_course_in_a_crosswind(Plant& plant, Step&& step, double airspeed_m_s, double offset_m) {
  GroundController ground(ClosedLoop::Params{}.lateral());
  plant.reset();
  typename Plant::State x = Plant::State::Zero();
  x[Plant::kY] = offset_m;
  plant.reset(x);
  ground.reset(offset_m);
  const double vg = 15.0 * kKnot_m_s;
  for (int n = 0; n < 6000; ++n) step(plant, ground.step(plant.lateral_m(), 0.0).pitch_cmd_rad, vg);
  EXPECT_NEAR(plant.lateral_m(), 0.0, 0.05);
  EXPECT_NEAR(plant.heading_rad(), -vg / airspeed_m_s, 2e-3);
  EXPECT_NEAR(plant.bank_rad(), 0.0, 1e-3);
}

TEST(LateralLoop, ThePaperCounterpartHoldsTheCourseCrabbedIntoTheWind) {
  LateralPlant plant({}, kSample_s);
  holds_the_course_in_a_crosswind(
      plant, [](LateralPlant& p, double cmd, double vg) { p.step(cmd, vg); }, plant.params().airspeed_m_s, 30.0);
}

TEST(LateralLoop, The747HoldsTheCourseCrabbedIntoTheWind) {
  CoupledLateralAirframe plant({}, kSample_s);
  holds_the_course_in_a_crosswind(
      plant, [](CoupledLateralAirframe& p, double cmd, double vg) { p.step({cmd, vg}); },
      plant.params().airframe.flight.airspeed_m_s, 30.0);
}

TEST(LateralLoop, IsStableWithMarginsForBothPlants) {
  for (const char* model : {"paper", "b747-approach"}) {
    ClosedLoop::Params p;
    p.airframe.model = model;
    const auto f = loop_figures(p, 4000, LoopAxis::kLateral);
    EXPECT_TRUE(f.stable) << model;
    EXPECT_GT(f.gain_margin_db, 6.0) << model;
    // The default gains are the paper counterpart's optimum (PM 56°); the
    // 747's own are in deploy/config/b747-approach.toml.
    EXPECT_GT(f.phase_margin_deg, std::string(model) == "paper" ? 55.0 : 40.0) << model;
    // The sweep of the loop as it runs agrees with the linearisation.
    for (double w : {0.05, 0.2, 1.0}) {
      const auto exact = linearize(p, LoopCut::kClosed, LoopAxis::kLateral).response(w);
      const auto swept = sweep_response(p, LoopCut::kClosed, w, 200.0, 10, LoopAxis::kLateral);
      EXPECT_LT(std::abs(swept - exact), 1e-3 * std::abs(exact)) << model << " at " << w;
    }
  }
}

TEST(LateralLoop, APitchOnlyDataSetRefusesTheLateralAxisNamingIt) {
  AirframeChoice c;
  c.model = "b747-cr2144-fc2";
  EXPECT_FALSE(c.has_lateral());
  try {
    (void)c.coupled_lateral();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("b747-cr2144-fc2"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("b747-approach"), std::string::npos);
  }
  ClosedLoop::Params p;
  p.airframe.model = "b747-cr2144-fc2";
  EXPECT_THROW((void)linearize(p, LoopCut::kClosed, LoopAxis::kLateral), std::invalid_argument);
}

TEST(LateralLoop, AHeavier747FliesFasterThroughTheSameLateralSet) {
  AirframeChoice c;
  c.model = "b747-approach";
  c.mass_scale = 1.21;
  const auto heavy = c.coupled_lateral().airframe;
  const auto nominal = boeing747_approach_lateral();
  EXPECT_DOUBLE_EQ(heavy.flight.airspeed_m_s, nominal.flight.airspeed_m_s * 1.1);
  EXPECT_DOUBLE_EQ(heavy.flight.mass_kg, nominal.flight.mass_kg * 1.21);
  EXPECT_DOUBLE_EQ(heavy.roll_inertia_body_kg_m2, nominal.roll_inertia_body_kg_m2 * 1.21);
  EXPECT_EQ(heavy.derivatives, nominal.derivatives);
}

TEST(LateralCost, ALawWithoutPositionStiffnessTracksAStepButDriftsDownwind) {
  // On the double integrator a derivative kick alone moves the aircraft by
  // the step; only the crosswind term of the lateral cost tells that law
  // from one that holds the course.
  ClosedLoop::Params p;
  auto soft = p;
  soft.lateral_ground.controller.kp = 1e-4;
  const std::size_t n = 2401;  // 120 s
  const auto step = step_response(soft, LoopAxis::kLateral, 1.0, n);
  EXPECT_NEAR(step.back(), 1.0, 0.05);
  const auto firm = crosswind_response(p, 1.0, n);
  const auto drift = crosswind_response(soft, 1.0, n);
  EXPECT_GT(std::abs(drift.back()), 10.0 * std::abs(firm.back()));
  EXPECT_GT(std::abs(drift.back()), 1.0);
  CostSettings cs;
  cs.horizon_s = 120.0;
  EXPECT_GT(lateral_cost(soft, cs), 3.0 * lateral_cost(p, cs));
}

TEST(LateralOptimum, HoldsItsConstraintsAndLowersTheCost) {
  ClosedLoop::Params start;
  auto& c = start.lateral_ground.controller;
  c.k0_rad_per_m = 0.0005, c.kp = 1.0, c.kd_s = 30.0;
  CostSettings cs;
  cs.horizon_s = 120.0;
  ConstraintSettings s;
  s.axis = LoopAxis::kLateral;
  s.variables = {Gain::kK0, Gain::kKP, Gain::kKD};
  s.min_gain_margin_db = 10.0;
  s.min_phase_margin_deg = 45.0;
  s.max_overshoot_pct = 15.0;
  s.max_evaluations = 400;
  const auto r = constrained_optimum(start, [&](const ClosedLoop::Params& p) { return lateral_cost(p, cs); }, s);
  ASSERT_TRUE(r.feasible) << r.status;
  EXPECT_GE(r.figures.gain_margin_db, 10.0 - 1e-3);
  EXPECT_GE(r.figures.phase_margin_deg, 45.0 - 1e-3);
  EXPECT_LE(r.step.overshoot_pct, 15.0 + 1e-3);
  EXPECT_LT(r.cost, lateral_cost(start, cs));
  // The pitch axis's gains are not touched.
  EXPECT_EQ(r.params.ground, start.ground);
  // The figures are the lateral loop's.
  EXPECT_DOUBLE_EQ(r.figures.phase_margin_deg, loop_figures(r.params, 1000, LoopAxis::kLateral).phase_margin_deg);
}

}  // namespace
}  // namespace als
