#pragma once

#include <cstddef>
#include <optional>

#include "rail_planner/common/types.hpp"
#include "rail_planner/localization/planned_route.hpp"
#include "rail_planner/localization/rail_localizer.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::session {

/**
 * Where a robot's centre is on the rail, as the robot reports it or a rail
 * localizer estimates it: in a station's zone, or on a segment at an offset.
 */
struct RailPosition {
  common::StationIndex station = common::kNoStation;  ///< at this station (segment: kNoSegment)
  common::SegmentIndex segment = common::kNoSegment;  ///< or on this segment
  double offset_m = 0.0;  ///< on the segment, from its station `a` (TrackMap::Segment::a), in [0, length]
  /// On a segment: the end it drives toward, when known (onSegmentFrom():
  /// the end other than `from`); kNoStation: not stated.
  common::StationIndex toward = common::kNoStation;

  /// @return a position at a station
  static RailPosition atStation(common::StationIndex station);
  /// @return a position on a segment, `offset_m` from its station a
  static RailPosition onSegment(common::SegmentIndex segment, double offset_m);
  /**
   * A position on a segment given as metres past one of its stations, as the
   * ROS and LCM messages carry it.
   * @param map the track
   * @param segment the segment
   * @param from the station of the segment it is measured from
   * @param offset_past_from_m metres past `from`
   * @return the position (offset from the segment's station a), driving toward the other end
   * @throw std::out_of_range on a segment outside the map
   * @throw std::invalid_argument when `from` is not an end of the segment
   */
  static RailPosition onSegmentFrom(const track::TrackMap& map, common::SegmentIndex segment,
                                    common::StationIndex from, double offset_past_from_m);
  /**
   * @param estimate a RailLocalizer estimate (segment and fraction a→b)
   * @param map the track it was made on
   * @return the position on that segment
   * @throw std::out_of_range on a segment outside the map
   */
  static RailPosition fromEstimate(const localization::RailEstimate& estimate, const track::TrackMap& map);
};

/// How a reported position compares with the robot's windows.
enum class Progress {
  OnPlan,      ///< within the tolerances
  Late,        ///< behind its windows by more than the late tolerance
  Ahead,       ///< ahead of its windows by more than the ahead tolerance
  NotUnderway  ///< not monitored: it is held, faulted, stranded or has no route
};

/// "on_plan", "late", "ahead", "not_underway".
const char* toString(Progress progress);

/// The monitor's finding for one reported position.
struct ExecutionCheck {
  Progress progress = Progress::OnPlan;
  /// Schedule delay: > 0 behind its windows (late), < 0 ahead, 0 within
  /// half a station zone of where the plan has it then (see ExecutionMonitor).
  common::Duration delay_s = 0.0;
  double arc_length_m = 0.0;        ///< where it is along its itinerary's route
  std::size_t visit = 0;            ///< the visit whose zone its front is in or driving into
  common::StationIndex station = common::kNoStation;  ///< that visit's station
};

/// The late event a late check becomes (Coordinator::robotLate's arguments).
struct LateEvent {
  common::StationIndex where = common::kNoStation;  ///< the station it leaves later
  common::Duration delay = 0.0;                     ///< by how much (the schedule delay)
  common::Time now = 0.0;                           ///< when it is known to the coordinator
  /// False when the plan had the robot past its real station already at the
  /// last event: the delay is placed at the plan's station then instead.
  bool exact = true;
};

/**
 * The plan's motion of a robot as a localization::PlannedRoute (arc length
 * of its centre against time): from the windows of its itinerary, its centre
 * is at a station from t_in + pass/2 to t_out − pass/2 (the pass without
 * waiting, Table 1; at the start from t_in to t_out − t_0, at the goal from
 * the arrival t_in + t_e on) and drives the segments between at constant speed.
 *
 * @param map the track
 * @param model the Table 1 terms of the plan's kinematics
 * @param itinerary a non-empty itinerary on `map`
 * @return the route
 * @throw std::invalid_argument on an empty itinerary or one whose stations are not joined
 */
localization::PlannedRoute plannedRoute(const track::TrackMap& map, const timing::WindowModel& model,
                                        const timing::Itinerary& itinerary);

/**
 * The execution monitor: compares reported positions with a robot's windows
 * and says whether it is on plan, late or ahead, with tolerances. Pure (no
 * state): the fleet session keeps the plans and applies what it finds.
 *
 * A position is placed on the itinerary's route at the arc length s nearest
 * to where the plan has the robot at the report's time (a route may pass a
 * station twice). Its schedule delay allows half a station zone (L_n / 2) in
 * space, the planner's own unit: late by t − (the last time the plan has the
 * robot at s + L_n/2) when positive, ahead by t − (the first time at
 * s − L_n/2) when negative, else 0. So a robot in the zone the plan has it
 * wait in is on plan, and one reported "at a station" is anywhere in its zone.
 *
 * A late robot becomes Coordinator::robotLate(where, delay, now): `where` is
 * the visit its front is in or driving into (as the coordinator positions
 * robots), `delay` the schedule delay (everything from there on happens that
 * much later), `now` the report's time, or, when the plan has it past
 * `where` by then, the last instant the plan had it there (the front leaving
 * the zone). When even that is before the last event, the coordinator cannot
 * go back: the delay is placed at the station the plan has it at or driving
 * into at the last event instead (LateEvent::exact false; the stations in
 * between keep their windows). Either way the delay is at most how much
 * later than its window the robot's front can leave `where`, driving there
 * at v_s from where it is, and there is no event when that is within the
 * tolerance: an earlier event already moved the window, and the fixed
 * windows behind it cannot change (measured against those, every report
 * would delay it once more). Reports that come at least every tolerance
 * keep this rare. A robot late on its last segment (into its goal) makes no
 * event: the coordinator takes late events before the goal only.
 */
class ExecutionMonitor {
 public:
  /**
   * @param map the track (referenced; must outlive the monitor)
   * @param kinematics the plans' kinematics
   * @param late_tolerance_s late beyond this (> 0)
   * @param ahead_tolerance_s ahead beyond this (> 0)
   * @throw std::invalid_argument on invalid kinematics or a tolerance that is not finite and > 0
   */
  ExecutionMonitor(const track::TrackMap& map, const track::Kinematics& kinematics, double late_tolerance_s,
                   double ahead_tolerance_s);

  /**
   * @param itinerary the robot's plan
   * @param position where it is
   * @param t when
   * @return the finding; nullopt when the position is not on the itinerary's route
   * @throw std::invalid_argument on an empty itinerary, a non-finite time, a
   *        position that is neither a station nor a segment, or an offset
   *        outside [0, length]
   * @throw std::out_of_range on a station or segment outside the map
   */
  std::optional<ExecutionCheck> check(const timing::Itinerary& itinerary, const RailPosition& position,
                                      common::Time t) const;

  /**
   * check() for a position given as arc length along plannedRoute(itinerary)
   * (a rail localizer built on that route reports it so).
   * @throw std::invalid_argument on an empty itinerary or a non-finite time or arc length
   */
  ExecutionCheck checkArcLength(const timing::Itinerary& itinerary, double arc_length_m, common::Time t) const;

  /**
   * The late event of a late check (see the class comment).
   * @param itinerary the robot's plan the check was made on
   * @param check a check with Progress::Late
   * @param t the report's time
   * @param last_event the coordinator's time of its last event (−inf before any)
   * @return the event; nullopt when it is late on its last segment, or the
   *         plan has it at its goal by the last event, or the
   *         window of its station already waits for it within the tolerance
   */
  std::optional<LateEvent> lateEvent(const timing::Itinerary& itinerary, const ExecutionCheck& check,
                                     common::Time t, common::Time last_event) const;

  double lateTolerance() const { return late_tolerance_s_; }
  double aheadTolerance() const { return ahead_tolerance_s_; }

 private:
  ExecutionCheck classify(const timing::Itinerary& itinerary, const localization::PlannedRoute& route,
                          double arc_length_m, common::Time t) const;
  /// The event with its delay capped at visit k's own (see lateEvent), or none.
  std::optional<LateEvent> delayedAt(const timing::Itinerary& itinerary,
                                     const std::vector<common::StationIndex>& route, const ExecutionCheck& check,
                                     common::Time t, std::size_t k, LateEvent event) const;

  const track::TrackMap* map_;
  timing::WindowModel model_;
  double late_tolerance_s_;
  double ahead_tolerance_s_;
};

}  // namespace rail_planner::session
