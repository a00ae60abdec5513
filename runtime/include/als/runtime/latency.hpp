#pragma once
// Latency figures: nearest-rank percentiles of recorded durations, and a
// fixed-memory histogram for a daemon that runs for months.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace als::runtime {

//! p50, p90, p99, p99.9, max and count of a set of durations [ns].
struct Percentiles {
  std::uint64_t count{0};
  double p50_ns{0}, p90_ns{0}, p99_ns{0}, p999_ns{0}, max_ns{0};
  nlohmann::json to_json() const;
  //! "p50 81.2 µs p90 ... (n = 1200)"
  std::string to_string() const;
};
//! Sorts a copy; nearest-rank percentiles.
Percentiles percentiles(std::vector<std::int64_t> values_ns);

//! Durations in fixed memory (32 KiB) for a daemon that runs for months:
//! exact below 64 ns, then 64 sub-buckets per power of two (relative
//! resolution 1/64 = 1.6 %); the maximum is exact. record() is wait-free and
//! allocation-free.
class LatencyHistogram {
 public:
  void record(std::int64_t ns) noexcept;
  void merge(const LatencyHistogram& other) noexcept;
  //! Nearest-rank percentiles, each reported as its bucket's midpoint.
  Percentiles percentiles() const noexcept;
  std::uint64_t count() const noexcept { return count_; }

 private:
  static constexpr int kSubBits = 6;
  static constexpr std::size_t kSub = std::size_t{1} << kSubBits;
  static std::size_t index(std::uint64_t v) noexcept;
  static double midpoint(std::size_t i) noexcept;
  std::array<std::uint64_t, 64 * kSub> buckets_{};
  std::uint64_t count_{0};
  std::uint64_t max_{0};
};

}  // namespace als::runtime
