#pragma once
// The scalar types a block can be stepped in, after Drake's default scalars:
// every block is a template on its value type T, and the project uses two.
//
//   double     one loop: the daemon, the simulator, the study
//   Lanes<N>   N loops side by side, one per lane, for the analysis that runs
//              many independent loops (cost surfaces, gradients): each lane
//              does exactly the IEEE operations the scalar loop does, in the
//              same order, so lane l equals the scalar run bit for bit, and
//              the compiler turns the lane loops into SIMD instructions.
//
// Branches on a value become if_then_else(condition, a, b) on a boolean<T>
// (bool for double, one flag per lane for Lanes), as in Drake.

#include <array>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace als {

template <std::size_t N>
struct LaneMask {
  bool v[N];

  friend LaneMask operator&(const LaneMask& a, const LaneMask& b) noexcept {
    LaneMask r;
    for (std::size_t l = 0; l < N; ++l) r.v[l] = a.v[l] && b.v[l];
    return r;
  }
  friend LaneMask operator|(const LaneMask& a, const LaneMask& b) noexcept {
    LaneMask r;
    for (std::size_t l = 0; l < N; ++l) r.v[l] = a.v[l] || b.v[l];
    return r;
  }
};

template <std::size_t N>
struct Lanes {
  static_assert(N > 0);
  double v[N];

  Lanes() noexcept = default;
  //! Broadcast: the same value in every lane. Implicit, so that the blocks'
  //! scalar constants and shared inputs (r(n), Δt) mix with lanes as they do
  //! with double.
  Lanes(double x) noexcept {  // NOLINT(google-explicit-constructor)
    for (std::size_t l = 0; l < N; ++l) v[l] = x;
  }

#define ALS_LANES_BINARY(op)                                                 \
  friend Lanes operator op(const Lanes& a, const Lanes& b) noexcept {        \
    Lanes r;                                                                 \
    for (std::size_t l = 0; l < N; ++l) r.v[l] = a.v[l] op b.v[l];           \
    return r;                                                                \
  }                                                                          \
  Lanes& operator op##=(const Lanes& b) noexcept {                           \
    for (std::size_t l = 0; l < N; ++l) v[l] op## = b.v[l];                  \
    return *this;                                                            \
  }
  ALS_LANES_BINARY(+)
  ALS_LANES_BINARY(-)
  ALS_LANES_BINARY(*)
  ALS_LANES_BINARY(/)
#undef ALS_LANES_BINARY

  friend Lanes operator-(const Lanes& a) noexcept {
    Lanes r;
    for (std::size_t l = 0; l < N; ++l) r.v[l] = -a.v[l];
    return r;
  }

#define ALS_LANES_COMPARE(op)                                                \
  friend LaneMask<N> operator op(const Lanes& a, const Lanes& b) noexcept {  \
    LaneMask<N> r;                                                           \
    for (std::size_t l = 0; l < N; ++l) r.v[l] = a.v[l] op b.v[l];           \
    return r;                                                                \
  }
  ALS_LANES_COMPARE(<)
  ALS_LANES_COMPARE(>)
  ALS_LANES_COMPARE(<=)
  ALS_LANES_COMPARE(>=)
#undef ALS_LANES_COMPARE
};

//! The lane width of the batched analysis: eight loops per step.
inline constexpr std::size_t kBatchLanes = 8;
using BatchScalar = Lanes<kBatchLanes>;

template <class T>
inline constexpr std::size_t lane_count_v = 1;
template <std::size_t N>
inline constexpr std::size_t lane_count_v<Lanes<N>> = N;

namespace detail {
template <class T>
struct Boolean {
  using type = bool;
};
template <std::size_t N>
struct Boolean<Lanes<N>> {
  using type = LaneMask<N>;
};
}  // namespace detail

//! The type of a comparison of two T: bool, or one flag per lane.
template <class T>
using boolean = typename detail::Boolean<T>::type;

inline constexpr double if_then_else(bool c, double a, double b) noexcept { return c ? a : b; }
template <std::size_t N>
Lanes<N> if_then_else(const LaneMask<N>& c, const Lanes<N>& a, const Lanes<N>& b) noexcept {
  Lanes<N> r;
  for (std::size_t l = 0; l < N; ++l) r.v[l] = c.v[l] ? a.v[l] : b.v[l];
  return r;
}

inline constexpr bool any(bool c) noexcept { return c; }
template <std::size_t N>
bool any(const LaneMask<N>& c) noexcept {
  bool r = false;
  for (std::size_t l = 0; l < N; ++l) r = r || c.v[l];
  return r;
}

inline constexpr double lane(double x, std::size_t) noexcept { return x; }
template <std::size_t N>
double lane(const Lanes<N>& x, std::size_t l) noexcept {
  return x.v[l];
}
inline constexpr bool lane(bool x, std::size_t) noexcept { return x; }
template <std::size_t N>
bool lane(const LaneMask<N>& x, std::size_t l) noexcept {
  return x.v[l];
}

inline constexpr void set_lane(double& x, std::size_t, double value) noexcept { x = value; }
template <std::size_t N>
void set_lane(Lanes<N>& x, std::size_t l, double value) noexcept {
  x.v[l] = value;
}

//! lanes[0], after checking that there is one Params per lane of T: the
//! blocks' lane constructors keep lane 0's Params for params().
template <class T, class P>
const P& first_lane(std::span<const P> lanes, const char* block) {
  if (lanes.size() != lane_count_v<T>)
    throw std::invalid_argument(std::string(block) + ": " + std::to_string(lane_count_v<T>) +
                                " Params expected, one per lane; got " + std::to_string(lanes.size()));
  return lanes[0];
}

//! One member of each lane's Params, e.g. the tracker settings of each
//! GroundController::Params, for the sub-block's lane constructor. The caller
//! has checked lanes.size() == N (first_lane).
template <std::size_t N, class P, class M>
std::array<M, N> project_lanes(std::span<const P> lanes, M P::*member) {
  std::array<M, N> out;
  for (std::size_t l = 0; l < N; ++l) out[l] = lanes[l].*member;
  return out;
}

}  // namespace als

// Lanes as an Eigen scalar, for the blocks' Eigen state vectors.
template <std::size_t N>
struct Eigen::NumTraits<als::Lanes<N>> : Eigen::GenericNumTraits<double> {
  using Real = als::Lanes<N>;
  using NonInteger = als::Lanes<N>;
  using Literal = als::Lanes<N>;
  using Nested = als::Lanes<N>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = static_cast<int>(N),
    AddCost = static_cast<int>(N),
    MulCost = static_cast<int>(N),
  };
};
