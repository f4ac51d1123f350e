#pragma once

#include <optional>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner_adapters/expected.hpp"
#include "rail_planner_adapters/wire_codes.hpp"

namespace rail_planner_adapters {

/// Where a robot says it is on the rail, in the TrackMap's indices.
struct RailPosition {
  enum class Kind {
    Unknown,    ///< not stated (the planner uses where the plan has it)
    AtStation,  ///< its body is in the zone of `station`
    OnSegment   ///< on `segment`, driving from `from` to `to`, `offset_m` past `from`
  };
  Kind kind = Kind::Unknown;
  rail_planner::common::StationIndex station = rail_planner::common::kNoStation;
  rail_planner::common::SegmentIndex segment = rail_planner::common::kNoSegment;
  rail_planner::common::StationIndex from = rail_planner::common::kNoStation;
  rail_planner::common::StationIndex to = rail_planner::common::kNoStation;
  double offset_m = 0.0;  ///< in [0, segment length]

  bool operator==(const RailPosition& other) const;
  bool operator!=(const RailPosition& other) const { return !(*this == other); }
};

/// A rail position as the messages carry it: a location code and station ids.
struct RailPositionFields {
  int location = wire::kLocationUnknown;
  rail_planner::common::StationId station = 0;       ///< AtStation
  rail_planner::common::StationId segment_from = 0;  ///< OnSegment
  rail_planner::common::StationId segment_to = 0;    ///< OnSegment
  double offset_m = 0.0;                              ///< OnSegment: metres past segment_from
};

/**
 * Resolves a message's position against the map.
 * @param fields the location code and station ids
 * @param map the track
 * @return the position, or why not: an unknown location code or station, two
 *         stations not joined by a segment, an offset that is not finite or
 *         lies outside [0, length] (by more than 1e-6 m; within that it is clamped)
 */
Expected<RailPosition> toRailPosition(const RailPositionFields& fields,
                                      const rail_planner::track::TrackMap& map);

/**
 * The message form of a position.
 * @param position the position
 * @param map the track
 * @return the fields, or why not: an index outside the map, a segment that
 *         does not join `from` and `to`, an offset outside the segment
 */
Expected<RailPositionFields> toFields(const RailPosition& position,
                                      const rail_planner::track::TrackMap& map);

/// The point in the plane.
/// @param position the position
/// @param map the track
/// @return the station, or the point offset_m along the segment (on the
///         straight line between its stations); nullopt for Kind::Unknown or
///         indices outside the map
std::optional<rail_planner::common::Point2> pointOf(const RailPosition& position,
                                                    const rail_planner::track::TrackMap& map);

}  // namespace rail_planner_adapters
