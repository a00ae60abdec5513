#include "als/loop/reference.hpp"

#include <algorithm>
#include <cmath>

#include "als/blocks/parameter_error.hpp"

namespace als {

double Reference::at(double t_s) const noexcept {
  if (kind == Kind::kHold || t_s < start_time_s) return start_m;
  const double tau = t_s - start_time_s;
  switch (kind) {
    case Kind::kStep:
      return start_m + step_height_m;
    case Kind::kSine:
      return start_m + sine_amplitude_m * std::sin(sine_frequency_rad_s * tau);
    case Kind::kRamp: {
      const double r = start_m + ramp_rate_m_s * tau;
      if (!ramp_clamped) return r;
      return ramp_rate_m_s < 0.0 ? std::max(r, ramp_end_m) : std::min(r, ramp_end_m);
    }
    case Kind::kHold:
      break;
  }
  return start_m;
}

void Reference::validate() const {
  require_closed("start_m", start_m, -1e5, 1e5);
  require_closed("start_time_s", start_time_s, 0.0, 1e7);
  require_closed("step_height_m", step_height_m, -1e5, 1e5);
  require_closed("sine_amplitude_m", sine_amplitude_m, 0.0, 1e5);
  require_closed("sine_frequency_rad_s", sine_frequency_rad_s, 0.0, 1e3);
  require_closed("ramp_rate_m_s", ramp_rate_m_s, -1e3, 1e3);
  require_closed("ramp_end_m", ramp_end_m, -1e5, 1e5);
}

std::string_view to_string(Reference::Kind kind) noexcept {
  switch (kind) {
    case Reference::Kind::kHold: return "hold";
    case Reference::Kind::kStep: return "step";
    case Reference::Kind::kSine: return "sine";
    case Reference::Kind::kRamp: return "ramp";
  }
  return "hold";
}

}  // namespace als
