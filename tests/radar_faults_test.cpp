// The radar fault injector: seeded and repeatable, each fault at its rate,
// and recorded.

#include "als/loop/radar_faults.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "als/blocks/parameter_error.hpp"

namespace als {
namespace {

TEST(RadarFaults, NoneByDefault) {
  RadarFaults f;
  for (int n = 0; n < 1000; ++n) {
    const auto d = f.decide(n * 0.05, 100.0 + n);
    EXPECT_TRUE(d.send && !d.duplicate && !d.reorder && d.delay_s == 0.0 && !d.corrupted);
    EXPECT_EQ(d.altitude_m, 100.0 + n);
  }
}

TEST(RadarFaults, SeededRatesAndRecord) {
  RadarFaults::Params p;
  p.seed = 7;
  p.drop_probability = 0.05;
  p.nonfinite_probability = 0.02;
  p.outlier_probability = 0.02;
  p.duplicate_probability = 0.03;
  p.reorder_probability = 0.03;
  p.stop_at_s = 100.0;
  p.stop_for_s = 2.0;
  RadarFaults a(p), b(p);
  std::uint64_t sent = 0, nonfinite = 0, outliers = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.05;
    const auto x = a.decide(t, 50.0), y = b.decide(t, 50.0);
    ASSERT_EQ(x.send, y.send);
    ASSERT_TRUE(x.altitude_m == y.altitude_m || (std::isnan(x.altitude_m) && std::isnan(y.altitude_m)));
    if (t >= 100.0 && t < 102.0) {
      EXPECT_FALSE(x.send);
    }
    if (!x.send) continue;
    ++sent;
    if (!std::isfinite(x.altitude_m)) ++nonfinite;
    else if (std::abs(x.altitude_m - 50.0) == p.outlier_m) ++outliers;
  }
  const auto& r = a.record();
  EXPECT_EQ(r.samples, static_cast<std::uint64_t>(n));
  EXPECT_EQ(r.stopped, 40U);
  EXPECT_EQ(r.samples - r.stopped - r.dropped, sent);
  EXPECT_EQ(r.nonfinite, nonfinite);
  EXPECT_EQ(r.outliers, outliers);
  EXPECT_NEAR(static_cast<double>(r.dropped) / n, 0.05, 0.01);
  EXPECT_NEAR(static_cast<double>(r.duplicates) / static_cast<double>(sent), 0.03, 0.01);
}

TEST(RadarFaults, BurstsAndFrozenStretchesHaveTheirLengths) {
  RadarFaults::Params p;
  p.burst_probability = 0.01;
  p.burst_min_samples = 3;
  p.burst_max_samples = 3;
  RadarFaults f(p);
  for (int k = 0; k < 10000; ++k) f.decide(k * 0.05, 1.0);
  EXPECT_GT(f.record().bursts, 50U);
  // Every burst is 3 long; only the last may be cut off by the end of the run.
  EXPECT_LE(f.record().burst_dropped, 3 * f.record().bursts);
  EXPECT_GE(f.record().burst_dropped + 2, 3 * f.record().bursts);
  RadarFaults::Params q;
  q.freeze_probability = 1.0;
  q.freeze_samples = 4;
  RadarFaults g(q);
  EXPECT_EQ(g.decide(0.0, 10.0).altitude_m, 10.0);  // the first sample is sent as measured
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(g.decide(k * 0.05, 10.0 + k).altitude_m, 10.0);
}

TEST(RadarFaults, ParamsNameTheBadField) {
  RadarFaults::Params p;
  p.drop_probability = 1.5;
  try {
    RadarFaults f(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "drop_probability");
  }
}

}  // namespace
}  // namespace als
