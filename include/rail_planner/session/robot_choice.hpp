#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/session/session_result.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::session {

/// A robot that can take a new task: Planned, parked at the end of its
/// itinerary (an open-ended last visit) and arrived there.
struct IdleRobot {
  common::RobotId robot = 0;
  common::StationIndex station = common::kNoStation;  ///< where it is parked
};

/**
 * The idle robots of a fleet at a time: those Coordinator::addRequest() takes
 * a new task from (faulted, held, stranded, no-route and underway robots are not idle).
 * @param coordinator the fleet
 * @param now the time
 * @return by robot id, ascending
 */
std::vector<IdleRobot> idleRobots(const coordination::Coordinator& coordinator, common::Time now);

/// The robot chosen for a task, and how far it is.
struct RobotChoice {
  common::RobotId robot = 0;
  common::StationIndex from = common::kNoStation;  ///< where it is parked
  common::Duration travel_s = 0.0;  ///< the routing table's travel time from there to the pickup
};

/**
 * The rule for a task that names no robot: the idle robot nearest to the
 * pickup by travel time, as the routing tables give it (a
 * routing::GoalDistanceTable of the pickup: the Table 1 travel time without
 * waiting, turns at their least cost), ties to the smaller robot id. Robots
 * the track joins to no route to the pickup are passed over.
 * @param map the track
 * @param kinematics the Table 1 parameters
 * @param candidates the robots to choose from (e.g. idleRobots())
 * @param pickup the task's first station
 * @return the choice; nullopt when no candidate can reach the pickup
 * @throw std::out_of_range when pickup or a candidate's station is not on the map
 */
std::optional<RobotChoice> nearestRobot(const track::TrackMap& map, const track::Kinematics& kinematics,
                                        const std::vector<IdleRobot>& candidates, common::StationIndex pickup);

/// A delivery on the session's side: pick up at one station, deliver to another.
struct Delivery {
  std::uint64_t task = 0;                  ///< the sender's id, in messages
  std::optional<common::RobotId> robot;    ///< the robot that must drive it; nullopt: nearestRobot()
  common::StationIndex pickup = common::kNoStation;
  common::StationIndex dropoff = common::kNoStation;
  std::optional<int> priority;             ///< >= 1; nullopt: the robot's own (its current request's)
  common::Time release = 0.0;              ///< earliest start, plan time
};

/// What dispatching did.
struct DispatchResult {
  /// The session call made (FleetSession::addRequest), or Rejected with why
  /// when none was made (nothing changed).
  SessionResult session;
  std::optional<common::RobotId> robot;  ///< the robot that drives it, when one was given the task
  std::uint64_t task = 0;
  bool loaded_leg = false;  ///< the call started the pickup → drop-off leg (else the drive to the pickup)
};

/**
 * Turns deliveries into the session's requests. A robot parked at the
 * pickup drives the loaded leg (pickup → drop-off) at once; any other first
 * drives to the pickup, and advance() starts its loaded leg once it is parked
 * there. A robot carries one delivery at a time. The session is passed in,
 * not held: one thread drives both (as FleetSession requires).
 */
class DeliveryDispatcher {
 public:
  /**
   * Gives a delivery to its robot (or to nearestRobot() among the idle robots
   * that carry none) and starts its first leg.
   * @param session the fleet
   * @param delivery the task (stations on the session's map)
   * @param now when it comes in
   * @return the call made; Rejected (nothing changed) for a station off the
   *         map, pickup == drop-off, a priority < 1, an unknown, faulted or
   *         busy robot (underway, held, stranded, carrying another delivery),
   *         no idle robot that can reach the pickup, and whatever
   *         FleetSession::addRequest() refuses
   */
  DispatchResult dispatch(FleetSession& session, const Delivery& delivery, common::Time now);

  /**
   * Starts the loaded legs of the robots now parked at their pickup. A
   * robot whose plan can no longer reach the pickup (no route; removed)
   * drops its delivery (reported as Rejected).
   * @param session the fleet
   * @param now the time (not before the session's last event)
   * @return one result per delivery started or dropped
   */
  std::vector<DispatchResult> advance(FleetSession& session, common::Time now);

  /// The delivery a robot is on its way to pick up; nullopt when none.
  std::optional<Delivery> pending(common::RobotId robot) const;

 private:
  std::map<common::RobotId, Delivery> pending_;
};

}  // namespace rail_planner::session
