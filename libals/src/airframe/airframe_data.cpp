#include "als/airframe/airframe_data.hpp"

#include "als/units.hpp"

namespace als {
namespace {

constexpr double kSquareFoot_m2 = kFoot_m * kFoot_m;
constexpr double kSlugPerCubicFoot_kg_m3 = kSlug_kg / (kFoot_m * kFoot_m * kFoot_m);
constexpr double kSlugSquareFoot_kg_m2 = kSlug_kg * kFoot_m * kFoot_m;
// The standard atmosphere at sea level (ISO 2533).
constexpr double kSeaLevelDensity_kg_m3 = 1.225;
constexpr double kSeaLevelSoundSpeed_m_s = 340.294;

}  // namespace

LongitudinalAirframeParams boeing747_approach() {
  LongitudinalAirframeParams p;
  auto& f = p.flight;
  f.airspeed_m_s = 221.0 * kFoot_m;                      // U1 221 ft/s (131 kt)
  f.density_kg_m3 = 0.002389 * kSlugPerCubicFoot_kg_m3;  // as tabulated for sea level
  f.mass_kg = 564'000.0 * kPoundMass_kg;
  f.pitch_inertia_kg_m2 = 30.5e6 * kSlugSquareFoot_kg_m2;
  f.wing_area_m2 = 5500.0 * kSquareFoot_m2;
  f.chord_m = 27.3 * kFoot_m;
  auto& d = p.derivatives;
  d.cl = 1.76, d.cd = 0.263;
  // CDu: 0 (at M 0.2 the drag coefficient does not change with speed; a
  // transcription reading 1.13 would be a drag rise no subsonic airliner has).
  d.cl_u = -0.22, d.cd_u = 0.0, d.cm_u = 0.071;
  d.cl_alpha = 5.67, d.cd_alpha = 0.0, d.cm_alpha = -1.45;
  d.cl_alpha_dot = 6.7, d.cm_alpha_dot = -3.3;
  d.cl_q = 5.65, d.cm_q = -21.4;
  d.cl_elevator = 0.36, d.cm_elevator = -1.40;
  return p;
}

LongitudinalAirframeParams boeing747_cr2144_fc2() {
  LongitudinalAirframeParams p;
  auto& f = p.flight;
  f.airspeed_m_s = 0.25 * kSeaLevelSoundSpeed_m_s;  // M 0.25 at sea level (165 kt)
  f.density_kg_m3 = kSeaLevelDensity_kg_m3;
  f.mass_kg = 564'032.0 * kPoundMass_kg;
  f.pitch_inertia_kg_m2 = 32.3e6 * kSlugSquareFoot_kg_m2;
  f.wing_area_m2 = 5500.0 * kSquareFoot_m2;
  f.chord_m = 27.31 * kFoot_m;
  auto& d = p.derivatives;
  d.cl = 1.11, d.cd = 0.102;
  d.cl_u = 0.0, d.cd_u = 0.0, d.cm_u = 0.0;  // CL_M = CD_M = Cm_M = 0 at this condition
  d.cl_alpha = 5.70, d.cd_alpha = 0.66, d.cm_alpha = -1.26;
  d.cl_alpha_dot = 6.7, d.cm_alpha_dot = -3.2;
  d.cl_q = 5.40, d.cm_q = -20.8;
  d.cl_elevator = 0.338, d.cm_elevator = -1.34;
  return p;
}

LateralAirframeParams boeing747_approach_lateral() {
  LateralAirframeParams p;
  p.flight = boeing747_approach().flight;
  p.span_m = 196.0 * kFoot_m;
  p.roll_inertia_body_kg_m2 = 13.7e6 * kSlugSquareFoot_kg_m2;
  p.yaw_inertia_body_kg_m2 = 43.1e6 * kSlugSquareFoot_kg_m2;
  p.product_inertia_body_kg_m2 = 0.83e6 * kSlugSquareFoot_kg_m2;
  p.body_alpha_rad = 8.5 * kDegree_rad;  // θ0 = α1 in the level trim of the table
  auto& d = p.derivatives;
  d.cy_beta = -1.08, d.cy_p = 0.0, d.cy_r = 0.0, d.cy_aileron = 0.0, d.cy_rudder = 0.179;
  d.cl_beta = -0.281, d.cl_p = -0.502, d.cl_r = 0.195, d.cl_aileron = 0.053, d.cl_rudder = 0.0;
  d.cn_beta = 0.184, d.cn_p = -0.222, d.cn_r = -0.36, d.cn_aileron = 0.0083, d.cn_rudder = -0.113;
  return p;
}

const std::vector<AirframeData>& airframe_data_sets() {
  static const std::vector<AirframeData> sets{
      {"b747-approach", "Boeing 747-200, power approach, sea level, 131 kt",
       "Roskam, Airplane Flight Dynamics and Automatic Flight Controls, Part I, Appendix B, Airplane J, "
       "flight condition 1",
       boeing747_approach(), boeing747_approach_lateral()},
      {"b747-cr2144-fc2", "Boeing 747, flight condition 2: sea level, M 0.25 (165 kt), flaps 20",
       "Heffley & Jewell, Aircraft Handling Qualities Data, NASA CR-2144 (1972), as tabulated by Caughey, "
       "Introduction to Aircraft Stability and Control (Cornell MAE 5070), Table 5.3",
       boeing747_cr2144_fc2(), std::nullopt},
  };
  return sets;
}

std::string airframe_model_names() {
  std::string names = "paper";
  for (const auto& s : airframe_data_sets()) names += ", " + s.name;
  return names;
}

std::string lateral_model_names() {
  std::string names = "paper";
  for (const auto& s : airframe_data_sets())
    if (s.lateral) names += ", " + s.name;
  return names;
}

std::optional<AirframeData> find_airframe(std::string_view name) {
  for (const auto& s : airframe_data_sets())
    if (s.name == name) return s;
  return std::nullopt;
}

}  // namespace als
