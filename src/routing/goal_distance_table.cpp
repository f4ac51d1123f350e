#include "rail_planner/routing/goal_distance_table.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "rail_planner/timing/window_model.hpp"

namespace rail_planner::routing {

using common::Duration;
using common::StationIndex;

namespace {

[[noreturn]] void throwBadStation(const char* method, StationIndex station, std::size_t count) {
  throw std::out_of_range(std::string("[") + method + "] station index " +
                          std::to_string(station) + " out of range (" + std::to_string(count) +
                          " stations)");
}

}  // namespace

Duration GoalDistanceTable::at(StationIndex s) const {
  if (s >= lower_bound_s_.size()) throwBadStation("GoalDistanceTable::at", s, size());
  return lower_bound_s_[s];
}

bool GoalDistanceTable::reachable(StationIndex s) const {
  return at(s) != common::kInfiniteTime;
}

GoalDistanceBuilder::GoalDistanceBuilder(const track::TrackMap& map,
                                         const track::Kinematics& kinematics) {
  const timing::WindowModel model(kinematics);  // validates the kinematics
  delta_s_ = std::min(0.0, model.turnPass() - model.straightPass());
  const double v_s = kinematics.straight_speed_mps;
  const std::size_t stations = map.stationCount();
  offsets_.reserve(stations + 1);
  targets_.reserve(2 * map.segmentCount());
  arc_bound_s_.reserve(2 * map.segmentCount());
  for (StationIndex s = 0; s < stations; ++s) {
    offsets_.push_back(static_cast<std::uint32_t>(targets_.size()));
    // Searched from the goal backwards: s → t is kept when t → s may be driven.
    for (const track::Adjacent& adjacent : map.neighbours(s)) {
      if (!map.segments()[adjacent.segment].allowsFrom(adjacent.station)) continue;
      targets_.push_back(adjacent.station);
      // Clamped at 0 so that a (rejected elsewhere) too-short segment cannot
      // make a negative weight here.
      arc_bound_s_.push_back(
          std::max(0.0, map.segments()[adjacent.segment].length_m / v_s + delta_s_));
    }
  }
  offsets_.push_back(static_cast<std::uint32_t>(targets_.size()));
  heap_.reserve(stations);
}

void GoalDistanceBuilder::build(StationIndex goal, GoalDistanceTable& table) {
  if (goal >= stationCount()) throwBadStation("GoalDistanceBuilder::build", goal, stationCount());
  std::vector<Duration>& distance = table.lower_bound_s_;
  distance.assign(stationCount(), common::kInfiniteTime);
  table.goal_ = goal;

  // Lazy deletion: a station may sit in the heap more than once; stale entries
  // (key above the settled distance) are skipped when popped.
  const auto later = [](const HeapEntry& a, const HeapEntry& b) { return a.key > b.key; };
  heap_.clear();
  distance[goal] = 0.0;
  heap_.push_back(HeapEntry{0.0, goal});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const HeapEntry top = heap_.back();
    heap_.pop_back();
    if (top.key > distance[top.station]) continue;
    const std::uint32_t end = offsets_[top.station + 1];
    for (std::uint32_t a = offsets_[top.station]; a < end; ++a) {
      const StationIndex next = targets_[a];
      const Duration candidate = top.key + arc_bound_s_[a];
      if (candidate < distance[next]) {
        distance[next] = candidate;
        heap_.push_back(HeapEntry{candidate, next});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }
}

GoalDistanceTable GoalDistanceBuilder::build(StationIndex goal) {
  GoalDistanceTable table;
  build(goal, table);
  return table;
}

GoalDistanceCache::GoalDistanceCache(const track::TrackMap& map,
                                     const track::Kinematics& kinematics, std::size_t capacity)
    : builder_(map, kinematics), capacity_(capacity) {
  if (capacity == 0) {
    throw std::invalid_argument("[GoalDistanceCache::GoalDistanceCache] capacity must be >= 1");
  }
}

std::shared_ptr<const GoalDistanceTable> GoalDistanceCache::get(StationIndex goal) {
  if (goal >= builder_.stationCount()) {
    throwBadStation("GoalDistanceCache::get", goal, builder_.stationCount());
  }
  const auto found = index_.find(goal);
  if (found != index_.end()) {
    ++hits_;
    entries_.splice(entries_.begin(), entries_, found->second);  // now most recent
    return entries_.front().second;
  }
  ++misses_;
  std::shared_ptr<GoalDistanceTable> table;
  if (entries_.size() >= capacity_) {
    Entry& oldest = entries_.back();
    if (oldest.second.use_count() == 1) table = std::move(oldest.second);  // reuse its storage
    index_.erase(oldest.first);
    entries_.pop_back();
  }
  if (!table) table = std::make_shared<GoalDistanceTable>();
  builder_.build(goal, *table);
  entries_.emplace_front(goal, table);
  index_.emplace(goal, entries_.begin());
  return table;
}

void GoalDistanceCache::clear() {
  entries_.clear();
  index_.clear();
}

}  // namespace rail_planner::routing
