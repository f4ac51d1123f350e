#pragma once

#include <vector>

#include "rail_planner/common/types.hpp"

namespace rail_planner::timing {

/// One station on a timed route: the robot holds its zone during [t_in, t_out].
struct Visit {
  common::StationIndex station = common::kNoStation;
  common::Time t_in = 0.0;   ///< front enters the zone (first visit: since when it stands there)
  common::Time t_out = 0.0;  ///< rear leaves the zone; kInfiniteTime while parked (ERRATA 9)
};

/**
 * A robot's timed route: the plain result that the planner produces and the
 * validator, coordinator, simulator and writers consume.
 *
 * The visits are the primary data; segment occupancies follow from them and
 * the kinematics (ERRATA 6). It lives in timing/ rather than planning/ so the
 * validator can read it without depending on the planner (DESIGN.md).
 */
struct Itinerary {
  common::RobotId robot = 0;
  int priority = 1;
  std::vector<Visit> visits;          ///< consecutive stations, each joined to the next
  common::Time departure = 0.0;       ///< when the robot leaves its start (rear leaves: visits[0].t_out)
  common::Time arrival = 0.0;         ///< centred at the goal
  common::Duration travel_time = 0.0; ///< arrival − release time
  common::Duration waiting = 0.0;     ///< time stopped in zones beyond the passes (start wait included)
  double distance_m = 0.0;
  double weighted_distance = 0.0;     ///< eq. (8), per-edge form (ERRATA 1)
  int turns = 0;

  bool empty() const { return visits.empty(); }
  common::StationIndex start() const { return visits.front().station; }
  common::StationIndex goal() const { return visits.back().station; }
  /// The stations in order.
  std::vector<common::StationIndex> route() const {
    std::vector<common::StationIndex> stations;
    stations.reserve(visits.size());
    for (const Visit& visit : visits) stations.push_back(visit.station);
    return stations;
  }
};

}  // namespace rail_planner::timing
