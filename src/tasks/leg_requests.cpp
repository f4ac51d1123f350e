#include "rail_planner/tasks/leg_requests.hpp"

namespace rail_planner::tasks {

std::vector<std::vector<LegRequest>> legRequests(const Assignment& assignment) {
  std::vector<std::vector<LegRequest>> out;
  for (const RobotSchedule& robot : assignment.robots) {
    std::vector<LegRequest>& legs = out.emplace_back();
    for (const Leg& leg : robot.legs) {
      LegRequest r;
      r.request.robot = robot.robot;
      r.request.priority = robot.priority;
      r.request.start = leg.from;
      r.request.goal = leg.to;
      r.request.release_time = leg.release;
      r.request.name = robot.name;
      r.dwell_s = leg.dwell_s;
      r.purpose = leg.purpose;
      r.delivery = leg.delivery;
      legs.push_back(std::move(r));
    }
  }
  return out;
}

std::vector<planning::Request> firstLegRequests(const Assignment& assignment) {
  std::vector<planning::Request> out;
  for (const auto& legs : legRequests(assignment)) {
    if (!legs.empty()) out.push_back(legs.front().request);
  }
  return out;
}

}  // namespace rail_planner::tasks
