#pragma once

#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::timing {

/// The window during which a robot holds one station zone.
struct StationWindow {
  common::StationIndex station = common::kNoStation;
  common::Time t_in = 0.0;   ///< front enters the zone (start: the departure time)
  common::Time t_out = 0.0;  ///< rear leaves the zone (kInfiniteTime while parked)
  PassKind pass = PassKind::Straight;
  common::Duration wait = 0.0;  ///< time stopped in this zone beyond the pass itself
};

/// The interval during which a robot is on the open part of a segment.
struct SegmentOccupancy {
  common::SegmentIndex segment = common::kNoSegment;
  common::StationIndex from = common::kNoStation;  ///< direction of travel: from → to
  common::StationIndex to = common::kNoStation;
  common::Time t_enter = 0.0;  ///< front leaves the zone of `from`: t_out(from) − L_a/v
  common::Time t_exit = 0.0;   ///< rear enters the zone of `to`:  t_in(to) + L_a/v
};

/// All windows of one route, and its totals.
struct RouteTiming {
  std::vector<StationWindow> stations;      ///< one per route station, in order
  std::vector<SegmentOccupancy> segments;   ///< one per driven segment, in order
  common::Time departure = 0.0;             ///< when the robot may leave its start
  common::Time arrival = 0.0;               ///< centred at the goal: t_in(goal) + t_e
  common::Duration travel_time = 0.0;       ///< arrival − departure, waits included
  common::Duration waiting = 0.0;           ///< sum of waits
  double distance_m = 0.0;
  int turns = 0;
};

/**
 * Computes the Table 1 windows of a route (ERRATA 3-9).
 *
 * @param map the track
 * @param model the time-window terms
 * @param route consecutive stations, each joined to the next by a segment
 * @param departure the time the robot is released at route.front()
 * @param waits optional, one per route station: extra time stopped inside that
 *        station's zone (at the start it delays the departure; at the goal it is
 *        ignored); empty means no waiting
 * @param park_at_goal when true the goal window is open-ended (ERRATA 9);
 *        otherwise it ends at the arrival
 * @return the windows and totals
 * @throw std::invalid_argument on an empty route, non-adjacent stations, a
 *        negative or non-finite wait, or a waits vector of the wrong size
 */
RouteTiming computeRouteTiming(const track::TrackMap& map, const WindowModel& model,
                               const std::vector<common::StationIndex>& route,
                               common::Time departure,
                               const std::vector<common::Duration>& waits = {},
                               bool park_at_goal = true);

/// The pass kind of route[i] (Start, Goal, Only, or Straight/Turn by heading change).
PassKind passKindAt(const track::TrackMap& map, const track::Kinematics& kinematics,
                    const std::vector<common::StationIndex>& route, std::size_t i);

}  // namespace rail_planner::timing
