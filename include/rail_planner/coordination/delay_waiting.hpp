#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/routing/occupancy_weights.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::coordination {

/**
 * Where a robot (re)plans from: the part of its itinerary that can no longer
 * change, and the station zone it is in (or, if it is on a segment, the one it
 * is driving into) when the plan is made.
 */
struct Anchor {
  std::vector<timing::Visit> prefix;               ///< visits before the anchor, kept as they are
  common::StationIndex station = common::kNoStation;
  common::Time t_in = 0.0;                         ///< since when it is in that zone (fixed)
  common::Time earliest_departure = 0.0;           ///< it cannot leave before (release, delay, fault)
  /// The pass through the anchor that earliest_departure was reckoned for (a
  /// late robot's: the one its plan had when it said how late it leaves);
  /// a route that passes the anchor more slowly leaves the difference later
  /// (the robot has not driven that part of its pass). Unset: any pass.
  std::optional<timing::PassKind> departure_pass;
  /// When its plan may have it stand centred in the zone (a re-plan's now, or
  /// when its plan had it set off): its rear cannot be out before this plus
  /// the rest of its pass from the centre (WindowModel::exitFromCentre() of
  /// the new route's pass). -inf: no such bound.
  common::Time centred_at = -common::kInfiniteTime;
  common::Time release = 0.0;                      ///< the request's release: travel_time counts from it
};

/// The outcome of scheduleFixedRoute(): an itinerary, or why there is none.
struct FixedRouteSchedule {
  bool feasible = false;
  timing::Itinerary itinerary;  ///< the prefix, then the timed route (when feasible)
  std::string reason;           ///< why not (when infeasible)
  explicit operator bool() const { return feasible; }
};

/**
 * Delay waiting (paper Section 2.1.4, ERRATA 12a): the same route, with the
 * least waiting at stations that makes it conflict-free against a table.
 *
 * A search over (route position, free gap of that station) with the earliest
 * arrival per state, in the safe-interval manner: it waits only inside station
 * zones, never on open track; each segment is entered at the earliest time the
 * table admits (opposite direction, capacity, FIFO, closures); the goal window
 * is open-ended (the robot parks). Since a later arrival in the same gap can do
 * nothing an earlier one cannot (it may always wait longer), the first arrival
 * at the goal is the least total waiting for this route, and the robot leaves
 * every station as early as it can: it waits at the last station before the
 * place of conflict, as the paper's robot waits at station 60. Cost: O(Σ gaps
 * of the route's stations × log reservations).
 *
 * @param map the track
 * @param model the window terms the table was built with
 * @param table the reservations to respect; must not hold the robot itself
 * @param anchor where the robot plans from
 * @param route the stations from anchor.station (first) to the goal (last),
 *        each joined to the next
 * @param robot, priority copied into the itinerary
 * @param occupancy eq. (7) node occupancy for the itinerary's weighted distance
 *        (nullptr: weighted distance = distance)
 * @return the itinerary (metrics filled), or infeasible with the reason
 * A route that drives a one-way segment against its direction (from the
 * anchor on) is infeasible, with that reason.
 *
 * @throw std::invalid_argument when the route is empty, does not start at the
 *        anchor, or has stations that are not joined
 */
FixedRouteSchedule scheduleFixedRoute(const track::TrackMap& map, const timing::WindowModel& model,
                                      const reservation::ReservationTable& table,
                                      const Anchor& anchor,
                                      const std::vector<common::StationIndex>& route,
                                      common::RobotId robot, int priority,
                                      const routing::NodeOccupancy* occupancy = nullptr);

/**
 * Fills an itinerary's metrics from its visits: departure (first t_out),
 * arrival (t_in of the goal + t_e), travel_time (arrival − release), waiting
 * (Σ of the windows beyond their passes, the goal's excluded, the first
 * counted from the release: standing at the start before it is no waiting), distance,
 * weighted distance (eq. 8 per edge with `occupancy`, else = distance), turns.
 * @param map the track
 * @param model the window terms
 * @param itinerary visits set; metrics are overwritten
 * @param release when the request was released
 * @param occupancy node occupancy, may be nullptr
 * @throw std::invalid_argument when consecutive visits are not joined
 */
void fillItineraryMetrics(const track::TrackMap& map, const timing::WindowModel& model,
                          timing::Itinerary& itinerary, common::Time release,
                          const routing::NodeOccupancy* occupancy = nullptr);

}  // namespace rail_planner::coordination
