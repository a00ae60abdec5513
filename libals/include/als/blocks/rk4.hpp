#pragma once
// Classical fourth-order Runge-Kutta, the one integrator of the project: the
// aircraft, the onboard model copy and the noise-rejection filter all use it,
// with their inputs held over the interval (model.md, step 6).
//
//   k1 = f(x)            k2 = f(x + h/2 k1)
//   k3 = f(x + h/2 k2)   k4 = f(x + h k3)
//   x(t + h) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)

namespace als {

template <class State, class Derivative>
inline State rk4_step(const State& x, double h_s, Derivative&& f) {
  const State k1 = f(x);
  const State k2 = f(State(x + (0.5 * h_s) * k1));
  const State k3 = f(State(x + (0.5 * h_s) * k2));
  const State k4 = f(State(x + h_s * k3));
  return State(x + (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

}  // namespace als
