#pragma once
// The ground's approach for one tracked aircraft: ApproachGuidance as the
// track's ReferenceSource (aircraft_track.hpp), on the plan's clock
//
//   t = (slot − epoch_seq) Δt,   deck = z_deck(t + t_lead) with the plan's phase
//
// so the tracker computes, sample for sample, what the offline approach
// (approach_flight.hpp) computes for the same run.

#include <cstdint>

#include "als/approach/approach_guidance.hpp"
#include "als/loop/aircraft_track.hpp"

namespace als {

class ApproachReference final : public ReferenceSource {
 public:
  ApproachReference() = default;
  //! A new approach: guidance from its (validated) prototype.
  void start(const ApproachGuidance& prototype, double deck_phase_rad, std::int64_t epoch_seq) noexcept {
    guidance_ = prototype;
    deck_phase_rad_ = deck_phase_rad;
    epoch_seq_ = epoch_seq;
    last_slot_ = 0;
  }

  double reference(std::uint64_t slot, const RadarMeasurement* m) noexcept override {
    const double dt = guidance_.params().dt_s;
    const double t = static_cast<double>(static_cast<std::int64_t>(slot) - epoch_seq_) * dt;
    const double ahead = t + guidance_.params().dmc_lead_s;
    const auto& g = guidance_.geometry();
    const double deck = g.deck_m(ahead, deck_phase_rad_), rate = g.deck_rate_m_s(ahead, deck_phase_rad_);
    last_slot_ = slot;
    return (m != nullptr ? guidance_.reference(m->range_m, t, deck, rate) : guidance_.coast_reference(t, deck, rate))
        .reference_m;
  }

  double predicted(std::uint64_t slot) const noexcept override {
    const auto& last = guidance_.state().last;
    return last.reference_m +
           last.reference_rate_m_s * static_cast<double>(static_cast<std::int64_t>(slot) - static_cast<std::int64_t>(last_slot_)) *
               guidance_.params().dt_s;
  }

  ApproachGuidance& guidance() noexcept { return guidance_; }
  const ApproachGuidance& guidance() const noexcept { return guidance_; }

 private:
  ApproachGuidance guidance_{};
  double deck_phase_rad_{0.0};
  std::int64_t epoch_seq_{0};
  std::uint64_t last_slot_{0};
};

}  // namespace als
