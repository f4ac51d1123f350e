#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::validation {

/// What rule a plan breaks (paper Section 2.1.4, ERRATA 5-11).
enum class ViolationKind {
  Node,               ///< two robots' windows at one station overlap (both passing)
  Occupying,          ///< a robot comes into a zone another holds while parked or waiting
  OppositeDirection,  ///< opposite occupancies of one segment intersect
  Capacity,           ///< more same-direction robots on a segment than it holds
  Fifo,               ///< same direction: one robot entered before another and left after it
  Closure,            ///< a visit or occupancy meets a closed station or segment
  Kinematic,          ///< a single itinerary cannot be driven as written
  WrongWay            ///< a robot drives a one-way segment against its direction
};

inline constexpr std::size_t kViolationKindCount = 8;

/// "node", "occupying", "opposite_direction", "capacity", "fifo", "closure", "kinematic",
/// "wrong_way".
const char* toString(ViolationKind kind);

/**
 * One broken rule, with who, where and when.
 *
 * Place: station violations set `station` (and `station_id`); segment
 * violations set `segment`, and `from` → `to` is the direction of the first
 * robot in `robots` (for Kinematic on non-adjacent stations `segment` stays
 * kNoSegment and `from`, `to` are the two stations).
 *
 * Robot order, by kind:
 *  - Node, OppositeDirection: by entry time (earlier first);
 *  - Occupying: [0] the robot that came in, [1] the one holding the zone;
 *  - Fifo: [0] entered first and left last, [1] entered later and left first;
 *  - Capacity: every robot on the segment in that direction during the excess;
 *  - Closure: [0] the robot on the closed track, [1] the closure's cause (if any);
 *  - Kinematic, WrongWay: the robot alone.
 * `visits` is parallel to `robots` (for Capacity: empty): the index, in that
 * robot's itinerary, of the visit at the station, or of the visit the segment
 * is driven from.
 */
struct Violation {
  ViolationKind kind = ViolationKind::Node;
  std::vector<common::RobotId> robots;
  std::vector<std::size_t> visits;

  common::StationIndex station = common::kNoStation;
  common::StationId station_id = 0;
  common::SegmentIndex segment = common::kNoSegment;
  common::StationIndex from = common::kNoStation;
  common::StationIndex to = common::kNoStation;
  common::StationId from_id = 0;
  common::StationId to_id = 0;

  common::Time t_begin = 0.0;  ///< when the violation starts
  common::Time t_end = 0.0;    ///< when it ends (kInfiniteTime for parked robots)
  std::string detail;          ///< the numbers behind it, e.g. "window 0.4 s < straight pass 0.9 s"

  bool atStation() const { return station != common::kNoStation; }

  /// One human-readable line, e.g.
  /// "node: robots 3 and 7 at station 12 during [10.000, 11.500] s".
  /// @param map the track the plan is for (for station names)
  /// @return the line, without a trailing newline
  std::string describe(const track::TrackMap& map) const;
};

/// Everything validate() found. Empty means conflict-free.
struct ValidationReport {
  std::vector<Violation> violations;  ///< sorted by t_begin, then kind, then robots
  std::array<std::size_t, kViolationKindCount> counts{};  ///< per ViolationKind
  std::size_t robots_checked = 0;
  std::size_t visits_checked = 0;
  std::size_t occupancies_checked = 0;

  /// True when there is no violation: the definition of "conflict-free".
  bool ok() const { return violations.empty(); }
  /// Number of violations of one kind.
  std::size_t count(ViolationKind kind) const { return counts[static_cast<std::size_t>(kind)]; }
  /// "conflict-free: 12 robots, 340 visits, 328 segment occupancies" or
  /// "5 violations (2 node, 3 capacity): 12 robots, ...".
  std::string summary() const;
};

/// Tolerances and modes of validate().
struct ValidatorOptions {
  /// Two windows overlap when max(t_in) < min(t_out) − overlap_tolerance; opposite
  /// occupancies meet when max(start) <= min(end) + overlap_tolerance.
  common::Duration overlap_tolerance = common::kTimeEpsilon;
  /// Slack for the kinematic equalities: the open-track gap (L − L_a − L_n)/v_s and
  /// the minimum window lengths; also the margin by which a window must exceed
  /// its pass to count as waiting.
  common::Duration kinematic_tolerance = 1e-6;
  /// MAPF compatibility (issue 3 item 5): no turn cost, every pass between the
  /// start and the goal is a straight pass (as kinematics.turn_angle_deg = 180).
  bool turns_as_straight = false;

  /// The options for MAPF mode on unit cells (turns_as_straight).
  static ValidatorOptions mapf() {
    ValidatorOptions options;
    options.turns_as_straight = true;
    return options;
  }
};

/**
 * Checks a fleet's itineraries against the time-window rules, re-deriving every
 * station window and segment occupancy from the visits and the kinematics
 * (independent of the reservation table and the planner).
 *
 * Per itinerary (Kinematic): finite times, t_out >= t_in, an open-ended window
 * only at the last visit, each window at least its pass (t_0 at the start, t_s
 * straight, t_g turn, t_e at the goal, 0 for a one-station itinerary),
 * consecutive stations joined by a segment, and t_in(next) − t_out(prev) ==
 * (L − L_a − L_n)/v_s (no stopping on open track); WrongWay: a one-way segment
 * driven from its second end to its first. Across itineraries, per
 * station and per segment in time-sorted sweeps: Node / Occupying, opposite
 * directions, capacity min(max_robots_per_segment, floor(L/L_n)), FIFO, and
 * closures (the closure's cause is exempt). Empty itineraries (robots without
 * a plan) are skipped. Two itineraries are different robots even when they
 * carry the same id.
 *
 * Runs in O(N log N) in the total number of visits N, plus the violations found.
 *
 * @param map the track
 * @param kinematics the kinematics the plan was made with; must have no problems()
 * @param itineraries one per robot; station indices must be valid for `map`
 * @param closures closed track; indices must be valid for `map`
 * @param options tolerances, MAPF mode
 * @return every violation; ok() when conflict-free
 * @throw std::invalid_argument on invalid kinematics
 * @throw std::out_of_range on a station or closure index outside the map
 */
ValidationReport validate(const track::TrackMap& map, const track::Kinematics& kinematics,
                          const std::vector<timing::Itinerary>& itineraries,
                          const std::vector<timing::Closure>& closures = {},
                          const ValidatorOptions& options = {});

}  // namespace rail_planner::validation
