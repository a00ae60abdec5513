// The airframe builder against published modes, the dimensional forms
// against the header's equations, the inner loops' linearisation against
// their simulation, and the airframe flown as the loop's world.
#include <cmath>

#include <gtest/gtest.h>

#include "als/airframe/airframe_data.hpp"
#include "als/airframe/coupled_airframe.hpp"
#include "als/analysis/linear_loop.hpp"
#include "als/blocks/parameter_error.hpp"
#include "als/blocks/rk4.hpp"
#include "als/loop/airframe_choice.hpp"
#include "als/loop/closed_loop.hpp"

namespace als {
namespace {

double round_to(double v, int digits) {
  const double f = std::pow(10.0, digits);
  return std::round(v * f) / f;
}

TEST(LongitudinalAirframe, Cr2144FlightCondition2GivesItsPublishedModes) {
  // Heffley & Jewell's 747 at flight condition 2 as Caughey tabulates it,
  // and the modes he gives for it: short period 0.882 rad/s, ζ 0.625;
  // phugoid 0.134 rad/s, ζ 0.013 (to the digits published).
  const auto modes = longitudinal_modes(longitudinal_model(boeing747_cr2144_fc2()));
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_EQ(modes[0].name, "short-period");
  EXPECT_DOUBLE_EQ(round_to(modes[0].wn_rad_s, 3), 0.882);
  EXPECT_DOUBLE_EQ(round_to(modes[0].zeta, 3), 0.625);
  EXPECT_EQ(modes[1].name, "phugoid");
  EXPECT_DOUBLE_EQ(round_to(modes[1].wn_rad_s, 3), 0.134);
  EXPECT_DOUBLE_EQ(round_to(modes[1].zeta, 3), 0.013);
}

TEST(LongitudinalAirframe, DimensionalDerivativesFollowTheHeader) {
  const auto p = boeing747_approach();
  const auto d = dimensional_derivatives(p);
  const auto& f = p.flight;
  const double qS = 0.5 * f.density_kg_m3 * f.airspeed_m_s * f.airspeed_m_s * f.wing_area_m2;
  EXPECT_DOUBLE_EQ(d.zw, -(5.67 + 0.263) * qS / (f.mass_kg * f.airspeed_m_s));
  EXPECT_DOUBLE_EQ(d.mq, -21.4 * f.chord_m * qS * f.chord_m / (2.0 * f.pitch_inertia_kg_m2 * f.airspeed_m_s));
  EXPECT_DOUBLE_EQ(d.m_elevator, -1.40 * qS * f.chord_m / f.pitch_inertia_kg_m2);
  // Level flight: ḣ = U θ − w.
  const auto s = longitudinal_model(p);
  EXPECT_DOUBLE_EQ(s.a(4, 3), f.airspeed_m_s);
  EXPECT_DOUBLE_EQ(s.a(4, 1), -1.0);
  EXPECT_DOUBLE_EQ(s.a(4, 0), 0.0);
}

TEST(LongitudinalAirframe, The747InApproachIsStableWithTwoModes) {
  const auto modes = longitudinal_modes(longitudinal_model(boeing747_approach()));
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_GT(modes[0].wn_rad_s, 0.5);
  EXPECT_GT(modes[0].zeta, 0.3);
  EXPECT_LT(modes[1].wn_rad_s, 0.3);
  EXPECT_GT(modes[1].zeta, 0.0);
}

TEST(LongitudinalAirframe, ValidateNamesTheField) {
  auto p = boeing747_approach();
  p.flight.airspeed_m_s = -1.0;
  try {
    p.validate();
    FAIL() << "accepted a negative airspeed";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "flight.airspeed_m_s");
  }
  p = boeing747_approach();
  p.derivatives.cm_q = std::nan("");
  EXPECT_THROW(p.validate(), ParameterError);
}

TEST(LongitudinalAirframe, AnotherWeightAndCgMoveTheDerivativesAsTheHeaderSays) {
  const auto p = boeing747_approach();
  const auto q = with_weight_and_cg(p, 1.21, 0.08);
  EXPECT_DOUBLE_EQ(q.flight.mass_kg, 1.21 * p.flight.mass_kg);
  EXPECT_DOUBLE_EQ(q.flight.pitch_inertia_kg_m2, 1.21 * p.flight.pitch_inertia_kg_m2);
  EXPECT_DOUBLE_EQ(q.flight.airspeed_m_s, 1.1 * p.flight.airspeed_m_s) << "U ∝ √m at the same CL";
  EXPECT_DOUBLE_EQ(q.derivatives.cm_alpha, -1.45 + 5.67 * 0.08);
  EXPECT_DOUBLE_EQ(q.derivatives.cm_q, -21.4 + 5.65 * 0.08);
  EXPECT_DOUBLE_EQ(q.derivatives.cm_elevator, -1.40 + 0.36 * 0.08);
  EXPECT_EQ(q.derivatives.cl_alpha, p.derivatives.cl_alpha);
  EXPECT_EQ(q.derivatives.cl, p.derivatives.cl) << "the same lift coefficient";
  // The same CL at √s times U: the lift is s times the weight's share again.
  const auto qbar_s = [](const LongitudinalAirframeParams& a) {
    return 0.5 * a.flight.density_kg_m3 * a.flight.airspeed_m_s * a.flight.airspeed_m_s * a.flight.wing_area_m2;
  };
  EXPECT_NEAR(qbar_s(q) / q.flight.mass_kg, qbar_s(p) / p.flight.mass_kg, 1e-9);
  // An aft c.g. is less stable: the short period slows; the heavier one's
  // phugoid is slower still (ωp ≈ √2 g / U).
  const auto m0 = longitudinal_modes(longitudinal_model(p));
  const auto m1 = longitudinal_modes(longitudinal_model(with_weight_and_cg(p, 1.0, 0.08)));
  const auto m2 = longitudinal_modes(longitudinal_model(with_weight_and_cg(p, 1.21, 0.0)));
  EXPECT_LT(m1[0].wn_rad_s, m0[0].wn_rad_s);
  EXPECT_LT(m2[1].wn_rad_s, m0[1].wn_rad_s);
  EXPECT_EQ(with_weight_and_cg(p, 1.0, 0.0), p) << "the data set itself, bit for bit";
  EXPECT_THROW(with_weight_and_cg(p, 2.0, 0.0), ParameterError);
  EXPECT_THROW(with_weight_and_cg(p, 1.0, -0.3), ParameterError);
  // Chosen so: the inner loops fly the dispersed airframe.
  AirframeChoice c;
  c.model = "b747-approach";
  c.mass_scale = 1.21;
  c.cg_shift_mac = 0.08;
  EXPECT_EQ(c.coupled().airframe, q);
}

TEST(AirframeData, FindsEachSetByName) {
  for (const auto& s : airframe_data_sets()) {
    const auto found = find_airframe(s.name);
    ASSERT_TRUE(found.has_value()) << s.name;
    EXPECT_EQ(found->longitudinal, s.longitudinal);
  }
  EXPECT_FALSE(find_airframe("b52").has_value());
}

TEST(CoupledAirframe, HoldsAirspeedAndClimbsAtUTimesThePitchCommand) {
  // With the autothrottle holding airspeed, α returns to trim and γ = θ: the
  // ground sees ḣ / θc = U at DC, the paper's structure with G = U.
  CoupledAirframe plant(CoupledAirframeParams{}, 0.05);
  const auto s = plant.linearize();
  for (const auto& p : s.poles()) EXPECT_LE(p.real(), 1e-9) << p;
  const double U = plant.params().airframe.flight.airspeed_m_s;
  const auto hdot = s.output_index("hdot_m_s"), airspeed = s.output_index("airspeed_m_s");
  const auto cmd = s.input_index("pitch_cmd_rad");
  // (DC itself is singular: h integrates ḣ; 1e-7 rad/s is a 2-year period.)
  EXPECT_NEAR(std::abs(s.response(hdot, cmd, 1e-7)) / U, 1.0, 1e-4);
  EXPECT_LT(std::abs(s.response(airspeed, cmd, 1e-7)), 1e-3);
}

TEST(CoupledAirframe, WithoutTheAutothrottleAClimbCostsAirspeed) {
  CoupledAirframeParams p;
  p.autothrottle = false;
  CoupledAirframe plant(p, 0.05);
  const auto s = plant.linearize();
  const auto airspeed = s.output_index("airspeed_m_s"), cmd = s.input_index("pitch_cmd_rad");
  // At fixed thrust a steady climb trades speed: u/θc is negative at DC.
  EXPECT_LT(s.response(airspeed, cmd, 1e-7).real(), -1.0);
}

TEST(CoupledAirframe, SimulationOfASmallCommandFollowsTheLinearModel) {
  // A small step (limits inactive): step() and the linearised system,
  // both by RK4 at Δt, agree to rounding.
  CoupledAirframe plant(CoupledAirframeParams{}, 0.05);
  const auto s = plant.linearize();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(CoupledAirframe::kStates);
  const double cmd = 0.1 * kDegree_rad;  // below ṙ τc: the coupler's rate limit stays out
  for (int n = 0; n < 600; ++n) {
    plant.step({cmd, 0.0, 0.0});
    x = rk4_step(x, 0.05, [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(s.a * v + s.b.col(0) * cmd); });
  }
  EXPECT_NEAR(plant.altitude_m(), x[CoupledAirframe::kH], 1e-6 * std::abs(x[CoupledAirframe::kH]));
  EXPECT_GT(plant.altitude_m(), 0.0);
}

TEST(CoupledAirframe, TheCouplerBoundsTheCommandAndItsRate) {
  CoupledAirframeParams p;
  CoupledAirframe plant(p, 0.05);
  double previous = 0.0, worst_rate = 0.0, worst = 0.0;
  for (int n = 0; n < 800; ++n) {
    plant.step({n < 400 ? 0.5 : -0.5, 0.0, 0.0});  // ±29°: beyond the coupler's ±10°
    const double c = plant.pitch_cmd_rad();
    worst = std::max(worst, std::abs(c));
    worst_rate = std::max(worst_rate, std::abs(c - previous) / 0.05);
    previous = c;
  }
  EXPECT_LE(worst, p.pitch_cmd_limit_rad + 1e-12);
  EXPECT_GT(worst, 0.999 * p.pitch_cmd_limit_rad);
  EXPECT_LE(worst_rate, p.pitch_cmd_rate_limit_rad_s * (1.0 + 1e-9));
  EXPECT_GT(worst_rate, 0.99 * p.pitch_cmd_rate_limit_rad_s);
  EXPECT_NEAR(plant.pitch_rad(), -p.pitch_cmd_limit_rad, 0.2 * kDegree_rad);  // and the aircraft follows it
}

TEST(CoupledAirframe, LargeCommandsMeetTheElevatorLimits) {
  CoupledAirframeParams p;
  p.pitch_cmd_limit_rad = 0.7;  // a coupler that passes what the elevator cannot fly
  p.pitch_cmd_rate_limit_rad_s = 1.0;
  CoupledAirframe plant(p, 0.05);
  double previous = 0.0, worst_rate = 0.0, worst = 0.0;
  for (int n = 0; n < 400; ++n) {
    plant.step({n < 200 ? 0.5 : -0.5, 0.0, 0.0});
    const double e = plant.state()[CoupledAirframe::kElevator];
    worst = std::max(worst, std::abs(e));
    worst_rate = std::max(worst_rate, std::abs(e - previous) / 0.05);
    previous = e;
  }
  EXPECT_LE(worst, p.elevator_limit_rad + 1e-12);
  EXPECT_LE(worst_rate, p.elevator_rate_limit_rad_s * (1.0 + 1e-9));
  EXPECT_GT(worst, 0.9 * p.elevator_limit_rad);  // the command did reach the limit
}

TEST(CoupledAirframe, AGustActsOnTheAirRelativeVelocity) {
  // A steady headwind step (ug < 0): the autothrottle brings the airspeed
  // back to trim, so the ground speed drops by the wind.
  CoupledAirframe plant(CoupledAirframeParams{}, 0.05);
  for (int n = 0; n < 4000; ++n) plant.step({0.0, -5.0, 0.0});
  EXPECT_NEAR(plant.airspeed_m_s(), 0.0, 0.05);
  EXPECT_NEAR(plant.state()[CoupledAirframe::kU], -5.0, 0.05);
}

TEST(CoupledAirframe, ValidateRefusesATrimThrustAboveTheMaximum) {
  CoupledAirframeParams p;
  p.thrust_max_n = 1000.0;
  try {
    p.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "thrust_max_n");
  }
}

}  // namespace
}  // namespace als

namespace als {
namespace {

SimulatedAircraftParams b747_world() {
  SimulatedAircraftParams p;
  p.airframe.model = "b747-approach";
  p.initial_altitude_m = 100.0;
  return p;
}

TEST(AirframeWorld, FliesTrimWithNoCommandAndNoAir) {
  SimulatedAircraft world(b747_world());
  ASSERT_NE(world.airframe(), nullptr);
  for (int n = 0; n < 400; ++n) {
    const auto m = world.measure();
    EXPECT_DOUBLE_EQ(m.altitude_m, 100.0);
    world.fly(0.0);
  }
  EXPECT_DOUBLE_EQ(world.climb_rate_m_s(), 0.0);
}

TEST(AirframeWorld, APitchCommandClimbsAtUTimesIt) {
  SimulatedAircraft world(b747_world());
  const double cmd = 2.0 * kDegree_rad;
  for (int n = 0; n < 1200; ++n) world.fly(cmd);  // 60 s: the pitch loop settled
  const double U = world.airframe()->params().airframe.flight.airspeed_m_s;
  EXPECT_NEAR(world.climb_rate_m_s() / (U * cmd), 1.0, 0.02);
}

TEST(AirframeWorld, DrydenGustsFollowTheSeedAndMoveTheAircraft) {
  auto p = b747_world();
  p.turbulence_enabled = true;
  SimulatedAircraft a(p), b(p);
  p.seed = 2;
  SimulatedAircraft c(p);
  double spread = 0.0, differ = 0.0;
  for (int n = 0; n < 1200; ++n) {
    a.fly(0.0), b.fly(0.0), c.fly(0.0);
    ASSERT_EQ(a.altitude_m(), b.altitude_m());
    spread = std::max(spread, std::abs(a.altitude_m() - 100.0));
    differ = std::max(differ, std::abs(a.altitude_m() - c.altitude_m()));
  }
  EXPECT_GT(spread, 0.1);
  EXPECT_GT(differ, 0.1);
  EXPECT_EQ(a.turbulence(), 0.0);  // the paper's input turbulence stays off
}

TEST(AirframeWorld, AHeadwindShearTakesAirspeedOnTheWayDown) {
  // The same descent with and without the shear: the headwind drops on the
  // way down, and the airspeed with it, until the autothrottle wins it back.
  auto calm = b747_world();
  calm.initial_altitude_m = 60.0;
  auto shear = calm;
  shear.airframe.wind = "shear";
  shear.airframe.wind_m_s = 10.0;
  SimulatedAircraft a(calm), b(shear);
  double deficit = 0.0;
  for (int n = 0; n < 300; ++n) {
    a.fly(-3.0 * kDegree_rad), b.fly(-3.0 * kDegree_rad);
    deficit = std::max(deficit, a.airframe()->airspeed_m_s() - b.airframe()->airspeed_m_s());
  }
  EXPECT_GT(deficit, 0.1);
}

TEST(AirframeWorld, AHeadwindStartsTrimmedInTheAirMass) {
  // A steady logarithmic headwind: the aircraft starts at trim airspeed, its
  // ground speed less by the wind, and stays there level with no command.
  auto p = b747_world();
  p.airframe.wind = "logarithmic";
  p.airframe.wind_m_s = 10.0;
  SimulatedAircraft world(p);
  const double w = WindProfile(p.airframe.wind_profile()).headwind_m_s(100.0);
  EXPECT_DOUBLE_EQ(world.airframe()->state()[CoupledAirframe::kU], -w);
  for (int n = 0; n < 400; ++n) world.fly(0.0);
  EXPECT_NEAR(world.airframe()->airspeed_m_s(), 0.0, 1e-9);
  EXPECT_NEAR(world.altitude_m(), 100.0, 1e-9);
}

TEST(AirframeWorld, LanesRefuseAnAirframe) {
  EXPECT_THROW(SimulatedAircraftT<BatchScalar>{b747_world()}, std::invalid_argument);
}

TEST(AirframeLoop, TheLinearisedLoopMatchesItsSimulation) {
  // The ground's loop around the 747 (K0 scaled by G ≈ U): linear inside
  // the limits, so a small step's simulation and the linear model agree.
  ClosedLoop::Params p;
  p.airframe.model = "b747-approach";
  p.ground.controller.k0_rad_per_m = 0.004;
  p.reference.kind = Reference::Kind::kStep;
  p.reference.step_height_m = 0.05;
  const auto T = linearize(p, LoopCut::kClosed);
  EXPECT_LT(T.spectral_radius(), 1.0);
  ClosedLoop loop(p);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(T.A.rows());
  double worst = 0.0;
  for (int n = 0; n < 1200; ++n) {
    const auto s = loop.step();
    const double y = (T.C * x)(0) + T.D * 0.05;
    x = T.A * x + T.B * 0.05;
    worst = std::max(worst, std::abs(s.altitude_m - y));
  }
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace als
