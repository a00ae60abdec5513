#include "als/record/sequence_gaps.hpp"

namespace als::record {

void SequenceGaps::on_sample(std::uint64_t writer, std::uint32_t key, std::uint64_t seq) {
  const auto [it, first] = newest_.try_emplace(Id{writer, key}, seq);
  if (first) return;
  std::uint64_t& newest = it->second;
  if (seq > newest) {
    missing_ += seq - newest - 1;  // a jump
    newest = seq;
  } else if (seq < newest && missing_ > 0) {
    --missing_;  // a late one fills a gap
  }
}

}  // namespace als::record
