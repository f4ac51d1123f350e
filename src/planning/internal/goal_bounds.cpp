#include "planning/internal/goal_bounds.hpp"

#include <algorithm>
#include <stdexcept>

namespace rail_planner::planning::internal {

using common::kInfiniteTime;
using common::StationIndex;

GoalBoundCache::GoalBoundCache(const SearchGraph& graph, double v_s, double delta,
                               std::size_t capacity)
    : graph_(&graph), tables_(capacity) {
  arc_bound_.reserve(graph.arcCount());
  for (std::size_t a = 0; a < graph.arcCount(); ++a) {
    arc_bound_.push_back(std::max(0.0, graph.arc_length[a] / v_s + delta));
  }
  if (!arc_bound_.empty()) {
    uniform_bound_ = arc_bound_.front();
    uniform_ = std::all_of(arc_bound_.begin(), arc_bound_.end(),
                           [this](double b) { return b == uniform_bound_; });
  }
  queue_.reserve(graph.stationCount());
}

void GoalBoundCache::clear() { tables_.clear(); }

GoalBoundCache::Bounds GoalBoundCache::view(const Table& table) const {
  Bounds bounds;
  if (uniform_) {
    bounds.hops_ = table.hops.data();
    bounds.step_ = uniform_bound_;
  } else {
    bounds.times_ = table.times.data();
  }
  return bounds;
}

GoalBoundCache::Bounds GoalBoundCache::get(StationIndex goal) {
  if (goal >= graph_->stationCount()) {
    throw std::out_of_range("[GoalBoundCache::get] goal index out of range");
  }
  return view(tables_.get(goal, [this](StationIndex g, Table& table) { build(g, table); }));
}

void GoalBoundCache::build(StationIndex goal, Table& table) {
  const SearchGraph& g = *graph_;
  if (uniform_) {
    // Every arc weighs the same: breadth-first order is Dijkstra order. The
    // arcs into s are the reverses of the arcs out of s; a one-way segment
    // leads into s only when its reverse arc (t → s) is allowed.
    std::vector<std::uint32_t>& hops = table.hops;
    hops.assign(g.stationCount(), kUnreached);
    hops[goal] = 0;
    queue_.clear();
    queue_.push_back(goal);
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const StationIndex s = queue_[head];
      const std::uint32_t next = hops[s] + 1;
      for (std::uint32_t a = g.arc_begin[s]; a < g.arc_begin[s + 1]; ++a) {
        const StationIndex t = g.arc_target[a];
        if (hops[t] != kUnreached || g.arc_allowed[g.arc_reverse[a]] == 0) continue;
        hops[t] = next;
        queue_.push_back(t);
      }
    }
    return;
  }
  std::vector<double>& bound = table.times;
  bound.assign(g.stationCount(), kInfiniteTime);
  bound[goal] = 0.0;
  heap_.clear();
  heap_.push(HeapEntry{0.0, goal});
  while (!heap_.empty()) {
    const HeapEntry top = heap_.pop();
    if (top.key > bound[top.station]) continue;
    for (std::uint32_t a = g.arc_begin[top.station]; a < g.arc_begin[top.station + 1]; ++a) {
      const StationIndex t = g.arc_target[a];
      if (g.arc_allowed[g.arc_reverse[a]] == 0) continue;  // t → s runs against a one-way segment
      const double candidate = top.key + arc_bound_[a];
      if (candidate < bound[t]) {
        bound[t] = candidate;
        heap_.push(HeapEntry{candidate, t});
      }
    }
  }
}

}  // namespace rail_planner::planning::internal
