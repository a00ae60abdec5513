#pragma once
// A Monte-Carlo campaign on every core: runs drawn by draw_run (campaign.hpp)
// and flown eight per loop step (ApproachFlightT<BatchScalar>), batches
// taken by the workers in turn. Each run's outcome depends only on its
// index and the master seed, so the campaign is the same for any thread
// count and with or without the lanes.

#include <cstdint>
#include <functional>
#include <vector>

#include "als/approach/campaign.hpp"

namespace als {

struct CampaignRun {
  ApproachFlightParams flight{};
  CampaignParams campaign{};
  AircraftModelParams aircraft{};  //!< the nominal aircraft the draws disperse
  std::uint64_t runs{1000};
  std::uint64_t seed{1};
  unsigned threads{1};
  bool batched{true};  //!< eight approaches per loop step; false: one
};

//! The outcomes, in run order. progress(done, total), when given, is called
//! from the calling thread only. A run that cannot be flown (a draw leaving
//! no ground speed) stops the campaign with its error.
std::vector<ApproachOutcome> run_campaign(const CampaignRun& c,
                                          const std::function<void(std::uint64_t, std::uint64_t)>& progress = {});

}  // namespace als
