#pragma once

#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::track {

/**
 * The strongly connected component of every station, driving one-way
 * segments only their way (Kosaraju, iterative): two stations with the same
 * label reach each other. On a two-way map these are the connected components.
 */
std::vector<int> drivingComponents(const TrackMap& map);

/// Whether `to` can be reached from `from` driving one-way segments only their
/// way; `component` is drivingComponents(map), which answers most queries.
bool reachableDriving(const TrackMap& map, const std::vector<int>& component, common::StationIndex from,
                      common::StationIndex to);

}  // namespace rail_planner::track
