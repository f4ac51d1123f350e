#pragma once

#include <cstdint>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "planning/internal/goal_lru.hpp"
#include "planning/internal/search_graph.hpp"

namespace rail_planner::planning::internal {

/**
 * Turn-aware lower bounds to a goal, per arrival arc: R[a] for a = q → p is
 * the least time from the robot's front entering zone p (having come along
 * a) to its arrival at the goal on the free track, over every way on: t_e
 * when p is the goal, else min over the arcs b = p → s of pass(a, b) +
 * segmentGap(b) + R[b], where pass(a, b) is t_s or t_g as the pass a → b
 * turns. This is the Table 1 time of the route exactly (no waiting), so it is
 * admissible and consistent for the time-window search, and exact when no one
 * else is in the way. One reverse Dijkstra over the arcs per goal (the arc
 * line graph: Σ in-degree · out-degree transitions), cached per goal, least
 * recently used evicted.
 */
class ArcBoundCache {
 public:
  /// @param t_s, t_g, t_e the Table 1 passes
  ArcBoundCache(const SearchGraph& graph, double t_s, double t_g, double t_e, std::size_t capacity);

  /// R for `goal` (built on a miss), indexed by arc. Valid until the next get().
  /// @throw std::out_of_range on a bad goal index
  const std::vector<double>& get(common::StationIndex goal);

  /// min over the ways on from p after arriving by `arc`, for straight (turn
  /// == false) or turning passes at p (kInfiniteTime when there is none).
  double classBound(const std::vector<double>& bound, std::uint32_t arc, bool turn) const {
    const SearchGraph& g = *graph_;
    const common::StationIndex p = g.arc_target[arc];
    const std::uint8_t* flags = g.turn_flag.data() + g.turn_offset[arc];
    const std::uint32_t first = g.arc_begin[p];
    double best = common::kInfiniteTime;
    for (std::uint32_t b = first; b < g.arc_begin[p + 1]; ++b) {
      if ((flags[b - first] != 0) != turn) continue;
      const double candidate = (turn ? t_g_ : t_s_) + g.arc_gap[b] + bound[b];
      if (candidate < best) best = candidate;
    }
    return best;
  }

  /// A lower bound from the front entering zone `station` (by any arc) to the
  /// arrival: t_e at the goal, else min over the arcs into it.
  double stationBound(const std::vector<double>& bound, common::StationIndex station,
                      common::StationIndex goal) const;

  void clear();
  std::size_t size() const { return bounds_.size(); }

 private:
  void build(common::StationIndex goal, std::vector<double>& bound);

  const SearchGraph* graph_;
  double t_s_, t_g_, t_e_;
  GoalLru<std::vector<double>> bounds_;
  struct HeapEntry {
    double key;
    std::uint32_t arc;
  };
  std::vector<HeapEntry> heap_;
};

}  // namespace rail_planner::planning::internal
