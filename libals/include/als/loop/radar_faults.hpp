#pragma once
// Faults of a radar feed, injected by the simulator between the aircraft's
// measurement and the wire: seeded, so a run is repeatable, and recorded, so
// a test can compare what was injected with what the tracker counted.
//
// Per sample n, in this order (one draw each from the fault stream):
//   radar stop   no sample while stop_at_s <= t < stop_at_s + stop_for_s
//   burst        a dropout of U{burst_min, burst_max} samples starts
//   drop         this sample is lost
//   frozen       the altitude repeats the last sent value for freeze_samples
//   non-finite   the altitude is NaN (even draws) or +Inf (odd)
//   outlier      the altitude jumps by ± outlier_m
//   duplicate    the sample goes out twice
//   delay        the sample goes out delay_s + U(0, jitter_s) late
//   reorder      the sample goes out after the next one
// A sample may carry several of the last six (e.g. a delayed duplicate).

#include <cstdint>

#include "als/blocks/random.hpp"

namespace als {

class RadarFaults {
 public:
  struct Params {
    std::uint64_t seed{1};                 //!< the fault stream's seed (aircraft k uses seed + k)
    double drop_probability{0.0};          //!< per sample [-]
    double burst_probability{0.0};         //!< a burst dropout starts, per sample [-]
    std::uint64_t burst_min_samples{1};    //!< [-]
    std::uint64_t burst_max_samples{20};   //!< [-] (20 samples = 1 s at 20 Hz)
    double freeze_probability{0.0};        //!< a frozen stretch starts, per sample [-]
    std::uint64_t freeze_samples{10};      //!< its length [-]
    double nonfinite_probability{0.0};     //!< per sample [-]
    double outlier_probability{0.0};       //!< per sample [-]
    double outlier_m{30.0};                //!< the jump [m], > 0
    double duplicate_probability{0.0};     //!< per sample [-]
    double delay_probability{0.0};         //!< per sample [-]
    double delay_s{0.1};                   //!< [s], >= 0
    double jitter_s{0.05};                 //!< added U(0, jitter) [s], >= 0
    double reorder_probability{0.0};       //!< per sample [-]
    double from_s{0.0};                    //!< no random fault before this time [s]
    double stop_at_s{-1.0};                //!< radar stop from [s]; < 0: none
    double stop_for_s{0.0};                //!< [s], >= 0
    void validate() const;
    bool any() const noexcept;
  };

  //! What happens to one sample.
  struct Decision {
    bool send{true};           //!< false: dropped (drop, burst or stop)
    bool duplicate{false};     //!< send a second copy
    bool reorder{false};       //!< hold until the next sample has gone
    double delay_s{0.0};       //!< > 0: send this late
    double altitude_m{0.0};    //!< what the sample carries
    bool corrupted{false};     //!< frozen, non-finite or outlier
    bool must_not_be_used{false};  //!< non-finite or outlier: no filter may see it
  };

  //! Counts of what was injected [-].
  struct Record {
    std::uint64_t samples{0}, stopped{0}, burst_dropped{0}, bursts{0}, dropped{0}, frozen{0}, nonfinite{0},
        outliers{0}, duplicates{0}, delayed{0}, reordered{0};
  };

  RadarFaults() : RadarFaults(Params{}) {}
  explicit RadarFaults(const Params& params);  //!< validates

  //! Sample n at t_s with the measured altitude.
  Decision decide(double t_s, double measured_m) noexcept;
  const Record& record() const noexcept { return record_; }

 private:
  Params p_;
  Xoshiro256ss rng_;
  Record record_{};
  std::uint64_t burst_left_{0}, freeze_left_{0};
  double last_sent_m_{0.0};
  bool sent_any_{false};
};

}  // namespace als
