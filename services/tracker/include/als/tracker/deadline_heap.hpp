#pragma once
// The live tracks' next deadlines, earliest first: an indexed binary
// min-heap over track slots 0..capacity−1, so the real-time loop finds the
// next wake-up and the due tracks in O(log n), however many aircraft it
// tracks. Sized at construction; nothing allocates, throws or scans after.
// Ties go to the lower slot, so the order of coasting ticks is a function
// of the deadlines alone.

#include <cstdint>
#include <vector>

namespace als::tracker {

class DeadlineHeap {
 public:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFU;

  explicit DeadlineHeap(std::size_t capacity)
      : heap_(capacity), position_(capacity, kAbsent), key_(capacity, 0) {}

  bool empty() const noexcept { return size_ == 0; }
  std::size_t size() const noexcept { return size_; }
  //! The slot with the earliest deadline, and that deadline [ns] (empty(): undefined).
  std::uint32_t top() const noexcept { return heap_[0]; }
  std::int64_t top_ns() const noexcept { return key_[heap_[0]]; }
  bool contains(std::uint32_t slot) const noexcept { return position_[slot] != kAbsent; }

  //! Sets slot's deadline [ns], adding the slot when absent.
  void set(std::uint32_t slot, std::int64_t deadline_ns) noexcept {
    if (position_[slot] == kAbsent) {
      position_[slot] = static_cast<std::uint32_t>(size_);
      heap_[size_++] = slot;
      key_[slot] = deadline_ns;
      up(position_[slot]);
      return;
    }
    const std::int64_t old = key_[slot];
    key_[slot] = deadline_ns;
    if (deadline_ns < old) up(position_[slot]);
    else down(position_[slot]);
  }

  //! Removes slot (nothing when absent).
  void remove(std::uint32_t slot) noexcept {
    const std::uint32_t at = position_[slot];
    if (at == kAbsent) return;
    position_[slot] = kAbsent;
    if (at == --size_) return;
    const std::uint32_t moved = heap_[size_];
    place(at, moved);
    up(at);
    down(position_[moved]);
  }

 private:
  bool before(std::uint32_t a, std::uint32_t b) const noexcept {
    return key_[a] < key_[b] || (key_[a] == key_[b] && a < b);
  }
  void place(std::uint32_t at, std::uint32_t slot) noexcept {
    heap_[at] = slot;
    position_[slot] = at;
  }
  void up(std::uint32_t at) noexcept {
    const std::uint32_t slot = heap_[at];
    while (at > 0) {
      const std::uint32_t parent = (at - 1) / 2;
      if (!before(slot, heap_[parent])) break;
      place(at, heap_[parent]);
      at = parent;
    }
    place(at, slot);
  }
  void down(std::uint32_t at) noexcept {
    const std::uint32_t slot = heap_[at];
    for (;;) {
      std::uint32_t child = 2 * at + 1;
      if (child >= size_) break;
      if (child + 1 < size_ && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], slot)) break;
      place(at, heap_[child]);
      at = child;
    }
    place(at, slot);
  }

  std::vector<std::uint32_t> heap_;      // slots, heap-ordered
  std::vector<std::uint32_t> position_;  // slot → index in heap_, or kAbsent
  std::vector<std::int64_t> key_;        // slot → deadline [ns]
  std::size_t size_{0};
};

}  // namespace als::tracker
