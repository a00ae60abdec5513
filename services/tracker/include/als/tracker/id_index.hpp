#pragma once
// A fixed-capacity map from an aircraft id to a table slot: open addressing
// with linear probing and backward-shift deletion (no tombstones, so a
// long-lived table never degrades). Sized once at construction for at most
// `capacity` entries at a load factor ≤ 1/2; find, insert and erase never
// allocate, throw or scan the table.
//
// The hash is seeded per index: a hostile feed cannot choose ids that all
// land in one probe run without knowing the seed.

#include <cstdint>
#include <vector>

#include "als/runtime/mix32.hpp"

namespace als::tracker {

class IdIndex {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;

  explicit IdIndex(std::size_t capacity, std::uint32_t seed = 0x9E3779B9U) : seed_(seed) {
    std::size_t slots = 16;
    while (slots < 2 * capacity) slots *= 2;
    mask_ = slots - 1;
    keys_.assign(slots, 0);
    values_.assign(slots, kNone);
    capacity_ = capacity;
  }

  //! The slot stored for id, or kNone.
  std::uint32_t find(std::uint32_t id) const noexcept {
    for (std::size_t i = home(id);; i = (i + 1) & mask_) {
      if (values_[i] == kNone) return kNone;
      if (keys_[i] == id) return values_[i];
    }
  }

  //! Stores id → value (replacing id's value); false when `capacity` ids are already stored.
  bool insert(std::uint32_t id, std::uint32_t value) noexcept {
    for (std::size_t i = home(id);; i = (i + 1) & mask_) {
      if (values_[i] == kNone) {
        if (size_ == capacity_) return false;
        keys_[i] = id;
        values_[i] = value;
        ++size_;
        return true;
      }
      if (keys_[i] == id) {
        values_[i] = value;
        return true;
      }
    }
  }

  //! Removes id (nothing when it is not stored).
  void erase(std::uint32_t id) noexcept {
    std::size_t i = home(id);
    for (;; i = (i + 1) & mask_) {
      if (values_[i] == kNone) return;
      if (keys_[i] == id) break;
    }
    // Backward shift: move each later entry of the run into the hole when
    // its home does not lie cyclically in (hole, its position].
    for (std::size_t j = (i + 1) & mask_; values_[j] != kNone; j = (j + 1) & mask_) {
      const std::size_t h = home(keys_[j]);
      const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
      if (stays) continue;
      keys_[i] = keys_[j];
      values_[i] = values_[j];
      i = j;
    }
    values_[i] = kNone;
    --size_;
  }

  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return capacity_; }

 private:
  std::size_t home(std::uint32_t id) const noexcept {
    return runtime::mix32(id ^ seed_) & mask_;
  }

  std::uint32_t seed_;
  std::size_t mask_{0};
  std::size_t capacity_{0};
  std::size_t size_{0};
  std::vector<std::uint32_t> keys_;
  std::vector<std::uint32_t> values_;
};

}  // namespace als::tracker
