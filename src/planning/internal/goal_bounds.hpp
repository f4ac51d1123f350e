#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "planning/internal/goal_lru.hpp"
#include "planning/internal/search_containers.hpp"
#include "planning/internal/search_graph.hpp"

namespace rail_planner::planning::internal {

/**
 * Lower bounds on the time to a goal, per station: the A* heuristic, with the
 * exact semantics of routing::GoalDistanceTable (h(v) = the least
 * Σ (L / v_s + δ) over the paths from v to the goal, δ = min(0, t_g − t_s),
 * h(goal) = 0, kInfiniteTime when unreachable; admissible and consistent, see
 * routing/goal_distance_table.hpp).
 *
 * Why the planner has its own: on tracks whose segments all have one length
 * (every raster and Moving AI map) every arc weighs the same, and a
 * breadth-first search gives the same table in a fraction of the time of a
 * Dijkstra. Building the goal tables was a third of a MAPF run on den520d.
 * Other tracks get a binary-heap Dijkstra. Tables are cached per goal, least
 * recently used evicted, with their storage reused.
 */
class GoalBoundCache {
 public:
  /// A read-only view of one goal's bounds (valid until the next get()).
  class Bounds {
   public:
    double operator[](common::StationIndex s) const {
      if (times_ != nullptr) return times_[s];
      const std::uint32_t hops = hops_[s];
      return hops == kUnreached ? common::kInfiniteTime : hops * step_;
    }

   private:
    friend class GoalBoundCache;
    const double* times_ = nullptr;
    const std::uint32_t* hops_ = nullptr;
    double step_ = 0.0;
  };
  static constexpr std::uint32_t kUnreached = 0xffffffffu;

  /// @param graph the flattened track; @param v_s straight speed; @param delta δ <= 0
  GoalBoundCache(const SearchGraph& graph, double v_s, double delta, std::size_t capacity);

  /// The bounds for `goal` (built on a miss). Valid until the next get().
  /// @throw std::out_of_range on a bad goal index
  Bounds get(common::StationIndex goal);

  void clear();
  std::size_t size() const { return tables_.size(); }
  bool uniform() const { return uniform_; }

 private:
  // Uniform tracks keep hop counts (4 bytes a station, times = hops · step),
  // others the times themselves.
  struct Table {
    std::vector<double> times;
    std::vector<std::uint32_t> hops;
  };
  void build(common::StationIndex goal, Table& table);
  Bounds view(const Table& table) const;

  const SearchGraph* graph_;
  std::vector<double> arc_bound_;  // L / v_s + δ, clamped at 0
  bool uniform_ = true;
  double uniform_bound_ = 0.0;
  GoalLru<Table> tables_;
  std::vector<common::StationIndex> queue_;
  struct HeapEntry {
    double key;
    common::StationIndex station;
  };
  struct Nearer {
    bool operator()(const HeapEntry& a, const HeapEntry& b) const { return a.key < b.key; }
  };
  // 4-ary (shallower than std::push_heap's binary heap). The order in which
  // equal keys pop does not change the distances, so neither do the tables.
  QuaternaryHeap<HeapEntry, Nearer> heap_;
};

}  // namespace rail_planner::planning::internal
