#pragma once
// murmur3's 32-bit finaliser: spreads neighbouring ids over the bits, for
// the tracker's hash index and the fleet's hash shards alike.

#include <cstdint>

namespace als::runtime {

constexpr std::uint32_t mix32(std::uint32_t h) noexcept {
  h ^= h >> 16;
  h *= 0x85EBCA6BU;
  h ^= h >> 13;
  h *= 0xC2B2AE35U;
  h ^= h >> 16;
  return h;
}

}  // namespace als::runtime
