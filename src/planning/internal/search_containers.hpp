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
      std::fill(stamps_.begin(), stamps_.end(), 0u);
      generation_ = 1;
    }
  }

  /// The slot holding `key`'s label index; kAbsent in it when the key is new
  /// (the caller stores the new index there). Valid until the next call.
  std::uint32_t& findOrAdd(std::uint64_t key) {
    if (2 * (count_ + 1) > keys_.size()) grow();
    std::size_t slot = hash(key) & mask_;
    while (stamps_[slot] == generation_) {
      if (keys_[slot] == key) return values_[slot];
      slot = (slot + 1) & mask_;
    }
    stamps_[slot] = generation_;
    keys_[slot] = key;
    values_[slot] = kAbsent;
    ++count_;
    return values_[slot];
  }

 private:
  static std::uint64_t hash(std::uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    return x;
  }

  void resize(std::size_t size) {
    keys_.assign(size, 0);
    values_.assign(size, kAbsent);
    stamps_.assign(size, 0);
    mask_ = size - 1;
    generation_ = 1;
    count_ = 0;
  }

  void grow() {
    std::vector<std::uint64_t> keys;
    std::vector<std::uint32_t> values;
    for (std::size_t i = 0; i < keys_.size(); ++i) {
      if (stamps_[i] == generation_) {
        keys.push_back(keys_[i]);
        values.push_back(values_[i]);
      }
    }
    resize(keys_.size() * 2);
    for (std::size_t i = 0; i < keys.size(); ++i) findOrAdd(keys[i]) = values[i];
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::vector<std::uint32_t> stamps_;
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
