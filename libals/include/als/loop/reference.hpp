#pragma once
// The command trajectory r(t): what the ground wants the aircraft's altitude
// to be. Hold, step, sine and ramp (a glide path is a ramp down from the
// approach altitude).
//
//   hold:  r(t) = r0
//   step:  r(t) = r0 + h           for t >= t0, r0 before
//   sine:  r(t) = r0 + A sin(ω (t − t0))  for t >= t0
//   ramp:  r(t) = r0 + v (t − t0)  for t >= t0, clamped at r_end when set

#include <string_view>

namespace als {

struct Reference {
  enum class Kind { kHold, kStep, kSine, kRamp };

  Kind kind{Kind::kHold};
  double start_m{0.0};            //!< r0, the value before t0 [m]
  double start_time_s{0.0};       //!< t0, when the manoeuvre starts [s]
  double step_height_m{1.0};      //!< h, step size [m]
  double sine_amplitude_m{1.0};   //!< A [m]
  double sine_frequency_rad_s{0.5};  //!< ω [rad/s]
  double ramp_rate_m_s{-1.0};     //!< v, climb (>0) or descent (<0) rate [m/s]
  bool ramp_clamped{false};       //!< stop the ramp at ramp_end_m
  double ramp_end_m{0.0};         //!< r_end [m]

  //! r(t) [m] at t [s].
  double at(double t_s) const noexcept;
  //! Throws ParameterError for a non-finite or out-of-range field.
  void validate() const;
  bool operator==(const Reference&) const = default;
};

std::string_view to_string(Reference::Kind kind) noexcept;

}  // namespace als
