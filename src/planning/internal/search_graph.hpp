#pragma once

#include <cstdint>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning::internal {

/**
 * The track flattened for the planner's inner loop: directed arcs in CSR form
 * (the k-th neighbour of station s is arc arc_begin[s] + k, as in
 * TrackMap::neighbours()), per-arc constants, and whether each pass
 * in-arc → out-arc turns, so the search never calls atan2.
 */
struct SearchGraph {
  std::vector<std::uint32_t> arc_begin;         // stationCount()+1
  std::vector<common::StationIndex> arc_source;
  std::vector<common::StationIndex> arc_target;
  std::vector<common::SegmentIndex> arc_segment;
  std::vector<double> arc_length;
  std::vector<double> arc_gap;                  // segmentGap(L): time in neither zone
  std::vector<double> arc_weighted;             // (1 + f(target)) · L, eq. (8) per edge
  /// For arc a = q → p: turn_flag[turn_offset[a] + k] is 1 when the pass
  /// q → p → (k-th neighbour of p) turns.
  std::vector<std::uint32_t> turn_offset;
  std::vector<std::uint8_t> turn_flag;
  /// For arc a = q → p: bit 0 when some pass through p after a is straight,
  /// bit 1 when some pass turns (p always has a way on: back along a).
  std::vector<std::uint8_t> arc_classes;

  std::size_t stationCount() const { return arc_begin.size() - 1; }
  std::size_t arcCount() const { return arc_target.size(); }
};

/// Builds the flat graph. @param occupancy f per station (empty: 0)
SearchGraph buildSearchGraph(const track::TrackMap& map, const timing::WindowModel& model,
                             const std::vector<double>& occupancy);

}  // namespace rail_planner::planning::internal
