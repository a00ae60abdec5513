#include "als/runtime/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "als/units.hpp"
#include "als/version.hpp"

namespace als::runtime {

BucketHistogram::BucketHistogram(std::initializer_list<double> bounds_s) {
  if (bounds_s.size() > kMaxBounds) throw std::invalid_argument("BucketHistogram: more than 24 bounds");
  double previous = -1.0;
  for (double b : bounds_s) {
    if (!(b > previous)) throw std::invalid_argument("BucketHistogram: bounds must increase");
    bounds_s_[n_] = b;
    bounds_ns_[n_] = to_ns(b);
    previous = b;
    ++n_;
  }
}

void BucketHistogram::observe_ns(std::int64_t ns) noexcept {
  std::size_t i = 0;
  while (i < n_ && ns > bounds_ns_[i]) ++i;
  counts_[i].fetch_add(1, std::memory_order_relaxed);
  sum_ns_.fetch_add(static_cast<std::uint64_t>(ns < 0 ? 0 : ns), std::memory_order_relaxed);
}

BucketHistogram::Snapshot BucketHistogram::snapshot() const {
  Snapshot s;
  s.bounds_s.assign(bounds_s_.begin(), bounds_s_.begin() + static_cast<std::ptrdiff_t>(n_));
  std::uint64_t running = 0;
  for (std::size_t i = 0; i <= n_; ++i) {
    running += counts_[i].load(std::memory_order_relaxed);
    s.cumulative.push_back(running);
  }
  s.count = running;
  s.sum_s = static_cast<double>(sum_ns_.load(std::memory_order_relaxed)) / 1e9;  // divided: 100 ns reads 1e-07
  return s;
}

BucketHistogram compute_time_histogram() {
  return BucketHistogram{10e-6, 20e-6, 50e-6, 100e-6, 200e-6, 500e-6, 1e-3, 2e-3, 5e-3, 10e-3, 25e-3, 50e-3};
}

BucketHistogram latency_histogram() {
  return BucketHistogram{50e-6, 100e-6, 200e-6, 500e-6, 1e-3, 2e-3, 5e-3, 10e-3, 25e-3, 50e-3, 100e-3, 250e-3, 500e-3};
}

std::string prometheus_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[32];
  if (v == std::floor(v) && std::fabs(v) < 9.007199254740992e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    for (int precision = 6; precision <= 17; ++precision) {  // the shortest that reads back as v
      std::snprintf(buf, sizeof buf, "%.*g", precision, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
  return buf;
}

namespace {

void append_escaped(std::string& out, std::string_view v, bool quote_too) {
  for (char c : v) {
    if (c == '\\') out += "\\\\";
    else if (c == '\n') out += "\\n";
    else if (c == '"' && quote_too) out += "\\\"";
    else out += c;
  }
}

}  // namespace

void Exposition::family(std::string_view name, std::string_view type, std::string_view help) {
  text_ += "# HELP ";
  text_ += name;
  text_ += ' ';
  append_escaped(text_, help, false);
  text_ += "\n# TYPE ";
  text_ += name;
  text_ += ' ';
  text_ += type;
  text_ += '\n';
}

void Exposition::labels(const Labels& labels, std::string_view extra_name, std::string_view extra_value) {
  if (labels.empty() && extra_name.empty()) return;
  text_ += '{';
  bool first = true;
  auto one = [&](std::string_view k, std::string_view v) {
    if (!first) text_ += ',';
    first = false;
    text_ += k;
    text_ += "=\"";
    append_escaped(text_, v, true);
    text_ += '"';
  };
  for (const auto& [k, v] : labels) one(k, v);
  if (!extra_name.empty()) one(extra_name, extra_value);
  text_ += '}';
}

void Exposition::sample(std::string_view name, const Labels& l, double value) {
  text_ += name;
  labels(l);
  text_ += ' ';
  text_ += prometheus_number(value);
  text_ += '\n';
}

void Exposition::counter(std::string_view name, std::string_view help, double value) {
  family(name, "counter", help);
  sample(name, value);
}

void Exposition::gauge(std::string_view name, std::string_view help, double value) {
  family(name, "gauge", help);
  sample(name, value);
}

void Exposition::histogram(std::string_view name, const Labels& l, const BucketHistogram::Snapshot& h) {
  const std::string bucket = std::string(name) + "_bucket";
  for (std::size_t i = 0; i < h.cumulative.size(); ++i) {
    text_ += bucket;
    labels(l, "le", i < h.bounds_s.size() ? prometheus_number(h.bounds_s[i]) : "+Inf");
    text_ += ' ';
    text_ += prometheus_number(static_cast<double>(h.cumulative[i]));
    text_ += '\n';
  }
  sample(std::string(name) + "_sum", l, h.sum_s);
  sample(std::string(name) + "_count", l, static_cast<double>(h.count));
}

void write_build_info(Exposition& e, std::string_view program) {
  e.family("als_build_info", "gauge", "The als version " + std::string(program) + " runs (always 1).");
  e.sample("als_build_info", {{"version", kVersion}}, 1);
}

}  // namespace als::runtime
