#pragma once
// The samples a recording misses, by the writers' own numbering.
//
// Radar samples, commands, truth and reports carry a seq that their writer
// advances by one per sample of each key (aircraft). A reliable reader that
// falls behind a keep-last writer loses the samples the writer's history
// dropped, and DDS counts none of them lost; the numbering shows them. For
// each (writer, key):
//
//   seq > newest + 1   missing += seq − newest − 1, newest = seq   (a jump)
//   seq < newest       missing −= 1 (down to 0)                    (a late one fills a gap)
//   seq == newest      nothing                                     (a duplicate)
//
// A jump is also what the source skipped itself (a radar's dropout, a sim's
// dropped sample): the count is "numbered but not here", whoever lost it.
// A writer's first sample of a key starts its count (nothing before it is
// known to be missing).

#include <cstdint>
#include <unordered_map>

namespace als::record {

class SequenceGaps {
 public:
  //! One sample of key from writer (any id unique per writer, e.g. the DDS
  //! publication handle).
  void on_sample(std::uint64_t writer, std::uint32_t key, std::uint64_t seq);
  //! Samples numbered but not seen, over every writer and key [-].
  std::uint64_t missing() const noexcept { return missing_; }

 private:
  struct Id {
    std::uint64_t writer;
    std::uint32_t key;
    bool operator==(const Id&) const = default;
  };
  struct IdHash {
    std::size_t operator()(const Id& id) const noexcept {
      return std::hash<std::uint64_t>{}(id.writer * 0x9e3779b97f4a7c15ULL ^ id.key);
    }
  };
  std::unordered_map<Id, std::uint64_t, IdHash> newest_;
  std::uint64_t missing_{0};
};

}  // namespace als::record
