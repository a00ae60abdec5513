#pragma once
// What als-tracker and als-sim share beyond libals and the wire contract:
// the monotonic clock, the plan on the wire, the DDS settings of the config,
// percentiles over recorded latencies.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "als.h"
#include "als/config/parameter_table.hpp"
#include "als/io/text_file.hpp"
#include "als/loop/reference.hpp"

namespace als::runtime {

//! CLOCK_MONOTONIC [ns].
std::int64_t monotonic_ns() noexcept;

//! The plan r(t) on the wire; plan time t = (seq − epoch_seq) Δt.
als_wire_ApproachPlan to_wire(const Reference& r, std::uint32_t aircraft_id, std::uint64_t revision,
                              std::int64_t epoch_seq);
Reference from_wire(const als_wire_ApproachPlan& plan);

//! [dds] section, shared by every DDS program.
struct DdsSettings {
  std::uint64_t domain_id{0};   //!< DDS domain (0..230)
  bool radar_reliable{true};    //!< reliable radar topic (see topics.hpp)
  //! Liveliness lease the readers request of their peers' writers [s]; 0:
  //! none (matches any writer, e.g. another vendor's radar offering none).
  double peer_lease_s{0.0};
  double offered_lease_s{1.0};  //!< liveliness lease the periodic writers offer [s]
  std::int64_t ownership_strength{0};  //!< command writers: the higher wins (hot standby)
  void validate() const;
};
template <class Root>
void add_dds_entries(ParameterTable<Root>& t, std::function<DdsSettings&(Root&)> dds) {
  t.add("dds", "domain_id", "-", "DDS domain id (0..230); the XML config comes from CYCLONEDDS_URI",
        [dds](Root& r) { return &dds(r).domain_id; });
  t.add("dds", "radar_reliable", "-", "reliable radar samples (false: best effort, matches any radar writer)",
        [dds](Root& r) { return &dds(r).radar_reliable; });
  t.add("dds", "peer_lease_s", "s",
        "liveliness lease requested of the peer's writers (0: none); a dead peer is reported after it",
        [dds](Root& r) { return &dds(r).peer_lease_s; });
  t.add("dds", "offered_lease_s", "s", "liveliness lease the periodic writers offer (radar, commands)",
        [dds](Root& r) { return &dds(r).offered_lease_s; });
  t.add("dds", "ownership_strength", "-",
        "strength of the command writer under exclusive ownership: the standby runs lower than the primary",
        [dds](Root& r) { return &dds(r).ownership_strength; });
}

//! p50, p90, p99, p99.9, max and count of a set of durations [ns].
struct Percentiles {
  std::uint64_t count{0};
  double p50_ns{0}, p90_ns{0}, p99_ns{0}, p999_ns{0}, max_ns{0};
  nlohmann::json to_json() const;
  //! "p50 81.2 µs p90 ... (n = 1200)"
  std::string to_string() const;
};
//! Sorts a copy; nearest-rank percentiles.
Percentiles percentiles(std::vector<std::int64_t> values_ns);

//! Durations in fixed memory (32 KiB) for a daemon that runs for months:
//! exact below 64 ns, then 64 sub-buckets per power of two (relative
//! resolution 1/64 = 1.6 %); the maximum is exact. record() is wait-free and
//! allocation-free.
class LatencyHistogram {
 public:
  void record(std::int64_t ns) noexcept;
  void merge(const LatencyHistogram& other) noexcept;
  //! Nearest-rank percentiles, each reported as its bucket's midpoint.
  Percentiles percentiles() const noexcept;
  std::uint64_t count() const noexcept { return count_; }

 private:
  static constexpr int kSubBits = 6;
  static constexpr std::size_t kSub = std::size_t{1} << kSubBits;
  static std::size_t index(std::uint64_t v) noexcept;
  static double midpoint(std::size_t i) noexcept;
  std::array<std::uint64_t, 64 * kSub> buckets_{};
  std::uint64_t count_{0};
  std::uint64_t max_{0};
};

using io::write_text_file;  // the tools' one way to write a whole file

}  // namespace als::runtime
