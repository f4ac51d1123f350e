#pragma once

#include <algorithm>
#include <cstddef>
#include <list>
#include <unordered_map>
#include <utility>

#include "rail_planner/common/types.hpp"

namespace rail_planner::planning::internal {

/**
 * Per-goal tables, the least recently used evicted first (capacity >= 1).
 * The storage of an evicted table is handed to the next build, so a full
 * cache allocates nothing in steady state. The goal bound caches share it.
 */
template <typename Table>
class GoalLru {
 public:
  explicit GoalLru(std::size_t capacity) : capacity_(std::max<std::size_t>(1, capacity)) {}

  /// The table for `goal`; on a miss `build(goal, storage)` fills `storage`
  /// (an evicted table's, or empty). Valid until the next get() or clear().
  template <typename Build>
  const Table& get(common::StationIndex goal, Build&& build) {
    const auto found = index_.find(goal);
    if (found != index_.end()) {
      entries_.splice(entries_.begin(), entries_, found->second);
      return entries_.front().second;
    }
    Table storage;
    if (entries_.size() >= capacity_) {
      storage = std::move(entries_.back().second);
      index_.erase(entries_.back().first);
      entries_.pop_back();
    }
    build(goal, storage);
    entries_.emplace_front(goal, std::move(storage));
    index_.emplace(goal, entries_.begin());
    return entries_.front().second;
  }

  void clear() {
    entries_.clear();
    index_.clear();
  }
  std::size_t size() const { return entries_.size(); }

 private:
  using Entry = std::pair<common::StationIndex, Table>;
  std::size_t capacity_;
  std::list<Entry> entries_;  // most recently used first
  std::unordered_map<common::StationIndex, typename std::list<Entry>::iterator> index_;
};

}  // namespace rail_planner::planning::internal
