#pragma once
// The one conversion between the config's durations (seconds, double) and
// the clock's and DDS's (nanoseconds, int64). Every program converts here.
// And the exact factors from the English units that published aircraft
// data comes in (NIST SP 811, appendix B) to SI, and the knot.

#include <cstdint>

namespace als {

//! seconds → nanoseconds, rounded to the nearest.
constexpr std::int64_t to_ns(double seconds) noexcept {
  return static_cast<std::int64_t>(seconds * 1e9 + (seconds >= 0.0 ? 0.5 : -0.5));
}
//! nanoseconds → seconds.
constexpr double to_s(std::int64_t ns) noexcept { return static_cast<double>(ns) * 1e-9; }

inline constexpr double kFoot_m = 0.3048;                 //!< 1 ft [m], exact
inline constexpr double kPoundMass_kg = 0.45359237;       //!< 1 lb [kg], exact
inline constexpr double kSlug_kg = kPoundMass_kg * 9.80665 / kFoot_m;  //!< 1 slug = 1 lbf s²/ft [kg]
inline constexpr double kKnot_m_s = 1852.0 / 3600.0;      //!< 1 kt [m/s], exact
inline constexpr double kStandardGravity_m_s2 = 9.80665;  //!< g0 [m/s²], exact (CGPM 1901)
inline constexpr double kDegree_rad = 3.14159265358979323846 / 180.0;  //!< 1° [rad]

}  // namespace als
