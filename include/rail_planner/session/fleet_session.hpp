#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/io/plan_json.hpp"
#include "rail_planner/localization/planned_route.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/session/execution_monitor.hpp"
#include "rail_planner/session/plan_epoch.hpp"
#include "rail_planner/session/session_options.hpp"
#include "rail_planner/session/session_result.hpp"
#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::session {

/**
 * One long-running fleet: the object every front end drives (the CLI's `plan`
 * and `fleet`, the ROS node, the LCM bridge, the simulator) and the only one
 * they call (DESIGN.md, STYLE.md section 5).
 *
 * It owns the workshop, the coordination::Coordinator, the plan epoch (plan
 * time 0 as a wall-clock instant: front ends convert ROS time and LCM stamps
 * with epoch(), nowhere else), the clock (now(): the time of the last event;
 * every call carries its time in plan seconds), and:
 *
 *  - **Event order.** A call older than the last event is an expected outcome
 *    (SessionStatus::OutOfOrder), as is every input the coordinator would
 *    refuse (SessionStatus::Rejected with a message: unknown robot or
 *    station, NaN, a robot that is not underway or not faulted, a start that
 *    is taken, ...). Either way nothing changes, for any robot.
 *  - **Horizon rolls.** With SessionOptions::horizon_s finite the coordinator
 *    resolves a window; tick(now) rolls it on when due, every roll period
 *    (horizon_s / 2 by default) after the last roll (start() and seed() open
 *    the first window).
 *  - **A budget per call.** SessionOptions::call_deadline_s bounds the wall
 *    clock of each call that coordinates; interrupt() (thread-safe) cuts the
 *    running call short. The planner searches then end at once and the call
 *    finishes with waits and holds, never with conflicts
 *    (SessionStatus::DeadlineExceeded / Interrupted).
 *  - **The execution monitor.** reportPosition() (a robot's own report:
 *    station, or segment + offset) and reportFix() (a UWB fix through a rail
 *    localizer per robot, built on its plan) compare where a robot is with
 *    its windows: late beyond SessionOptions::late_tolerance_s becomes a late
 *    event (Coordinator::robotLate, placed as ExecutionMonitor says), ahead
 *    beyond ahead_tolerance_s is reported (Progress::Ahead) for the front end
 *    to hold the robot back.
 *  - **Plan files.** seed() adopts a plan.json's fleet as it is (checked by
 *    the independent validator; events then apply to it); planDocument() and
 *    writePlan() give the fleet as a plan.json (io::writePlanJson()).
 *
 * Every result carries a status and, when the coordinator ran, its
 * EventResult (what changed and why). The session is not thread-safe except
 * for interrupt(): one thread calls it (a ROS node's callbacks and timer on
 * one spinner, an LCM handle() loop, a simulator's event loop).
 */
class FleetSession {
 public:
  /**
   * An empty fleet on a workshop, taken at plan time 0 (with a horizon the
   * first window opens there).
   * @param config the workshop (its track, kinematics, fleet and session: section)
   * @param options the session's options (e.g. sessionOptions(config), then the command line's)
   * @param epoch the wall-clock instant of plan time 0
   * @throw std::invalid_argument on options with problems() (the message
   *        lists them), invalid kinematics, or a segment shorter than L_a + L_n
   */
  explicit FleetSession(track::WorkshopConfig config, SessionOptions options = {}, PlanEpoch epoch = PlanEpoch());
  ~FleetSession();
  FleetSession(FleetSession&&) noexcept;
  FleetSession& operator=(FleetSession&&) noexcept;
  FleetSession(const FleetSession&) = delete;
  FleetSession& operator=(const FleetSession&) = delete;

  // ------------------------------------------------------------ the fleet --

  /**
   * Coordinates a fleet from scratch (Coordinator::coordinate()), replacing
   * the current one.
   * @param requests one per robot (ids unique, starts distinct, priority >= 1,
   *        finite releases, stations on the map)
   * @return the report; Rejected (nothing changed) when a request is unusable
   */
  StartResult start(const std::vector<planning::Request>& requests);

  /**
   * Adopts a plan as it is: its robots' itineraries become their plans bit
   * for bit, as of `now`, replacing the current fleet. A robot with status
   * success is bound for its last station; held and no_route robots stand
   * where their visits end, bound for their `goal` (a held one is retried at
   * the next event). The plan must be on this workshop's map and kinematics,
   * conflict-free by validation::validate(), without faults or closures.
   * @param plan e.g. io::readPlanJson(path, session.map())
   * @param now the time it is taken at; default: when its earliest visit starts (0 if none)
   * @return Rejected (nothing changed) with the reason when it cannot be adopted
   */
  SessionResult seed(const io::PlanDocument& plan, std::optional<common::Time> now = std::nullopt);

  /**
   * Adopts a planning::FleetPlanner result (seed() of its plan.json: each
   * robot's status and reason from io::planStatus(), its goal from its request).
   * @param plan the planner's result
   * @param requests the requests it planned (for the goals)
   * @param now as seed()
   * @return as seed()
   */
  SessionResult seed(const planning::FleetPlan& plan, const std::vector<planning::Request>& requests,
                     std::optional<common::Time> now = std::nullopt);

  /// The fleet as a plan.json: robots by id, each with its current
  /// itinerary, status (io::planStatus()), reason (kept from seed() until
  /// the robot's plan changes) and goal; the closures in force.
  io::PlanDocument planDocument() const;
  /// io::writePlanJson() of planDocument().
  void writePlan(std::ostream& out) const;

  // --------------------------------------- events (plan time, in order) --

  /**
   * A robot will leave `where` `delay` later than planned (Coordinator::robotLate()).
   * @param robot the late robot (Planned)
   * @param where a station of its remaining route, before its goal
   * @param delay how much later, finite and > 0
   * @param now when it is known; default: when it comes into `where`
   * @return the changes; OutOfOrder or Rejected (nothing changed) otherwise
   */
  SessionResult robotLate(common::RobotId robot, common::StationIndex where, common::Duration delay,
                          std::optional<common::Time> now = std::nullopt);
  /**
   * A robot breaks down where it is (Coordinator::robotFault()): where its
   * plan has it at `now`, or where it says it is. On a segment it is taken
   * as standing there (the segment and the zones its body reaches into
   * closed) and, once cleared, drives on toward `where.toward` (when not
   * stated: the way its plan drives that segment).
   * @param robot a robot that is not faulted
   * @param now when
   * @param where its own report of where it stands (a station, or a segment and offset)
   * @return the changes; OutOfOrder or Rejected (nothing changed) otherwise,
   *         e.g. a place outside the map, an offset off its segment, a
   *         segment without a direction that its plan does not drive
   */
  SessionResult robotFault(common::RobotId robot, common::Time now,
                           const std::optional<RailPosition>& where = std::nullopt);
  /**
   * A fault is cleared (Coordinator::faultCleared()).
   * @param robot a faulted robot
   * @param now when
   * @return the changes; OutOfOrder or Rejected (nothing changed) otherwise
   */
  SessionResult faultCleared(common::RobotId robot, common::Time now);
  /**
   * A new robot, or a parked robot's new task (Coordinator::addRequest()).
   * @param request a new robot's (its start free), or a parked robot's from where it is parked
   * @param now when it comes in
   * @return the changes; OutOfOrder or Rejected (nothing changed) otherwise
   */
  SessionResult addRequest(const planning::Request& request, common::Time now);
  /**
   * A robot leaves the fleet (Coordinator::removeRobot()).
   * @param robot the robot
   * @param now when
   * @return the changes; OutOfOrder or Rejected (nothing changed) otherwise
   */
  SessionResult removeRobot(common::RobotId robot, common::Time now);

  /**
   * The clock: rolls the planning window on (Coordinator::advanceHorizon(now))
   * when a roll is due (now >= nextRoll()); otherwise does nothing
   * (SessionResult::coordinated false). Call it on a timer, at least every
   * roll period.
   * @param now the time (finite, not before the last event)
   * @return the roll's changes (coordinated), or nothing done
   */
  SessionResult tick(common::Time now);

  /**
   * The execution monitor on a position a robot reports. Late beyond the
   * tolerance: a late event is played (SessionResult::late, ::event);
   * ahead beyond it: SessionResult::check says so, nothing changes.
   * Robots that are not underway are not monitored (Progress::NotUnderway).
   * @param robot the robot
   * @param position where its centre is
   * @param t when (not before the last event)
   * @return the check and any late event; Rejected for an unknown robot, a station or segment outside the
   *         map, an offset off its segment, a position off the robot's route
   */
  SessionResult reportPosition(common::RobotId robot, const RailPosition& position, common::Time t);

  /**
   * A UWB fix (e.g. the first two coordinates of a uwb::SolverResult and
   * their covariance) for a robot: its rail localizer (one per robot, on the
   * route of its current plan; rebuilt, and so restarted, when the plan
   * changes) filters it, and an accepted fix goes to the execution monitor
   * as in reportPosition(). SessionResult::fix says what the localizer did.
   * One track snapper serves all the robots' localizers. A robot whose plan
   * does not move (one visit), or that is not underway, is not monitored.
   * @param robot the robot
   * @param t the fix's time
   * @param fix_m its x, y
   * @param covariance its 2×2 covariance
   * @return the localizer's outcome, the check and any late event; Rejected
   *         for an unknown robot, a non-finite fix or a covariance
   *         that is not symmetric positive definite, localizer options out
   *         of range; OutOfOrder for a fix
   *         older than the robot's last one or than the last event
   */
  SessionResult reportFix(common::RobotId robot, common::Time t, const common::Point2& fix_m,
                          const Eigen::Matrix2d& covariance);

  /// Cuts the running call's searches short (it then reports Interrupted);
  /// between calls, the next call that coordinates runs so. Thread-safe.
  void interrupt();

  // ---------------------------------------------------------------- state --

  /// The coordinator (read only): itineraries, statuses, requests, table.
  const coordination::Coordinator& coordinator() const;
  const track::WorkshopConfig& config() const;
  const track::TrackMap& map() const;
  const SessionOptions& options() const;
  const PlanEpoch& epoch() const;
  /// Every robot's itinerary (Coordinator::itineraries()).
  std::vector<timing::Itinerary> itineraries() const;
  /// The time of the last event or roll (−inf before any).
  common::Time now() const;
  /// When tick() rolls next: the last roll + the roll period (+inf without a horizon).
  common::Time nextRoll() const;
  /// Up to when the plans are conflict-free (Coordinator::horizonEnd()).
  common::Time horizonEnd() const;
  /// The station index of a user's station id; nullopt when the map has none.
  std::optional<common::StationIndex> station(common::StationId id) const;
  /// A robot's plan as a localization::PlannedRoute (plannedRoute()); nullopt for an unknown robot.
  std::optional<localization::PlannedRoute> plannedRoute(common::RobotId robot) const;

 private:
  void improveFirstPlan(const std::vector<planning::Request>& requests, StartResult& result);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rail_planner::session
