#include "rail_planner/tasks/leg_runner.hpp"

#include <algorithm>
#include <map>

#include "rail_planner/tasks/leg_requests.hpp"

namespace rail_planner::tasks {

LegRun driveLegs(coordination::Coordinator& coordinator, const Assignment& assignment) {
  LegRun run;
  const std::vector<std::vector<LegRequest>> legs = legRequests(assignment);
  std::map<std::size_t, std::size_t> slot_of;  // delivery → index in run.deliveries
  std::map<std::size_t, common::Duration> unload_of;
  std::vector<planning::Request> first;
  std::map<common::RobotId, std::size_t> robot_index, next;  // next: the next leg to issue
  for (std::size_t v = 0; v < assignment.robots.size(); ++v) {
    const RobotSchedule& r = assignment.robots[v];
    for (const PlannedDelivery& d : r.deliveries) {
      slot_of[d.delivery] = run.deliveries.size();
      unload_of[d.delivery] = d.complete - d.arrive;
      run.deliveries.push_back({d.delivery, r.robot, d.complete, common::kInfiniteTime});
    }
    run.legs += legs[v].size();
    if (legs[v].empty()) continue;
    robot_index[r.robot] = v;
    // Every robot stands at its start from 0 (the coordinator's robots appear
    // at their release: a first leg planned as such would let others drive
    // through a robot still standing there); its first leg continues from there.
    planning::Request stand = legs[v].front().request;
    stand.goal = stand.start;
    stand.release_time = 0.0;
    first.push_back(stand);
    next[r.robot] = 0;
  }
  if (first.empty()) return run;
  coordinator.coordinate(first);
  // The delivery a leg ending at a workstation completes, at arrival + unload.
  const auto served = [&](const LegRequest& leg, common::Time arrival) {
    if (leg.purpose != Leg::Purpose::ToWorkstation) return;
    run.deliveries[slot_of.at(leg.delivery)].complete = arrival + unload_of.at(leg.delivery);
  };
  // A leg waits while another robot's plan ends at its goal (parked there, or
  // heading there): robots take turns at a depot instead of meeting head-on
  // on a single lane. A held robot (no plan) locks nothing. When every leg
  // waits, the earliest goes anyway.
  const auto locked = [&](common::RobotId robot, common::StationIndex goal) {
    for (const auto& [other, k] : next) {
      (void)k;
      if (other != robot && coordinator.status(other) == coordination::RobotStatus::Planned &&
          coordinator.itinerary(other).goal() == goal) {
        return true;
      }
    }
    return false;
  };
  for (;;) {
    common::RobotId who = 0, fallback = 0;
    common::Time when = common::kInfiniteTime, fallback_when = common::kInfiniteTime;
    for (const auto& [robot, k] : next) {
      if (k >= legs[robot_index[robot]].size()) continue;
      if (coordinator.status(robot) != coordination::RobotStatus::Planned) continue;
      const common::Time arrival = coordinator.itinerary(robot).arrival;
      if (arrival < fallback_when) {
        fallback_when = arrival;
        fallback = robot;
      }
      if (arrival < when && !locked(robot, legs[robot_index[robot]][k].request.goal)) {
        when = arrival;
        who = robot;
      }
    }
    if (who == 0) {
      who = fallback;
      when = fallback_when;
    }
    if (who == 0) break;
    const std::vector<LegRequest>& mine = legs[robot_index[who]];
    std::size_t& k = next[who];
    if (k > 0) served(mine[k - 1], when);
    planning::Request request = mine[k].request;
    if (k > 0) request.release_time = std::max(request.release_time, when + mine[k].dwell_s);
    const common::Time now = std::max(when, coordinator.now());
    request.release_time = std::max(request.release_time, now);
    coordinator.addRequest(request, now);
    ++k;
    ++run.legs_issued;
  }
  for (const auto& [robot, k] : next) {
    const std::vector<LegRequest>& mine = legs[robot_index[robot]];
    if (k < mine.size() || coordinator.status(robot) != coordination::RobotStatus::Planned) {
      run.stuck.push_back(robot);
    } else {
      served(mine.back(), coordinator.itinerary(robot).arrival);  // a last leg that ends at a workstation
    }
  }
  for (const CoordinatedDelivery& d : run.deliveries) {
    if (d.complete == common::kInfiniteTime) continue;
    run.sum_of_completions += d.complete;
    run.makespan = std::max(run.makespan, d.complete);
  }
  return run;
}

}  // namespace rail_planner::tasks
