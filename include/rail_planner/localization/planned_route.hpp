#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::localization {

/// The robot is planned to be at `station` at `time`.
struct RouteWaypoint {
  common::Time time = 0.0;
  common::StationIndex station = common::kNoStation;
};

/**
 * Where a robot is expected to be along its itinerary, as arc length along the
 * route against time. It is built from a plain list of (time, station)
 * waypoints, so it does not depend on the planner: consecutive waypoints at
 * different stations must be joined by a segment (driven at constant speed);
 * two consecutive waypoints at the same station are a wait there.
 *
 * From a timing::Itinerary, one way is a waypoint (t_in + L_n / 2v, station)
 * and (t_out − L_n / 2v, station) per visit; any monotone times work.
 */
class PlannedRoute {
 public:
  /// One driven segment of the route.
  struct Leg {
    common::SegmentIndex segment = common::kNoSegment;
    common::StationIndex from = common::kNoStation;
    common::StationIndex to = common::kNoStation;
    double s_begin_m = 0.0;
    double s_end_m = 0.0;
    common::Time t_begin = 0.0;
    common::Time t_end = 0.0;
  };

  /// @param map the track (must outlive the route)
  /// @param waypoints at least one, times non-decreasing
  /// @throw std::invalid_argument on no waypoints, decreasing or non-finite
  ///        times, or consecutive stations that are not joined;
  ///        std::out_of_range on an unknown station index
  PlannedRoute(const track::TrackMap& map, std::vector<RouteWaypoint> waypoints);

  /// A route through `stations` reaching each at `times` (same sizes).
  /// @throw as the constructor, and std::invalid_argument on a size mismatch
  static PlannedRoute fromStations(const track::TrackMap& map,
                                   const std::vector<common::StationIndex>& stations,
                                   const std::vector<common::Time>& times);

  double length_m() const { return knots_.back().second; }
  common::Time startTime() const { return knots_.front().first; }
  common::Time endTime() const { return knots_.back().first; }
  const std::vector<Leg>& legs() const { return legs_; }
  const std::vector<RouteWaypoint>& waypoints() const { return waypoints_; }

  /// Planned arc length at time t (the start before the first waypoint, the end after the last).
  double expectedArcLength(common::Time t) const;
  /// Planned speed along the route at time t (0 while waiting or outside the plan).
  double expectedSpeed(common::Time t) const;

  /// The earliest and latest planned times at arc length s (equal unless the
  /// plan waits there); s is clamped to [0, length].
  std::pair<common::Time, common::Time> plannedTimesAt(double s_m) const;

  /// Schedule delay of a robot at arc length s at time t: t − (latest planned
  /// time at s) when late (> 0), t − (earliest planned time at s) when early
  /// (< 0), 0 while it is where the plan has it. This is the input to the
  /// coordinator's "late" event.
  common::Duration delay(common::Time t, double s_m) const;

  /// The route's arc length of the point `fraction` (a→b of the TrackMap
  /// segment) on `segment`, on the leg using it nearest to `near_s_m` (a route
  /// may use a segment twice).
  /// @return nullopt when the route does not use the segment
  std::optional<double> arcLengthOn(common::SegmentIndex segment, double fraction, double near_s_m) const;

  /// The leg at arc length s (clamped), and the track point there.
  const Leg& legAt(double s_m) const;
  common::Point2 pointAt(double s_m) const;

  /// Segments of legs overlapping [s − radius, s + radius]: the ones a fix
  /// near arc length s should prefer.
  std::vector<common::SegmentIndex> segmentsNear(double s_m, double radius_m) const;

 private:
  const track::TrackMap* map_;
  std::vector<RouteWaypoint> waypoints_;
  std::vector<std::pair<common::Time, double>> knots_;  ///< (time, arc length), non-decreasing in both
  std::vector<Leg> legs_;
};

}  // namespace rail_planner::localization
