#include "als/loop/airframe_choice.hpp"

#include <cmath>
#include <stdexcept>

#include "als/airframe/airframe_data.hpp"
#include "als/blocks/parameter_error.hpp"

namespace als {

CoupledAirframeParams AirframeChoice::coupled() const {
  const auto data = find_airframe(model);
  if (!data) throw std::invalid_argument("model = \"" + model + "\": expected one of " + airframe_model_names());
  auto p = autopilot;
  p.airframe = data->longitudinal;
  if (derivatives) p.airframe.derivatives = *derivatives;
  if (mass_scale != 1.0 || cg_shift_mac != 0.0) p.airframe = with_weight_and_cg(p.airframe, mass_scale, cg_shift_mac);
  return p;
}

CoupledLateralAirframeParams AirframeChoice::coupled_lateral() const {
  const auto data = find_airframe(model);
  if (!data) throw std::invalid_argument("model = \"" + model + "\": expected one of " + airframe_model_names());
  if (!data->lateral)
    throw std::invalid_argument("model = \"" + model + "\" has no lateral-directional data: the lateral axis flies " +
                                lateral_model_names());
  auto p = lateral_autopilot;
  p.airframe = *data->lateral;
  if (mass_scale != 1.0) p.airframe = with_weight(p.airframe, mass_scale);
  return p;
}

bool AirframeChoice::has_lateral() const {
  if (paper()) return true;
  const auto data = find_airframe(model);
  return data && data->lateral.has_value();
}

LateralAirframeParams with_weight(LateralAirframeParams p, double mass_scale) {
  require_closed("mass_scale", mass_scale, 0.5, 1.5);
  p.flight.mass_kg *= mass_scale;
  p.flight.airspeed_m_s *= std::sqrt(mass_scale);
  p.roll_inertia_body_kg_m2 *= mass_scale;
  p.yaw_inertia_body_kg_m2 *= mass_scale;
  p.product_inertia_body_kg_m2 *= mass_scale;
  return p;
}

LongitudinalAirframeParams with_weight_and_cg(LongitudinalAirframeParams p, double mass_scale, double cg_shift_mac) {
  require_closed("mass_scale", mass_scale, 0.5, 1.5);
  require_closed("cg_shift_mac", cg_shift_mac, -0.2, 0.2);
  auto& f = p.flight;
  f.mass_kg *= mass_scale;
  f.pitch_inertia_kg_m2 *= mass_scale;
  f.airspeed_m_s *= std::sqrt(mass_scale);
  auto& d = p.derivatives;
  d.cm_u += d.cl_u * cg_shift_mac;
  d.cm_alpha += d.cl_alpha * cg_shift_mac;
  d.cm_alpha_dot += d.cl_alpha_dot * cg_shift_mac;
  d.cm_q += d.cl_q * cg_shift_mac;
  d.cm_elevator += d.cl_elevator * cg_shift_mac;
  return p;
}

DrydenTurbulence::Params AirframeChoice::dryden() const {
  DrydenTurbulence::Params p;
  p.w20_m_s = w20_m_s;
  p.lateral = false;  // the longitudinal airframe meets ug and wg only
  if (turbulence_spec == "mil-f-8785c") p.spec = DrydenSpec::kMilF8785C;
  else if (turbulence_spec == "mil-hdbk-1797") p.spec = DrydenSpec::kMilHdbk1797;
  else throw std::invalid_argument("turbulence_spec = \"" + turbulence_spec + "\": expected one of mil-f-8785c, mil-hdbk-1797");
  return p;
}

WindProfile::Params AirframeChoice::wind_profile() const {
  WindProfile::Params p;
  if (wind == "calm") p.kind = WindProfileKind::kCalm;
  else if (wind == "logarithmic") p.kind = WindProfileKind::kLogarithmic;
  else if (wind == "shear") p.kind = WindProfileKind::kShear;
  else throw std::invalid_argument("wind = \"" + wind + "\": expected one of calm, logarithmic, shear");
  p.reference_wind_m_s = wind_m_s;
  p.shear_1_s = shear_1_s;
  return p;
}

void AirframeChoice::validate() const {
  if (!paper()) coupled().validate();
  lateral_plant.validate();
  if (!paper() && has_lateral()) coupled_lateral().validate();
  require_closed("height_offset_m", height_offset_m, 0.0, 1e4);
  require_closed("mass_scale", mass_scale, 0.5, 1.5);
  require_closed("cg_shift_mac", cg_shift_mac, -0.2, 0.2);
  dryden().validate();
  wind_profile().validate();
}

}  // namespace als
