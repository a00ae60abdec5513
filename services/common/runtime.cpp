#include "runtime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>

#include "als/blocks/parameter_error.hpp"

namespace als::runtime {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

namespace {

// The plan's fields have the same names in Reference and on the wire: one
// copy serves both directions.
template <class From, class To>
void copy_plan_fields(const From& f, To& t) {
  t.start_m = f.start_m;
  t.start_time_s = f.start_time_s;
  t.step_height_m = f.step_height_m;
  t.sine_amplitude_m = f.sine_amplitude_m;
  t.sine_frequency_rad_s = f.sine_frequency_rad_s;
  t.ramp_rate_m_s = f.ramp_rate_m_s;
  t.ramp_clamped = f.ramp_clamped;
  t.ramp_end_m = f.ramp_end_m;
}

struct KindPair {
  Reference::Kind kind;
  als_wire_PlanKind wire;
};
constexpr KindPair kKinds[] = {{Reference::Kind::kHold, als_wire_PLAN_HOLD},
                               {Reference::Kind::kStep, als_wire_PLAN_STEP},
                               {Reference::Kind::kSine, als_wire_PLAN_SINE},
                               {Reference::Kind::kRamp, als_wire_PLAN_RAMP}};

}  // namespace

als_wire_ApproachPlan to_wire(const Reference& r, std::uint32_t aircraft_id, std::uint64_t revision,
                              std::int64_t epoch_seq) {
  als_wire_ApproachPlan p{};
  p.aircraft_id = aircraft_id;
  p.revision = revision;
  p.epoch_seq = epoch_seq;
  p.kind = als_wire_PLAN_HOLD;
  for (const auto& k : kKinds)
    if (k.kind == r.kind) p.kind = k.wire;
  copy_plan_fields(r, p);
  return p;
}

Reference from_wire(const als_wire_ApproachPlan& p) {
  Reference r;
  r.kind = Reference::Kind::kHold;  // an unknown kind from another sender holds
  for (const auto& k : kKinds)
    if (k.wire == p.kind) r.kind = k.kind;
  copy_plan_fields(p, r);
  return r;
}

void DdsSettings::validate() const {
  require_closed("domain_id", static_cast<double>(domain_id), 0.0, 230.0);
  require_closed("peer_lease_s", peer_lease_s, 0.0, 3600.0);
  require_closed("offered_lease_s", offered_lease_s, 0.001, 3600.0);
  require_closed("ownership_strength", static_cast<double>(ownership_strength), -2147483648.0, 2147483647.0);
}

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
