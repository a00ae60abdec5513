#pragma once
// The controller's first-order low-pass output, paper eq 9:
//
//   δc(n) = a δc(n−1) + (1 − a) δ'c(n),   a = exp(−Δt ωc)
//
// From rest, a unit step gives δc(n) = 1 − a^(n+1) (n = 0 at the step).
// A template on the value type T (lanes.hpp): LowPassFilter is the double one.

#include <cmath>
#include <span>

#include "als/blocks/lanes.hpp"
#include "als/blocks/parameter_error.hpp"

namespace als {

struct LowPassFilterParams {
  double corner_rad_s{2.903};  //!< ωc, break frequency [rad/s], in (0, 1e4]
  bool operator==(const LowPassFilterParams&) const = default;
  void validate() const;
};

template <class T>
class LowPassFilterT {
 public:
  using Params = LowPassFilterParams;

  LowPassFilterT() : LowPassFilterT(Params{}, 0.05) {}
  LowPassFilterT(const Params& params, double dt_s) : LowPassFilterT(std::span<const Params>(&params, 1), dt_s) {}
  //! One Params per lane (lane_count_v<T> of them).
  LowPassFilterT(std::span<const Params> lanes, double dt_s) : params_(first_lane<T>(lanes, "LowPassFilter")) {
    for (const auto& p : lanes) p.validate();
    require_open_closed("dt_s", dt_s, 0.0, 10.0);
    for (std::size_t l = 0; l < lanes.size(); ++l) set_lane(a_, l, std::exp(-dt_s * lanes[l].corner_rad_s));
  }

  void reset(const T& output = T(0.0)) noexcept { y_ = output; }

  T step(const T& input) noexcept {
    y_ = a_ * y_ + (1.0 - a_) * input;  // eq 9
    return y_;
  }

  const T& state() const noexcept { return y_; }
  //! a = exp(−Δt ωc) [-]
  const T& pole() const noexcept { return a_; }
  //! The parameters (of lane 0).
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  T a_{};
  T y_{0.0};
};

using LowPassFilter = LowPassFilterT<double>;

}  // namespace als
