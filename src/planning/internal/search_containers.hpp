#pragma once

#include <cstdint>
#include <limits>
#include <vector>

namespace rail_planner::planning::internal {

/**
 * Open-addressing hash from a 64-bit state key ((node << 32) | safe interval)
 * to a label index, for the planner's inner loop: one probe sequence per
 * lookup whatever the number of intervals of a station (a per-node chain was
 * linear in them, which hurt at busy stations). Cleared in O(1) per query by
 * generation stamps; grows by doubling. Reused between queries.
 */
class LabelIndex {
 public:
  static constexpr std::uint32_t kAbsent = std::numeric_limits<std::uint32_t>::max();

  LabelIndex() { resize(1u << 12); }

  /// Forgets every entry (O(1), except once every 2^32 queries).
  void clear() {
    count_ = 0;
    if (++generation_ == 0) {
      for (Slot& slot : slots_) slot.stamp = 0;
      generation_ = 1;
    }
  }

  /// The label index stored for `key`, or kAbsent (adds nothing).
  std::uint32_t find(std::uint64_t key) const {
    std::size_t index = hash(key) & mask_;
    while (slots_[index].stamp == generation_) {
      if (slots_[index].key == key) return slots_[index].value;
      index = (index + 1) & mask_;
    }
    return kAbsent;
  }

  /// The slot holding `key`'s label index; kAbsent in it when the key is new
  /// (the caller stores the new index there). Valid until the next call.
  std::uint32_t& findOrAdd(std::uint64_t key) {
    if (2 * (count_ + 1) > slots_.size()) grow();
    std::size_t index = hash(key) & mask_;
    while (slots_[index].stamp == generation_) {
      if (slots_[index].key == key) return slots_[index].value;
      index = (index + 1) & mask_;
    }
    Slot& slot = slots_[index];
    slot.stamp = generation_;
    slot.key = key;
    slot.value = kAbsent;
    ++count_;
    return slot.value;
  }

 private:
  /// Key, value and stamp side by side: a probe reads one cache line, not
  /// three (the lookups are random, so each line is a miss on large searches).
  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t value = kAbsent;
    std::uint32_t stamp = 0;
  };

  static std::uint64_t hash(std::uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    return x;
  }

  void resize(std::size_t size) {
    slots_.assign(size, Slot{});
    mask_ = size - 1;
    generation_ = 1;
    count_ = 0;
  }

  void grow() {
    std::vector<Slot> live;
    for (const Slot& slot : slots_) {
      if (slot.stamp == generation_) live.push_back(slot);
    }
    resize(slots_.size() * 2);
    for (const Slot& slot : live) findOrAdd(slot.key) = slot.value;
  }

  std::vector<Slot> slots_;
  std::uint32_t generation_ = 1;
  std::size_t mask_ = 0;
  std::size_t count_ = 0;
};

/**
 * A 4-ary min-heap on a reused vector: shallower than a binary heap, so fewer
 * cache misses per pop. `Less` orders entries, the best (smallest) on top.
 */
template <typename Entry, typename Less>
class QuaternaryHeap {
 public:
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  void clear() { items_.clear(); }

  void push(const Entry& entry) {
    std::size_t i = items_.size();
    items_.push_back(entry);
    while (i > 0) {
      const std::size_t parent = (i - 1) >> 2;
      if (!less_(entry, items_[parent])) break;
      items_[i] = items_[parent];
      i = parent;
    }
    items_[i] = entry;
  }

  /// Removes and returns the best entry. Precondition: !empty().
  Entry pop() {
    const Entry top = items_.front();
    const Entry last = items_.back();
    items_.pop_back();
    const std::size_t n = items_.size();
    if (n == 0) return top;
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = first + 4 < n ? first + 4 : n;
      for (std::size_t c = first + 1; c < end; ++c) {
        if (less_(items_[c], items_[best])) best = c;
      }
      if (!less_(items_[best], last)) break;
      items_[i] = items_[best];
      i = best;
    }
    items_[i] = last;
    return top;
  }

 private:
  std::vector<Entry> items_;
  Less less_;
};

}  // namespace rail_planner::planning::internal
