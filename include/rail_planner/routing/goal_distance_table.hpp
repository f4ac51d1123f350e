#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::routing {

/**
 * Lower bounds on the travel time from every station to one goal: the A*
 * heuristic of the time-window planner.
 *
 * What the bound is. The Table 1 travel time of a route s0..sn (as
 * timing::computeRouteTiming gives it, without waiting) telescopes to
 * Σ L_jk / v_s + turns · (t_g − t_s): each move costs L / v_s and each turn
 * pass adds t_g − t_s. The table holds h(v) = the least Σ (L / v_s + δ) over
 * the paths from v to the goal, with δ = min(0, t_g − t_s), and h(goal) = 0.
 * With the usual v_g <= v_s, t_g > t_s and δ = 0: h is the shortest distance
 * over v_s, with no turn penalties.
 *
 * Admissible: for every route from v to the goal, h(v) <= its travel time
 * (a route of n moves has at most n − 1 turns, and δ <= 0). Waiting only adds.
 * Consistent: for every move u → v, h(u) <= c(u → v) + h(v), where
 * c(u → v) = L_uv / v_s + [turn at u] · (t_g − t_s) is the move's share of the
 * travel time; c >= L_uv / v_s + δ, the edge weight of the search.
 * Unreachable stations hold common::kInfiniteTime.
 */
class GoalDistanceTable {
 public:
  GoalDistanceTable() = default;

  /// The goal the table is for (kNoStation for a default-constructed table).
  common::StationIndex goal() const { return goal_; }
  std::size_t size() const { return lower_bound_s_.size(); }
  bool empty() const { return lower_bound_s_.empty(); }

  /// h(s), unchecked (hot path).
  common::Duration operator[](common::StationIndex s) const { return lower_bound_s_[s]; }
  /// h(s). @throw std::out_of_range on a bad index
  common::Duration at(common::StationIndex s) const;
  /// False when no path joins s to the goal. @throw std::out_of_range on a bad index
  bool reachable(common::StationIndex s) const;
  /// All bounds, indexed by StationIndex.
  const std::vector<common::Duration>& values() const { return lower_bound_s_; }

 private:
  friend class GoalDistanceBuilder;
  common::StationIndex goal_ = common::kNoStation;
  std::vector<common::Duration> lower_bound_s_;
};

/**
 * Builds GoalDistanceTables: one Dijkstra from the goal over the (undirected)
 * track with a binary heap on flat arrays, O(E log V). The flattened graph and
 * the heap are kept between builds, and a table passed back in is refilled in
 * place. Not thread-safe: one builder per thread. The map must not change.
 */
class GoalDistanceBuilder {
 public:
  /// @param map the track (flattened here; not referenced afterwards)
  /// @param kinematics v_s, v_g, L_a, L_n for the edge bounds
  /// @throw std::invalid_argument when kinematics.problems() is not empty
  GoalDistanceBuilder(const track::TrackMap& map, const track::Kinematics& kinematics);

  std::size_t stationCount() const { return offsets_.size() - 1; }
  /// δ = min(0, t_g − t_s): each arc of the search weighs L / v_s + δ.
  double turnAllowance() const { return delta_s_; }

  /**
   * Fills `table` for `goal`, reusing its storage.
   * @param goal the goal station index
   * @param table the output
   * @throw std::out_of_range when goal is not a station
   */
  void build(common::StationIndex goal, GoalDistanceTable& table);

  /// As build(goal, table), into a new table.
  /// @throw std::out_of_range when goal is not a station
  GoalDistanceTable build(common::StationIndex goal);

 private:
  struct HeapEntry {
    common::Duration key;
    common::StationIndex station;
  };

  std::vector<std::uint32_t> offsets_;            // CSR rows, stationCount()+1
  std::vector<common::StationIndex> targets_;
  std::vector<common::Duration> arc_bound_s_;     // L / v_s + δ
  common::Duration delta_s_ = 0.0;
  std::vector<HeapEntry> heap_;                   // lazy-deletion binary heap
};

/**
 * A bounded cache of GoalDistanceTables keyed by goal station, least recently
 * used evicted first, so that many queries to the same goal build its table
 * once. Tables are handed out as shared_ptr: one stays valid after eviction.
 * Not thread-safe.
 */
class GoalDistanceCache {
 public:
  /// @param map the track (flattened by the builder)
  /// @param kinematics the Table 1 parameters
  /// @param capacity the most tables kept, >= 1
  /// @throw std::invalid_argument when capacity is 0 or the kinematics are invalid
  GoalDistanceCache(const track::TrackMap& map, const track::Kinematics& kinematics,
                    std::size_t capacity);

  /**
   * The table for `goal`, built on a miss (evicting the least recently used
   * table when full; its storage is reused when no one else holds it).
   * @param goal the goal station index
   * @return the table, never null
   * @throw std::out_of_range when goal is not a station
   */
  std::shared_ptr<const GoalDistanceTable> get(common::StationIndex goal);

  /// True when the table for goal is cached (does not count as a use).
  bool contains(common::StationIndex goal) const { return index_.count(goal) != 0; }
  std::size_t size() const { return entries_.size(); }
  std::size_t capacity() const { return capacity_; }
  std::uint64_t hits() const { return hits_; }
  std::uint64_t misses() const { return misses_; }
  /// Drops every table (counters are kept).
  void clear();

 private:
  using Entry = std::pair<common::StationIndex, std::shared_ptr<GoalDistanceTable>>;

  GoalDistanceBuilder builder_;
  std::size_t capacity_;
  std::list<Entry> entries_;  // most recently used first
  std::unordered_map<common::StationIndex, std::list<Entry>::iterator> index_;
  std::uint64_t hits_ = 0;
  std::uint64_t misses_ = 0;
};

}  // namespace rail_planner::routing
