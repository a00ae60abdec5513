// als-study aircraft: an aircraft model as the ground's loop sees it: the
// airframe's linear model (A, B, C, D with the signal names), its modes, and
// the airframe with its autopilot's inner loops (pitch-attitude hold,
// elevator actuator, autothrottle) linearised about trim; or the paper's
// third-order plant (--model paper). Both axes: "lateral" holds the
// lateral-directional model, its modes (roll, Dutch roll, spiral) and the
// lateral inner loops (bank hold, yaw damper), or the paper plant's lateral
// counterpart.

#include <cstdio>
#include <memory>

#include "als/airframe/airframe_data.hpp"
#include "als/airframe/coupled_airframe.hpp"
#include "als/airframe/coupled_lateral_airframe.hpp"
#include "als/analysis/frequency_response.hpp"
#include "als/blocks/random.hpp"
#include "als/io/text_file.hpp"
#include "als/loop/closed_loop.hpp"
#include "study.hpp"

namespace als::study {
namespace {

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  auto rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    auto row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json state_space_json(const StateSpace& s) {
  return {{"states", s.states}, {"inputs", s.inputs}, {"outputs", s.outputs}, {"A", matrix_json(s.a)},
          {"B", matrix_json(s.b)}, {"C", matrix_json(s.c)},  {"D", matrix_json(s.d)}};
}

nlohmann::json roots_json(const std::vector<std::complex<double>>& roots) {
  auto out = nlohmann::json::array();
  for (const auto& r : roots) out.push_back({{"re", r.real()}, {"im", r.imag()}});
  return out;
}

nlohmann::json modes_json(const std::vector<Mode>& modes) {
  auto out = nlohmann::json::array();
  for (const auto& m : modes) {
    nlohmann::json j{{"name", m.name}, {"wn_rad_s", m.wn_rad_s}, {"zeta", m.zeta}, {"roots", roots_json(m.roots)}};
    if (m.roots.size() == 2 && m.roots[0].imag() > 0.0) j["period_s"] = 2.0 * 3.14159265358979323846 / m.roots[0].imag();
    out.push_back(j);
  }
  return out;
}

// The paper's plant, eq 1: x = [z, ż, z̈], input δc + w.
StateSpace paper_plant(const AircraftModelParams& p) {
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(3, 3);
  s.a(0, 1) = 1.0;
  s.a(1, 2) = 1.0;
  s.a(2, 1) = -1.0 / (p.tau1_s * p.tau2_s);
  s.a(2, 2) = -(p.tau1_s + p.tau2_s) / (p.tau1_s * p.tau2_s);
  s.b = Eigen::MatrixXd::Zero(3, 1);
  s.b(2, 0) = p.gain_m_per_rad_s / (p.tau1_s * p.tau2_s);
  s.c = Eigen::MatrixXd::Identity(3, 3);
  s.d = Eigen::MatrixXd::Zero(3, 1);
  s.states = {"z_m", "zdot_m_s", "zddot_m_s2"};
  s.inputs = {"pitch_cmd_rad"};
  s.outputs = s.states;
  s.validate();
  return s;
}

// The paper plant's lateral counterpart (lateral_plant.hpp): x = [φ, ψ, y].
StateSpace paper_lateral_plant(const LateralPlantParams& p) {
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(3, 3);
  s.a(0, 0) = -1.0 / p.roll_lag_s;
  s.a(1, 0) = kStandardGravity_m_s2 / p.airspeed_m_s;
  s.a(2, 1) = p.airspeed_m_s;
  s.b = Eigen::MatrixXd::Zero(3, 2);
  s.b(0, 0) = 1.0 / p.roll_lag_s;
  s.b(2, 1) = 1.0;
  s.c = Eigen::MatrixXd::Identity(3, 3);
  s.d = Eigen::MatrixXd::Zero(3, 2);
  s.states = {"phi_rad", "psi_rad", "y_m"};
  s.inputs = {"bank_cmd_rad", "gust_v_m_s"};
  s.outputs = s.states;
  s.validate();
  return s;
}

nlohmann::json lateral_json(const AirframeData& data, const CoupledLateralAirframeParams& inner) {
  CoupledLateralAirframeParams cp = inner;
  cp.airframe = *data.lateral;
  const CoupledLateralAirframe plant(cp, 0.05);
  const auto& a = cp.airframe;
  const auto& k = a.derivatives;
  const auto d = dimensional_derivatives(a);
  const auto airframe = lateral_model(a);
  const auto loop = plant.linearize();
  return {{"span_m", a.span_m},
          {"inertias_body_kg_m2",
           {{"ixx", a.roll_inertia_body_kg_m2}, {"izz", a.yaw_inertia_body_kg_m2}, {"izx", a.product_inertia_body_kg_m2}}},
          {"body_alpha_rad", a.body_alpha_rad},
          {"inertias_stability_kg_m2", {{"ix", d.ix}, {"iz", d.iz}, {"izx", d.izx}}},
          {"derivatives",
           {{"cy_beta", k.cy_beta}, {"cy_p", k.cy_p}, {"cy_r", k.cy_r}, {"cy_aileron", k.cy_aileron},
            {"cy_rudder", k.cy_rudder}, {"cl_beta", k.cl_beta}, {"cl_p", k.cl_p}, {"cl_r", k.cl_r},
            {"cl_aileron", k.cl_aileron}, {"cl_rudder", k.cl_rudder}, {"cn_beta", k.cn_beta}, {"cn_p", k.cn_p},
            {"cn_r", k.cn_r}, {"cn_aileron", k.cn_aileron}, {"cn_rudder", k.cn_rudder}}},
          {"dimensional",
           {{"yv_1_s", d.yv}, {"yp_m_s", d.yp}, {"yr_m_s", d.yr}, {"y_aileron_m_s2", d.y_aileron},
            {"y_rudder_m_s2", d.y_rudder}, {"lv_1_m_s", d.lv}, {"lp_1_s", d.lp}, {"lr_1_s", d.lr},
            {"l_aileron_1_s2", d.l_aileron}, {"l_rudder_1_s2", d.l_rudder}, {"nv_1_m_s", d.nv}, {"np_1_s", d.np},
            {"nr_1_s", d.nr}, {"n_aileron_1_s2", d.n_aileron}, {"n_rudder_1_s2", d.n_rudder}}},
          {"airframe", state_space_json(airframe)},
          {"modes", modes_json(lateral_modes(airframe))},
          {"inner_loops",
           {{"bank_cmd_limit_rad", cp.bank_cmd_limit_rad}, {"bank_cmd_rate_limit_rad_s", cp.bank_cmd_rate_limit_rad_s},
            {"bank_cmd_lag_s", cp.bank_cmd_lag_s}, {"bank_gain", cp.bank_gain}, {"roll_rate_gain_s", cp.roll_rate_gain_s},
            {"aileron_lag_s", cp.aileron_lag_s}, {"aileron_limit_rad", cp.aileron_limit_rad},
            {"aileron_rate_limit_rad_s", cp.aileron_rate_limit_rad_s}, {"yaw_damper_gain_s", cp.yaw_damper_gain_s},
            {"yaw_damper_washout_s", cp.yaw_damper_washout_s}, {"rudder_lag_s", cp.rudder_lag_s},
            {"rudder_limit_rad", cp.rudder_limit_rad}, {"rudder_rate_limit_rad_s", cp.rudder_rate_limit_rad_s}}},
          {"ground_loop", state_space_json(loop)},
          {"ground_loop_poles", roots_json(loop.poles())},
          {"ground_loop_modes", modes_json(modes_of(loop.poles()))}};
}

nlohmann::json paper_json(const LoopConfig& c) {
  const auto& p = c.params.aircraft;
  const auto s = paper_plant(p);
  const auto& lp = c.params.airframe.lateral_plant;
  const auto lateral = paper_lateral_plant(lp);
  return {{"model", "paper"},
          {"description", "the paper's plant, eq 1: G / (s (1 + tau1 s)(1 + tau2 s))"},
          {"source", "Roemer (1990), eq 1; docs/model.md"},
          {"parameters", {{"gain_m_per_rad_s", p.gain_m_per_rad_s}, {"tau1_s", p.tau1_s}, {"tau2_s", p.tau2_s}}},
          {"airframe", state_space_json(s)},
          {"poles", roots_json(s.poles())},
          {"modes", modes_json(modes_of(s.poles()))},
          {"ground_gain_m_s_per_rad", p.gain_m_per_rad_s},
          {"lateral",
           {{"description", "the paper plant's lateral counterpart: g / (s^2 (1 + tau_phi s))"},
            {"parameters", {{"roll_lag_s", lp.roll_lag_s}, {"airspeed_m_s", lp.airspeed_m_s}}},
            {"ground_loop", state_space_json(lateral)},
            {"ground_loop_poles", roots_json(lateral.poles())}}}};
}

nlohmann::json airframe_json(const AirframeData& data, bool autothrottle, const CoupledLateralAirframeParams& lateral) {
  CoupledAirframeParams cp;
  cp.airframe = data.longitudinal;
  cp.autothrottle = autothrottle;
  const CoupledAirframe plant(cp, 0.05);
  const auto& f = data.longitudinal.flight;
  const auto& k = data.longitudinal.derivatives;
  const auto d = dimensional_derivatives(data.longitudinal);
  const auto airframe = longitudinal_model(data.longitudinal);
  const auto loop = plant.linearize();
  const auto hdot = loop.output_index("hdot_m_s"), cmd = loop.input_index("pitch_cmd_rad");
  nlohmann::json out{
      {"model", data.name},
      {"description", data.description},
      {"source", data.source},
      {"flight_condition",
       {{"airspeed_m_s", f.airspeed_m_s}, {"density_kg_m3", f.density_kg_m3}, {"mass_kg", f.mass_kg},
        {"pitch_inertia_kg_m2", f.pitch_inertia_kg_m2}, {"wing_area_m2", f.wing_area_m2}, {"chord_m", f.chord_m},
        {"flight_path_rad", f.flight_path_rad}, {"thrust_arm_m", f.thrust_arm_m},
        {"trim_thrust_n", trim_thrust_n(data.longitudinal)}}},
      {"derivatives",
       {{"cl", k.cl}, {"cd", k.cd}, {"cl_u", k.cl_u}, {"cd_u", k.cd_u}, {"cm_u", k.cm_u}, {"cl_alpha", k.cl_alpha},
        {"cd_alpha", k.cd_alpha}, {"cm_alpha", k.cm_alpha}, {"cl_alpha_dot", k.cl_alpha_dot},
        {"cm_alpha_dot", k.cm_alpha_dot}, {"cl_q", k.cl_q}, {"cm_q", k.cm_q}, {"cl_elevator", k.cl_elevator},
        {"cm_elevator", k.cm_elevator}}},
      {"dimensional",
       {{"xu_1_s", d.xu}, {"xw_1_s", d.xw}, {"zu_1_s", d.zu}, {"zw_1_s", d.zw}, {"zw_dot", d.zw_dot},
        {"zq_m_s", d.zq}, {"mu_1_m_s", d.mu}, {"mw_1_m_s", d.mw}, {"mw_dot_1_m", d.mw_dot}, {"mq_1_s", d.mq},
        {"z_elevator_m_s2", d.z_elevator}, {"m_elevator_1_s2", d.m_elevator}, {"x_thrust_1_kg", d.x_thrust},
        {"m_thrust_1_kg_m", d.m_thrust}}},
      {"airframe", state_space_json(airframe)},
      {"modes", modes_json(longitudinal_modes(airframe))},
      {"inner_loops",
       {{"pitch_cmd_limit_rad", cp.pitch_cmd_limit_rad}, {"pitch_cmd_rate_limit_rad_s", cp.pitch_cmd_rate_limit_rad_s},
        {"pitch_cmd_lag_s", cp.pitch_cmd_lag_s}, {"pitch_gain", cp.pitch_gain}, {"pitch_rate_gain_s", cp.pitch_rate_gain_s},
        {"pitch_integral_gain_1_s", cp.pitch_integral_gain_1_s}, {"elevator_lag_s", cp.elevator_lag_s},
        {"elevator_limit_rad", cp.elevator_limit_rad}, {"elevator_rate_limit_rad_s", cp.elevator_rate_limit_rad_s},
        {"autothrottle", cp.autothrottle}, {"speed_gain_1_s", cp.speed_gain_1_s},
        {"speed_integral_gain_1_s2", cp.speed_integral_gain_1_s2}, {"engine_lag_s", cp.engine_lag_s},
        {"thrust_idle_n", cp.thrust_idle_n}, {"thrust_max_n", cp.thrust_max_n}}},
      {"ground_loop", state_space_json(loop)},
      {"ground_loop_poles", roots_json(loop.poles())},
      {"ground_loop_modes", modes_json(modes_of(loop.poles()))},
      // ḣ per pitch command at DC: the paper's G for this aircraft.
      {"ground_gain_m_s_per_rad", std::abs(loop.response(hdot, cmd, 1e-6))}};
  if (data.lateral) out["lateral"] = lateral_json(data, lateral);
  return out;
}

// The loop's figures over aircraft whose every longitudinal derivative is
// scaled by its own factor drawn uniformly in [1 − d, 1 + d]: the worst
// margins over the draws, and the draw that gave each.
nlohmann::json robustness_json(ClosedLoop::Params p, std::uint64_t draws, double d, std::uint64_t seed) {
  const auto nominal = find_airframe(p.airframe.model)->longitudinal.derivatives;
  auto figures = [&](const LongitudinalDerivatives& k) {
    p.airframe.derivatives = k;
    return loop_figures(p);
  };
  const auto at_nominal = figures(nominal);
  Xoshiro256ss rng(seed);
  std::uint64_t stable = 0;
  double worst_gm = 1e300, worst_pm = 1e300, worst_radius = 0.0;
  nlohmann::json worst_gm_draw, worst_pm_draw;
  for (std::uint64_t n = 0; n < draws; ++n) {
    auto k = nominal;
    nlohmann::json factors;
    for (auto* c : {&k.cl, &k.cd, &k.cl_u, &k.cd_u, &k.cm_u, &k.cl_alpha, &k.cd_alpha, &k.cm_alpha, &k.cl_alpha_dot,
                    &k.cm_alpha_dot, &k.cl_q, &k.cm_q, &k.cl_elevator, &k.cm_elevator}) {
      const double f = 1.0 - d + 2.0 * d * rng.uniform();
      *c *= f;
      factors.push_back(f);
    }
    const auto fig = figures(k);
    worst_radius = std::max(worst_radius, fig.spectral_radius);
    if (!fig.stable) continue;
    ++stable;
    if (fig.gain_margin_db < worst_gm) worst_gm = fig.gain_margin_db, worst_gm_draw = {{"draw", n}, {"factors", factors}};
    if (fig.phase_margin_deg < worst_pm) worst_pm = fig.phase_margin_deg, worst_pm_draw = {{"draw", n}, {"factors", factors}};
  }
  return {{"draws", draws},
          {"dispersion", d},
          {"seed", seed},
          {"factor_order", {"cl", "cd", "cl_u", "cd_u", "cm_u", "cl_alpha", "cd_alpha", "cm_alpha", "cl_alpha_dot",
                            "cm_alpha_dot", "cl_q", "cm_q", "cl_elevator", "cm_elevator"}},
          {"nominal", figures_json(at_nominal)},
          {"stable_draws", stable},
          {"worst_spectral_radius", worst_radius},
          {"worst_gain_margin_db", stable ? worst_gm : std::nan("")},
          {"worst_gain_margin_draw", worst_gm_draw},
          {"worst_phase_margin_deg", stable ? worst_pm : std::nan("")},
          {"worst_phase_margin_draw", worst_pm_draw}};
}

void print_aircraft(const nlohmann::json& j) {
  std::printf("%s: %s\n", j["model"].get<std::string>().c_str(), j["description"].get<std::string>().c_str());
  std::printf("source: %s\n", j["source"].get<std::string>().c_str());
  std::printf("%-22s %12s %8s %10s\n", "mode", "wn [rad/s]", "zeta", "period [s]");
  for (const auto& m : j["modes"]) {
    char period[32] = "-";
    if (m.contains("period_s")) std::snprintf(period, sizeof period, "%.2f", m["period_s"].get<double>());
    std::printf("%-22s %12.4f %8.4f %10s\n", m["name"].get<std::string>().c_str(), m["wn_rad_s"].get<double>(),
                m["zeta"].get<double>(), period);
  }
  std::printf("climb rate per pitch command at DC: %.2f m/s per rad\n", j["ground_gain_m_s_per_rad"].get<double>());
  if (j.contains("lateral") && j["lateral"].contains("modes"))
    for (const auto& m : j["lateral"]["modes"]) {
      char period[32] = "-";
      if (m.contains("period_s")) std::snprintf(period, sizeof period, "%.2f", m["period_s"].get<double>());
      std::printf("%-22s %12.4f %8.4f %10s\n", m["name"].get<std::string>().c_str(), m["wn_rad_s"].get<double>(),
                  m["zeta"].get<double>(), period);
    }
  if (!j.contains("robustness")) return;
  const auto& r = j["robustness"];
  std::printf("the ground's loop over %llu aircraft, every derivative within +-%.0f %%: %llu stable, worst largest "
              "|pole| %.4f\n",
              static_cast<unsigned long long>(r["draws"].get<std::uint64_t>()), 100.0 * r["dispersion"].get<double>(),
              static_cast<unsigned long long>(r["stable_draws"].get<std::uint64_t>()),
              r["worst_spectral_radius"].get<double>());
  if (r["stable_draws"].get<std::uint64_t>() > 0)
    std::printf("  open-loop gain margin: nominal %.2f dB, worst %.2f dB; phase margin: nominal %.1f deg, worst %.1f deg\n",
                r["nominal"]["open_loop"]["gain_margin_db"].get<double>(), r["worst_gain_margin_db"].get<double>(),
                r["nominal"]["open_loop"]["phase_margin_deg"].get<double>(), r["worst_phase_margin_deg"].get<double>());
}

}  // namespace

Subcommand add_aircraft(CLI::App& parent) {
  struct Options {
    CommonOptions common;
    std::string model{"b747-approach"};
    bool no_autothrottle{false};
    std::uint64_t robustness{0};
    double dispersion{0.2};
    std::uint64_t seed{1};
    std::optional<std::string> json;
  };
  auto o = std::make_shared<Options>();
  auto* app = parent.add_subcommand("aircraft", "an aircraft model: its linear model, modes and inner loops");
  o->common.add_to(*app, false);
  app->add_option("--model", o->model, "the model: " + airframe_model_names())->capture_default_str();
  app->add_flag("--no-autothrottle", o->no_autothrottle, "the inner loops without the autothrottle (thrust at trim)");
  app->add_option("--robustness", o->robustness,
                  "the ground's loop (the gains of --config/--set) over N aircraft, each derivative dispersed")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000}));
  app->add_option("--dispersion", o->dispersion, "--robustness: each derivative's factor in [1 - d, 1 + d]")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  app->add_option("--seed", o->seed, "--robustness: the draws' seed")->capture_default_str();
  add_json_option(*app, o->json, "the models and modes");
  return {app, [o] {
            nlohmann::json out;
            if (o->model == "paper") {
              out = paper_json(o->common.load());
            } else {
              const auto data = find_airframe(o->model);
              if (!data)
                throw std::invalid_argument("--model: no aircraft model named '" + o->model + "' (expected one of " +
                                            airframe_model_names() + ")");
              out = airframe_json(*data, !o->no_autothrottle, o->common.load().params.airframe.lateral_autopilot);
              if (o->robustness > 0) {
                auto c = o->common.load();
                c.params.airframe.model = o->model;
                c.params.airframe.autopilot.autothrottle = !o->no_autothrottle;
                out["robustness"] = robustness_json(c.params, o->robustness, o->dispersion, o->seed);
              }
            }
            if (const auto target = json_target(o->json)) io::write_text_file(*target, out.dump(2) + "\n");
            else print_aircraft(out);
            return 0;
          }};
}

}  // namespace als::study
