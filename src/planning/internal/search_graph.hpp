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
  /// For arc a = q → p: bit 0 when some pass through p after a onto an
  /// allowed arc is straight, bit 1 when some such pass turns (0 when p has
  /// no allowed way on: a one-way dead end).
  std::vector<std::uint8_t> arc_classes;
  std::vector<std::uint32_t> arc_reverse;       // the arc of the same segment the other way
  /// 1 when the arc may be driven, 0 when it runs against a one-way segment.
  /// Such arcs stay in the graph (arc_reverse and the turn rows need both
  /// ways of every segment) but are never expanded nor searched backwards.
  std::vector<std::uint8_t> arc_allowed;

  /// True when the track is a 4-connected lattice: every segment one length
  /// and axis-aligned, every station on integer lattice coordinates (all
  /// raster and Moving AI maps). Then each arc has a heading and the planner
  /// can bound the turns still needed (see turnsStillNeeded()).
  bool lattice = false;
  std::vector<std::int32_t> lattice_x;   // per station
  std::vector<std::int32_t> lattice_y;
  std::vector<std::uint8_t> arc_heading;  // per arc: 0 +x, 1 +y, 2 −x, 3 −y

  std::size_t stationCount() const { return arc_begin.size() - 1; }

  /**
   * On a lattice, a lower bound on the number of heading changes of any path
   * that leaves station `at` heading `heading` and ends at `goal`: 0 when the
   * goal is straight ahead (or here), 1 when it is ahead or beside off the
   * line, or straight behind, 2 when it is behind off the line. Each move
   * lowers it by at most 1, and only a heading change can lower it.
   */
  int turnsStillNeeded(common::StationIndex at, std::uint8_t heading,
                       common::StationIndex goal) const {
    static constexpr int kUx[4] = {1, 0, -1, 0};
    static constexpr int kUy[4] = {0, 1, 0, -1};
    const long dx = static_cast<long>(lattice_x[goal]) - lattice_x[at];
    const long dy = static_cast<long>(lattice_y[goal]) - lattice_y[at];
    const long forward = dx * kUx[heading] + dy * kUy[heading];
    const long lateral = -dx * kUy[heading] + dy * kUx[heading];
    if (lateral == 0) return forward >= 0 ? 0 : 1;
    return forward >= 0 ? 1 : 2;
  }
  std::size_t arcCount() const { return arc_target.size(); }
};

/// Builds the flat graph. @param occupancy f per station (empty: 0)
SearchGraph buildSearchGraph(const track::TrackMap& map, const timing::WindowModel& model,
                             const std::vector<double>& occupancy);

}  // namespace rail_planner::planning::internal
