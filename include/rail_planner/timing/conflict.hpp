#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::timing {

/// The kinds of conflict between timed routes (paper Section 2.1.4, ERRATA 11).
enum class ConflictKind {
  Node,               ///< two robots pass one station zone at overlapping times
  Occupying,          ///< a robot comes into a zone another holds (parked, waiting, standing)
  OppositeDirection,  ///< opposite occupancies of one segment meet
  Capacity,           ///< more same-direction robots on a segment than it holds
  Fifo,               ///< same direction: a robot entered later and leaves earlier (overtaking)
  Closure             ///< a robot on closed track (a faulted robot's station or segment)
};

inline constexpr std::size_t kConflictKindCount = 6;
/// A visit index that is not known (e.g. the other party is a reservation, not an itinerary).
inline constexpr std::size_t kNoVisit = std::numeric_limits<std::size_t>::max();

/// "node", "occupying", "opposite_direction", "capacity", "fifo", "closure"
/// (the spellings of validation::toString(ViolationKind)).
const char* toString(ConflictKind kind);

/**
 * One conflict: its kind, the robots, the place and the time span.
 *
 * Robot order: Node and OppositeDirection by entry (earlier first); Occupying
 * [0] the robot that comes in, [1] the one holding the zone; Fifo [0] entered
 * first and leaves last, [1] entered later and leaves first; Capacity every
 * robot on the segment in that direction during the excess; Closure [0] the
 * robot on the closed track, [1] the closure's cause when there is one.
 * `visits` is parallel to `robots`: the index of the visit at the station (or
 * of the visit the segment is driven from) in that robot's itinerary, kNoVisit
 * when unknown (a closure's cause, a capacity episode).
 */
struct Conflict {
  ConflictKind kind = ConflictKind::Node;
  std::vector<common::RobotId> robots;
  std::vector<std::size_t> visits;
  /// For ConflictDetector::detect(): the positions of the robots' itineraries in
  /// the input (parallel to `robots`; kNoVisit for a closure's cause).
  std::vector<std::size_t> itineraries;

  common::StationIndex station = common::kNoStation;  ///< station conflicts
  common::SegmentIndex segment = common::kNoSegment;  ///< segment conflicts
  common::StationIndex from = common::kNoStation;     ///< direction of robots[0] on the segment
  common::StationIndex to = common::kNoStation;

  common::Time t_begin = 0.0;
  common::Time t_end = 0.0;  ///< kInfiniteTime when a parked robot is involved

  bool atStation() const { return station != common::kNoStation; }
  /// True when `robot` is one of the parties.
  bool involves(common::RobotId robot) const;

  /// One line, e.g. "opposite_direction: robots 5 and 6 on 76-141 during [12.3, 18.0] s".
  /// @param map the track (for the user's station ids)
  /// @return the line without a newline
  std::string describe(const track::TrackMap& map) const;
};

/// Number of conflicts of each kind, indexed by ConflictKind.
std::vector<std::size_t> countByKind(const std::vector<Conflict>& conflicts);

}  // namespace rail_planner::timing
