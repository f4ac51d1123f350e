#include "planning/internal/arc_bounds.hpp"

#include <algorithm>
#include <stdexcept>

namespace rail_planner::planning::internal {

using common::kInfiniteTime;
using common::StationIndex;

ArcBoundCache::ArcBoundCache(const SearchGraph& graph, double t_s, double t_g, double t_e,
                             std::size_t capacity)
    : graph_(&graph), t_s_(t_s), t_g_(t_g), t_e_(t_e), bounds_(capacity) {}

void ArcBoundCache::clear() { bounds_.clear(); }

const std::vector<double>& ArcBoundCache::get(StationIndex goal) {
  if (goal >= graph_->stationCount()) {
    throw std::out_of_range("[ArcBoundCache::get] goal index out of range");
  }
  return bounds_.get(goal, [this](StationIndex g, std::vector<double>& bound) { build(g, bound); });
}

double ArcBoundCache::stationBound(const std::vector<double>& bound, StationIndex station,
                                   StationIndex goal) const {
  if (station == goal) return t_e_;
  const SearchGraph& g = *graph_;
  double best = kInfiniteTime;
  for (std::uint32_t c = g.arc_begin[station]; c < g.arc_begin[station + 1]; ++c) {
    best = std::min(best, bound[g.arc_reverse[c]]);  // arcs into the station
  }
  return best;
}

void ArcBoundCache::build(StationIndex goal, std::vector<double>& bound) {
  const SearchGraph& g = *graph_;
  bound.assign(g.arcCount(), kInfiniteTime);
  const auto later = [](const HeapEntry& a, const HeapEntry& b) { return a.key > b.key; };
  heap_.clear();
  for (std::uint32_t c = g.arc_begin[goal]; c < g.arc_begin[goal + 1]; ++c) {
    const std::uint32_t into = g.arc_reverse[c];
    if (g.arc_allowed[into] == 0) continue;  // one-way away from the goal
    bound[into] = t_e_;
    heap_.push_back(HeapEntry{t_e_, into});
  }
  std::make_heap(heap_.begin(), heap_.end(), later);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const HeapEntry top = heap_.back();
    heap_.pop_back();
    const std::uint32_t b = top.arc;
    if (top.key > bound[b]) continue;
    const StationIndex p = g.arc_source[b];
    const std::uint32_t k = b - g.arc_begin[p];
    const double tail = g.arc_gap[b] + top.key;
    for (std::uint32_t c = g.arc_begin[p]; c < g.arc_begin[p + 1]; ++c) {
      const std::uint32_t a = g.arc_reverse[c];  // an arc into p
      if (g.arc_allowed[a] == 0) continue;
      const bool turn = g.turn_flag[g.turn_offset[a] + k] != 0;
      const double candidate = (turn ? t_g_ : t_s_) + tail;
      if (candidate < bound[a]) {
        bound[a] = candidate;
        heap_.push_back(HeapEntry{candidate, a});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }
}

}  // namespace rail_planner::planning::internal
