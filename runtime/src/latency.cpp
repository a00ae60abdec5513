#include "als/runtime/latency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace als::runtime {

nlohmann::json Percentiles::to_json() const {
  return {{"count", count}, {"p50_ns", p50_ns}, {"p90_ns", p90_ns}, {"p99_ns", p99_ns},
          {"p99_9_ns", p999_ns}, {"max_ns", max_ns}};
}

std::string Percentiles::to_string() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "p50 %.1f us, p90 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us (n = %llu)",
                p50_ns / 1e3, p90_ns / 1e3, p99_ns / 1e3, p999_ns / 1e3, max_ns / 1e3,
                static_cast<unsigned long long>(count));
  return buf;
}

Percentiles percentiles(std::vector<std::int64_t> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return static_cast<double>(v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)]);
  };
  p.p50_ns = rank(0.50);
  p.p90_ns = rank(0.90);
  p.p99_ns = rank(0.99);
  p.p999_ns = rank(0.999);
  p.max_ns = static_cast<double>(v.back());
  return p;
}

std::size_t LatencyHistogram::index(std::uint64_t v) noexcept {
  if (v < kSub) return static_cast<std::size_t>(v);
  const int e = 63 - __builtin_clzll(v);  // v in [2^e, 2^(e+1)), e >= kSubBits
  const auto mantissa = static_cast<std::size_t>((v >> (e - kSubBits)) & (kSub - 1));
  return static_cast<std::size_t>(e - kSubBits + 1) * kSub + mantissa;
}

double LatencyHistogram::midpoint(std::size_t i) noexcept {
  if (i < kSub) return static_cast<double>(i);
  const auto e = static_cast<int>(i / kSub) + kSubBits - 1;
  const auto mantissa = static_cast<double>(i % kSub);
  const double width = std::ldexp(1.0, e - kSubBits);
  return (static_cast<double>(kSub) + mantissa) * width + 0.5 * (width - 1.0);
}

void LatencyHistogram::record(std::int64_t ns) noexcept {
  const auto v = static_cast<std::uint64_t>(std::max<std::int64_t>(ns, 0));
  ++buckets_[index(v)];
  ++count_;
  max_ = std::max(max_, v);
}

void LatencyHistogram::merge(const LatencyHistogram& o) noexcept {
  for (std::size_t i = 0; i < buckets_.size(); ++i) buckets_[i] += o.buckets_[i];
  count_ += o.count_;
  max_ = std::max(max_, o.max_);
}

Percentiles LatencyHistogram::percentiles() const noexcept {
  Percentiles p;
  p.count = count_;
  if (count_ == 0) return p;
  auto at = [&](double q) {
    const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < buckets_.size(); ++i) {
      seen += buckets_[i];
      if (seen >= rank) return std::min(midpoint(i), static_cast<double>(max_));
    }
    return static_cast<double>(max_);
  };
  p.p50_ns = at(0.50);
  p.p90_ns = at(0.90);
  p.p99_ns = at(0.99);
  p.p999_ns = at(0.999);
  p.max_ns = static_cast<double>(max_);
  return p;
}

}  // namespace als::runtime
