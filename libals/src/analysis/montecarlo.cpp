#include "als/analysis/montecarlo.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace als {

std::vector<ApproachOutcome> run_campaign(const CampaignRun& c,
                                          const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  c.flight.validate();
  c.campaign.validate();
  std::vector<ApproachOutcome> out(c.runs);
  const std::uint64_t width = c.batched ? kBatchLanes : 1;
  const std::uint64_t batches = (c.runs + width - 1) / width;
  std::atomic<std::uint64_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](bool reports) {
    try {
      for (std::uint64_t b = next++; b < batches && !failed; b = next++) {
        const std::uint64_t first = b * width, end = std::min(c.runs, first + width);
        std::array<ApproachRun, kBatchLanes> runs;
        // A short last batch fills its spare lanes with its first run.
        for (std::uint64_t l = 0; l < width; ++l)
          runs[l] = draw_run(c.campaign, c.aircraft, c.seed, std::min(first + l, end - 1));
        if (c.batched) {
          ApproachFlightT<BatchScalar> flight(c.flight, std::span<const ApproachRun>(runs.data(), kBatchLanes));
          const auto o = flight.fly();
          for (std::uint64_t k = first; k < end; ++k) out[k] = o[k - first];
        } else {
          out[first] = fly_approach(c.flight, runs[0]);
        }
        const auto d = done += end - first;
        if (reports && progress) progress(d, c.runs);
      }
    } catch (...) {
      std::lock_guard lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1U, c.threads); ++t) pool.emplace_back(worker, false);
  worker(true);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace als
