#pragma once
// Metrics in the Prometheus text exposition format (version 0.0.4):
// histograms with fixed bounds that a real-time thread can feed, and a
// writer for the text a scrape returns.
//
//   # HELP als_tick_compute_seconds Compute time of one control tick.
//   # TYPE als_tick_compute_seconds histogram
//   als_tick_compute_seconds_bucket{le="5e-05"} 1200
//   ...
//   als_tick_compute_seconds_bucket{le="+Inf"} 1201
//   als_tick_compute_seconds_sum 0.0612
//   als_tick_compute_seconds_count 1201

#include <array>
#include <atomic>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace als::runtime {

//! A Prometheus histogram: counts per bucket (upper bounds inclusive), the
//! count and the sum. observe_ns() is wait-free and allocation-free (relaxed
//! atomics), for the real-time thread; snapshot() from any other.
class BucketHistogram {
 public:
  static constexpr std::size_t kMaxBounds = 24;
  //! bounds_s: increasing upper bounds [s]; +Inf is implied.
  explicit BucketHistogram(std::initializer_list<double> bounds_s);

  void observe_ns(std::int64_t ns) noexcept;

  struct Snapshot {
    std::vector<double> bounds_s;           //!< upper bounds [s], without +Inf
    std::vector<std::uint64_t> cumulative;  //!< one per bound, then +Inf (= count)
    std::uint64_t count{0};
    double sum_s{0.0};
  };
  //! Cumulative and consistent: the +Inf bucket equals the count.
  Snapshot snapshot() const;

 private:
  std::size_t n_{0};
  std::array<std::int64_t, kMaxBounds> bounds_ns_{};
  std::array<double, kMaxBounds> bounds_s_{};
  std::array<std::atomic<std::uint64_t>, kMaxBounds + 1> counts_{};
  std::atomic<std::uint64_t> sum_ns_{0};
};

//! Buckets for a 50 ms control period: a tick's compute time (tens of µs
//! typical, the period the limit).
BucketHistogram compute_time_histogram();
//! Buckets for latencies in a 50 ms loop (sample age, round trip, lateness):
//! 50 µs to half a second.
BucketHistogram latency_histogram();

//! Label name → value; values are escaped on output.
using Labels = std::vector<std::pair<std::string_view, std::string>>;

//! Builds one scrape's text. Families are written whole: family() then its
//! samples, each name once per scrape.
class Exposition {
 public:
  //! # HELP and # TYPE (counter, gauge, histogram).
  void family(std::string_view name, std::string_view type, std::string_view help);
  void sample(std::string_view name, const Labels& labels, double value);
  void sample(std::string_view name, double value) { sample(name, {}, value); }
  //! A family of one unlabelled sample.
  void counter(std::string_view name, std::string_view help, double value);
  void gauge(std::string_view name, std::string_view help, double value);
  //! The _bucket, _sum and _count samples of one labelled histogram (after family()).
  void histogram(std::string_view name, const Labels& labels, const BucketHistogram::Snapshot& h);

  const std::string& text() const noexcept { return text_; }
  //! The scrape's Content-Type.
  static constexpr const char* kContentType = "text/plain; version=0.0.4; charset=utf-8";

 private:
  void labels(const Labels& labels, std::string_view extra_name = {}, std::string_view extra_value = {});
  std::string text_;
};

//! als_build_info{version="..."} 1, naming the program.
void write_build_info(Exposition& e, std::string_view program);

//! A number as Prometheus writes it: integers exactly, +Inf, -Inf, NaN.
std::string prometheus_number(double v);

}  // namespace als::runtime
