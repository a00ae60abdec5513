#pragma once
// Which aircraft the world flies, and in which air: the paper's plant (eq 1,
// the default: every figure of the paper is its), or a shipped airframe data
// set (airframe_data.hpp) with its autopilot's inner loops
// (coupled_airframe.hpp), flown through Dryden turbulence and a mean wind
// (atmosphere/). With an airframe, the loop's turbulence switch turns the
// Dryden gusts on instead of the paper's input turbulence.
//
// The configuration's [aircraft] model, [autopilot] and [air] sections.

#include <optional>
#include <string>

#include "als/airframe/coupled_airframe.hpp"
#include "als/airframe/coupled_lateral_airframe.hpp"
#include "als/blocks/lateral_plant.hpp"
#include "als/atmosphere/dryden_turbulence.hpp"
#include "als/atmosphere/wind_profile.hpp"

namespace als {

//! The airframe p at mass_scale times its weight and its c.g. cg_shift_mac c̄
//! aft, flown at the same lift coefficient (the approach speed a fixed
//! multiple of the stall speed, so U ∝ √m):
//!
//!   m' = s m,  Iy' = s Iy (the radius of gyration kept),  U' = √s U
//!   Cm_x' = Cm_x + CL_x Δx   for x in u, α, α̇, q, δe (each lift derivative's
//!                            moment about a point Δx c̄ aft; Etkin & Reid §2.4)
//!
//! The nondimensional force derivatives and CL, CD stay; the dimensional
//! ones follow from U', m', Iy' (longitudinal_airframe.hpp).
LongitudinalAirframeParams with_weight_and_cg(LongitudinalAirframeParams p, double mass_scale, double cg_shift_mac);

//! The lateral set p at mass_scale times its weight, at the same lift
//! coefficient: m' = s m, Ix' Iz' Izx' = s (the radii of gyration kept),
//! U' = √s U. (The c.g. moves the fin's arm a little: the lateral set keeps
//! its derivatives.)
LateralAirframeParams with_weight(LateralAirframeParams p, double mass_scale);

struct AirframeChoice {
  std::string model{"paper"};         //!< "paper", or a data set's name
  CoupledAirframeParams autopilot{};  //!< the inner loops (its .airframe: the data set's)
  //! The lateral axis's inner loops (its .airframe: the data set's lateral set).
  CoupledLateralAirframeParams lateral_autopilot{};
  //! The paper's plant's lateral counterpart (model "paper").
  LateralPlantParams lateral_plant{};
  double w20_m_s{30.0 * 1852.0 / 3600.0};  //!< Dryden's W20, the wind at 20 ft [m/s] (moderate)
  std::string turbulence_spec{"mil-f-8785c"};  //!< "mil-f-8785c" or "mil-hdbk-1797"
  std::string wind{"calm"};           //!< the mean wind: "calm", "logarithmic" or "shear"
  double wind_m_s{0.0};               //!< its W20 (logarithmic) or W200 (shear), + from ahead [m/s]
  double shear_1_s{8.0 * 1852.0 / 3600.0 / (100.0 * 0.3048)};  //!< headwind lost per height lost [1/s]
  //! The height above ground of altitude 0 [m], for the air's height laws: 0
  //! where the altitude is the height above the runway (glide, approach);
  //! where it is a deviation from a path (step, turbulence), the path's height.
  double height_offset_m{0.0};
  //! In place of the data set's derivatives (a dispersed aircraft: the
  //! robustness analysis); not a configuration key.
  std::optional<LongitudinalDerivatives> derivatives{};
  //! The data set at another weight and c.g. (a campaign's dispersed
  //! aircraft; with_weight_and_cg()); not configuration keys.
  double mass_scale{1.0};    //!< the weight as a multiple of the data set's [-], in [0.5, 1.5]
  double cg_shift_mac{0.0};  //!< the c.g. aft of the data set's [fraction of c̄], in [−0.2, 0.2]

  bool paper() const noexcept { return model == "paper"; }
  //! The inner loops on the data set's airframe; throws std::invalid_argument
  //! naming the model when no data set has that name.
  CoupledAirframeParams coupled() const;
  //! The lateral inner loops on the data set's lateral airframe (at
  //! mass_scale); throws std::invalid_argument naming the model when it has
  //! no lateral-directional set (or no data set has that name).
  CoupledLateralAirframeParams coupled_lateral() const;
  //! Whether the model flies a lateral axis of its own data (the paper's
  //! plant always does: lateral_plant).
  bool has_lateral() const;
  //! Each throws std::invalid_argument naming the field when a name is unknown.
  DrydenTurbulence::Params dryden() const;
  WindProfile::Params wind_profile() const;
  //! Throws (std::invalid_argument naming the field, or ParameterError)
  //! unless every setting is valid.
  void validate() const;
  bool operator==(const AirframeChoice&) const = default;
};

}  // namespace als
