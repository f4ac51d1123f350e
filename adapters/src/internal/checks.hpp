#pragma once

#include <cmath>
#include <optional>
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

/// A plan time from a message must be finite and not before the plan epoch:
/// nullopt, or "<what> is not finite" / "<what> is 3 s before the plan epoch".
inline std::optional<ConversionError> checkPlanTime(const std::string& what, double t) {
  if (!std::isfinite(t)) return conversionError(what, " is not finite");
  if (t < 0.0) return conversionError(what, " is ", -t, " s before the plan epoch");
  return std::nullopt;
}

}  // namespace rail_planner_adapters::internal
