#pragma once
// A continuous-time linear system with named signals:
//
//   ẋ = A x + B u,   y = C x + D u
//
// Every name carries its unit as a suffix (u_m_s, theta_rad, thrust_n), so a
// matrix printed from it reads without a legend. Built by the airframe
// models (longitudinal_airframe.hpp) and by linearising the aircraft with its
// inner loops (pitch_autopilot.hpp); read by als-study aircraft.

#include <complex>
#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace als {

struct StateSpace {
  Eigen::MatrixXd a;  //!< n × n
  Eigen::MatrixXd b;  //!< n × m
  Eigen::MatrixXd c;  //!< p × n
  Eigen::MatrixXd d;  //!< p × m
  std::vector<std::string> states;   //!< n names, with units
  std::vector<std::string> inputs;   //!< m names
  std::vector<std::string> outputs;  //!< p names

  //! Throws std::invalid_argument unless the shapes agree with each other and
  //! with the names, and every entry is finite.
  void validate() const;
  //! The eigenvalues of A [rad/s].
  std::vector<std::complex<double>> poles() const;
  //! H(jω) = C (jωI − A)⁻¹ B + D from input `input` to output `output`.
  std::complex<double> response(std::size_t output, std::size_t input, double omega_rad_s) const;
  //! The index of a state, input or output by name; throws std::out_of_range naming it.
  std::size_t state_index(const std::string& name) const;
  std::size_t input_index(const std::string& name) const;
  std::size_t output_index(const std::string& name) const;
};

//! A and B of ẋ = f(x, u) about x = 0, u = 0 by forward steps: column i of
//! A from the unit state i scaled by `probe`, column j of B from
//! input_probes[j] (each one input at `probe`). For a model linear there
//! (its limits inactive at that size): the airframes' linearize().
template <class State, class Input, class F>
void probe_linear(StateSpace& s, const F& f, std::initializer_list<Input> input_probes, double probe) {
  const Input none{};
  const State f0 = f(State::Zero(), none);
  const auto n = static_cast<Eigen::Index>(State::RowsAtCompileTime);
  s.a.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    State x = State::Zero();
    x[i] = probe;
    s.a.col(i) = (f(x, none) - f0) / probe;
  }
  s.b.resize(n, static_cast<Eigen::Index>(input_probes.size()));
  Eigen::Index j = 0;
  for (const auto& in : input_probes) s.b.col(j++) = (f(State::Zero(), in) - f0) / probe;
}

//! A mode: a complex pair (the root with Im > 0), or a pair of real roots
//! taken together (an overdamped second-order mode: ζ ≥ 1), or one real root.
struct Mode {
  std::string name;
  double wn_rad_s{0.0};  //!< natural frequency |λ| (√(λ1 λ2) for a real pair) [rad/s]
  double zeta{0.0};      //!< damping ratio −Re λ / |λ| (−(λ1 + λ2) / (2 ωn) for a real pair) [-]
  std::vector<std::complex<double>> roots;  //!< the eigenvalues it is made of [rad/s]
};

//! The roots as modes, fastest first: each complex pair one mode named
//! "oscillatory", each real root one named "real", a root within 1e-9 rad/s
//! of zero "integrator" (named further by the caller).
std::vector<Mode> modes_of(const std::vector<std::complex<double>>& roots);

//! The longitudinal modes of an airframe whose states begin u, w, q, θ: the
//! two second-order modes of those four, "short-period" (the faster) and
//! "phugoid". A pair of real roots counts as one overdamped mode. Throws
//! std::invalid_argument if the four roots do not make two such pairs.
std::vector<Mode> longitudinal_modes(const StateSpace& airframe);

}  // namespace als
