#pragma once
// The controller's first-order low-pass output, paper eq 9:
//
//   δc(n) = a δc(n−1) + (1 − a) δ'c(n),   a = exp(−Δt ωc)
//
// From rest, a unit step gives δc(n) = 1 − a^(n+1) (n = 0 at the step).

namespace als {

class LowPassFilter {
 public:
  struct Params {
    double corner_rad_s{2.903};  //!< ωc, break frequency [rad/s], in (0, 1e4]
    void validate() const;
  };

  LowPassFilter() : LowPassFilter(Params{}, 0.05) {}
  LowPassFilter(const Params& params, double dt_s);

  void reset(double output = 0.0) noexcept { y_ = output; }

  double step(double input) noexcept {
    y_ = a_ * y_ + (1.0 - a_) * input;  // eq 9
    return y_;
  }

  double state() const noexcept { return y_; }
  //! a = exp(−Δt ωc) [-]
  double pole() const noexcept { return a_; }
  const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  double a_;
  double y_{0.0};
};

}  // namespace als
