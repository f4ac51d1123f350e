#pragma once

#include <cmath>
#include <string>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner_adapters/expected.hpp"

namespace rail_planner_adapters::internal {

/// The index of station `id`, or an error "<what> <id> is not a station of the track".
inline Expected<rail_planner::common::StationIndex> stationIndex(const rail_planner::track::TrackMap& map,
                                                                rail_planner::common::StationId id,
                                                                const std::string& what) {
  if (const auto index = map.findStation(id)) return *index;
  return conversionError(what, " ", id, " is not a station of the track");
}

/// The id of station index `index`, or an error naming `what`.
inline Expected<rail_planner::common::StationId> stationId(const rail_planner::track::TrackMap& map,
                                                          rail_planner::common::StationIndex index,
                                                          const std::string& what) {
  if (index < map.stationCount()) return map.station(index).id;
  return conversionError(what, ": station index ", index, " is outside the track (",
                         map.stationCount(), " stations)");
}

/// True for a finite value that is not negative.
inline bool finiteNonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

}  // namespace rail_planner_adapters::internal
