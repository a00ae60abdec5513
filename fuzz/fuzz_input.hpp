#pragma once
// What every fuzzer shares: reading fixed-size fields off the input, and an
// invariant that aborts (libFuzzer reports the abort with the input).

#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace als::fuzz {

template <class T>
T take(const std::uint8_t*& p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  p += sizeof v;
  return v;
}

inline void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace als::fuzz
