#include "rail_planner/session/robot_choice.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "rail_planner/routing/goal_distance_table.hpp"

namespace rail_planner::session {

using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using common::Time;
using coordination::RobotStatus;

namespace {

SessionResult rejected(std::string message) {
  SessionResult result;
  result.status = SessionStatus::Rejected;
  result.message = std::move(message);
  return result;
}

std::string taskText(const Delivery& delivery) { return "task " + std::to_string(delivery.task); }

std::string stationText(const track::TrackMap& map, StationIndex s) {
  return "station " + std::to_string(map.station(s).id);
}

/// Parked at the end of its itinerary and arrived by `now`.
std::optional<StationIndex> parkedAt(const coordination::Coordinator& coordinator, RobotId robot, Time now) {
  if (coordinator.status(robot) != RobotStatus::Planned) return std::nullopt;
  const timing::Itinerary& it = coordinator.itinerary(robot);
  if (it.empty() || it.visits.back().t_out != kInfiniteTime || it.arrival > now) return std::nullopt;
  return it.visits.back().station;
}

/// The priority a robot drives a delivery with: the delivery's, else its fleet entry's, else its request's.
int priorityFor(const FleetSession& session, const Delivery& delivery, RobotId robot) {
  if (delivery.priority) return *delivery.priority;
  for (const track::RobotSpec& spec : session.config().fleet) {
    if (spec.id == robot) return spec.priority;
  }
  return session.coordinator().request(robot).priority;
}

planning::Request leg(const Delivery& delivery, RobotId robot, int priority, StationIndex from, StationIndex to,
                      Time release, const char* what) {
  planning::Request request;
  request.robot = robot;
  request.priority = priority;
  request.start = from;
  request.goal = to;
  request.release_time = release;
  request.name = taskText(delivery) + what;
  return request;
}

bool known(const coordination::Coordinator& coordinator, RobotId robot) {
  const auto robots = coordinator.robots();
  return std::binary_search(robots.begin(), robots.end(), robot);
}

}  // namespace

std::vector<IdleRobot> idleRobots(const coordination::Coordinator& coordinator, Time now) {
  std::vector<IdleRobot> idle;
  for (const RobotId robot : coordinator.robots()) {
    if (const auto station = parkedAt(coordinator, robot, now)) idle.push_back({robot, *station});
  }
  return idle;
}

std::optional<RobotChoice> nearestRobot(const track::TrackMap& map, const track::Kinematics& kinematics,
                                        const std::vector<IdleRobot>& candidates, StationIndex pickup) {
  if (pickup >= map.stationCount()) throw std::out_of_range("[nearestRobot] the pickup is not a station of the map");
  if (candidates.empty()) return std::nullopt;
  const routing::GoalDistanceTable table = routing::GoalDistanceBuilder(map, kinematics).build(pickup);
  std::optional<RobotChoice> best;
  for (const IdleRobot& candidate : candidates) {
    const common::Duration travel = table.at(candidate.station);
    if (travel == kInfiniteTime) continue;
    if (!best || travel < best->travel_s || (travel == best->travel_s && candidate.robot < best->robot)) {
      best = RobotChoice{candidate.robot, candidate.station, travel};
    }
  }
  return best;
}

DispatchResult DeliveryDispatcher::dispatch(FleetSession& session, const Delivery& delivery, Time now) {
  DispatchResult out;
  out.task = delivery.task;
  const track::TrackMap& map = session.map();
  const coordination::Coordinator& coordinator = session.coordinator();
  const std::string task = taskText(delivery);
  if (delivery.pickup >= map.stationCount() || delivery.dropoff >= map.stationCount()) {
    out.session = rejected(task + ": a station outside the map");
    return out;
  }
  if (delivery.pickup == delivery.dropoff) {
    out.session = rejected(task + ": pickup and drop-off are both " + stationText(map, delivery.pickup));
    return out;
  }
  if (delivery.priority && *delivery.priority < 1) {
    out.session = rejected(task + ": priority must be >= 1, got " + std::to_string(*delivery.priority));
    return out;
  }
  RobotId robot = 0;
  StationIndex from = common::kNoStation;
  if (delivery.robot) {
    robot = *delivery.robot;
    const std::string who = task + ": robot " + std::to_string(robot);
    if (!known(coordinator, robot)) {
      out.session = rejected(who + " is not in the fleet");
      return out;
    }
    if (pending_.count(robot)) {
      out.session = rejected(who + " is carrying task " + std::to_string(pending_.at(robot).task));
      return out;
    }
    const RobotStatus status = coordinator.status(robot);
    if (status != RobotStatus::Planned) {
      out.session = rejected(who + " is " + coordination::toString(status));
      return out;
    }
    const auto parked = parkedAt(coordinator, robot, now);
    if (!parked) {
      out.session = rejected(who + " is still underway");
      return out;
    }
    from = *parked;
  } else {
    std::vector<IdleRobot> free;
    for (const IdleRobot& idle : idleRobots(coordinator, now)) {
      if (!pending_.count(idle.robot)) free.push_back(idle);
    }
    const auto choice = nearestRobot(map, session.config().kinematics, free, delivery.pickup);
    if (!choice) {
      out.session = rejected(task + ": no idle robot can reach " + stationText(map, delivery.pickup));
      return out;
    }
    robot = choice->robot;
    from = choice->from;
  }
  const int priority = priorityFor(session, delivery, robot);
  const Time release = std::max(delivery.release, now);
  out.loaded_leg = from == delivery.pickup;
  const planning::Request request =
      out.loaded_leg ? leg(delivery, robot, priority, delivery.pickup, delivery.dropoff, release, "")
                     : leg(delivery, robot, priority, from, delivery.pickup, release, " (to the pickup)");
  out.session = session.addRequest(request, now);
  if (!out.session.applied()) return out;
  out.robot = robot;
  if (!out.loaded_leg) {
    Delivery kept = delivery;
    kept.robot = robot;
    kept.priority = priority;
    pending_[robot] = kept;
  }
  return out;
}

std::vector<DispatchResult> DeliveryDispatcher::advance(FleetSession& session, Time now) {
  std::vector<DispatchResult> results;
  const coordination::Coordinator& coordinator = session.coordinator();
  for (auto it = pending_.begin(); it != pending_.end();) {
    const RobotId robot = it->first;
    const Delivery& delivery = it->second;
    DispatchResult out;
    out.task = delivery.task;
    out.robot = robot;
    out.loaded_leg = true;
    if (!known(coordinator, robot)) {
      out.session = rejected(taskText(delivery) + ": robot " + std::to_string(robot) + " left the fleet");
    } else if (coordinator.status(robot) == RobotStatus::NoRoute) {
      out.session = rejected(taskText(delivery) + ": robot " + std::to_string(robot) + " has no route to " +
                             stationText(session.map(), delivery.pickup));
    } else {
      const auto parked = parkedAt(coordinator, robot, now);
      if (!parked) {  // still on its way (or faulted, held, stranded: it resumes towards the pickup)
        ++it;
        continue;
      }
      if (*parked == delivery.pickup) {
        const Time release = std::max(delivery.release, now);
        out.session = session.addRequest(
            leg(delivery, robot, *delivery.priority, delivery.pickup, delivery.dropoff, release, ""), now);
      } else {
        out.session = rejected(taskText(delivery) + ": robot " + std::to_string(robot) + " is parked at " +
                               stationText(session.map(), *parked) + ", not at its pickup");
      }
    }
    results.push_back(std::move(out));
    it = pending_.erase(it);
  }
  return results;
}

std::optional<Delivery> DeliveryDispatcher::pending(RobotId robot) const {
  const auto found = pending_.find(robot);
  if (found == pending_.end()) return std::nullopt;
  return found->second;
}

}  // namespace rail_planner::session
