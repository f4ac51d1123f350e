#pragma once

#include <vector>

#include "rail_planner/planning/request.hpp"
#include "rail_planner/tasks/assignment.hpp"

namespace rail_planner::tasks {

/// A leg as the coordinator takes it, with what the caller needs to chain the legs.
struct LegRequest {
  /// start = the leg's from, goal = its to, release = its planned departure,
  /// robot, priority and name of the robot.
  planning::Request request;
  /// How long the robot stands at request.start after arriving there before
  /// it may set off (load or unload): chaining the legs through a
  /// coordinator, a leg's release is max(request.release_time, the previous
  /// leg's actual arrival + dwell_s).
  common::Duration dwell_s = 0.0;
  Leg::Purpose purpose = Leg::Purpose::ToDepot;
  std::size_t delivery = 0;
};

/**
 * Turns an assignment into the coordinator's requests: per robot (in the
 * assignment's order), its legs in order. A robot's first request starts where
 * it stands; each further one starts where the previous one ends (a robot
 * parked at its goal sets off again: coordination::Coordinator::addRequest).
 * Robots without legs get an empty list.
 * @param assignment a dispatcher's assignment
 * @return one list of requests per robot of the assignment
 */
std::vector<std::vector<LegRequest>> legRequests(const Assignment& assignment);

/**
 * The first request of every robot that has legs: what FleetPlanner::plan or
 * Coordinator::coordinate takes to start the fleet (one request per robot).
 * @param assignment a dispatcher's assignment
 * @return at most one request per robot
 */
std::vector<planning::Request> firstLegRequests(const Assignment& assignment);

}  // namespace rail_planner::tasks
