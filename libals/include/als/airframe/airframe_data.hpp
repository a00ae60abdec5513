#pragma once
// The shipped airframe data sets, by name (als-study aircraft --model NAME,
// [aircraft] model = NAME). Each keeps the published numbers in the units
// they were published in, converted here once (units.hpp); docs/model.md
// names the source of each.
//
//   b747-approach    Boeing 747-200 in power approach: Roskam, Airplane
//                    Flight Dynamics and Automatic Flight Controls, Part I,
//                    Appendix B, Airplane J, flight condition 1
//   b747-cr2144-fc2  Boeing 747, Heffley & Jewell, NASA CR-2144 (1972),
//                    flight condition 2 (sea level, M 0.25, 20° flaps), as
//                    Caughey's MAE 5070 notes tabulate it: the builder's
//                    check (published modes: short period ωn 0.882 rad/s,
//                    ζ 0.625; phugoid ωn 0.134 rad/s, ζ 0.013); longitudinal
//                    only
//
// b747-approach has both axes: its lateral-directional derivatives and
// inertias are the same table's (Roskam's body-axis inertias, turned into
// stability axes by the trim's 8.5° angle of attack: lateral_airframe.hpp).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "als/airframe/lateral_airframe.hpp"
#include "als/airframe/longitudinal_airframe.hpp"

namespace als {

struct AirframeData {
  std::string name;
  std::string description;
  std::string source;
  LongitudinalAirframeParams longitudinal;
  std::optional<LateralAirframeParams> lateral{};  //!< none: the set flies the pitch axis only
};

LongitudinalAirframeParams boeing747_approach();
LongitudinalAirframeParams boeing747_cr2144_fc2();
//! The 747's lateral-directional set at boeing747_approach()'s flight condition.
LateralAirframeParams boeing747_approach_lateral();

//! Every shipped set, in a fixed order.
const std::vector<AirframeData>& airframe_data_sets();
//! "paper" and every set's name, comma-separated: what a model choice takes.
std::string airframe_model_names();
//! "paper" and every set with a lateral-directional set, comma-separated.
std::string lateral_model_names();
//! The set named `name`, or nullopt.
std::optional<AirframeData> find_airframe(std::string_view name);

}  // namespace als
