#pragma once
// The stages of one wake of the real-time loop, each timed, for every wake
// that took a radar sample:
//
//   delivery  the first sample's DDS source timestamp (the radar's write) →
//             the loop awake: the transport, Cyclone's receive thread and
//             the waitset's wake-up (CLOCK_REALTIME on both ends; across
//             hosts it includes their clock offset)
//   take      the radar reader's takes
//   write     the commands' sends and the writer's flushes: with
//             dds.write_batch every DDS write of the wake (without it each
//             command is sent inside its tick compute and this stage is
//             near zero)
//   tick      awake → the last command sent: everything the process does
//             for the wake (plans, reports, takes, computes, flushes)
//
// Each sample's compute is TrackerCore's tick compute, beside these.
// record() is wait-free and allocation-free, for the real-time thread; the
// Prometheus buckets may be read from any thread, the exact histograms once
// the loop has stopped.

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>

#include "als/runtime/latency.hpp"
#include "als/runtime/metrics.hpp"

namespace als::tracker {

class LoopStages {
 public:
  enum Stage : std::uint8_t { kDelivery, kTake, kWrite, kTick };
  static constexpr std::size_t kStages = 4;
  static constexpr std::array<std::string_view, kStages> kNames{"delivery", "take", "write", "tick"};

  LoopStages()
      : lifetime_(std::make_unique<std::array<runtime::LatencyHistogram, kStages>>()),
        buckets_{runtime::latency_histogram(), runtime::compute_time_histogram(), runtime::compute_time_histogram(),
                 runtime::compute_time_histogram()} {}

  void record(Stage s, std::int64_t ns) noexcept {
    lifetime_->at(s).record(ns);
    buckets_[s].observe_ns(ns);
  }
  //! Real-time thread, or after it stopped.
  const runtime::LatencyHistogram& lifetime(Stage s) const noexcept { return lifetime_->at(s); }
  const runtime::BucketHistogram& buckets(Stage s) const noexcept { return buckets_[s]; }

 private:
  std::unique_ptr<std::array<runtime::LatencyHistogram, kStages>> lifetime_;  // 32 KiB each: on the heap
  std::array<runtime::BucketHistogram, kStages> buckets_;
};

}  // namespace als::tracker
