#include "rail_planner/planning/mapf_mode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rail_planner::planning {

using common::StationIndex;

track::Kinematics mapfKinematics(double cell_m) {
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    throw std::invalid_argument("[mapfKinematics] cell_m must be finite and > 0");
  }
  track::Kinematics k;
  k.straight_speed_mps = cell_m;
  k.turn_speed_mps = cell_m;
  k.station_zone_m = cell_m;
  k.robot_length_m = 0.0;
  k.max_robots_per_segment = 1;
  k.turn_angle_deg = 180.0;
  return k;
}

namespace {

// A time that must sit on the half-step grid: t = k ± 0.5.
std::int64_t halfStep(double t, double offset, const char* what) {
  const double shifted = t + offset;
  const double rounded = std::round(shifted);
  if (!std::isfinite(t) || std::abs(shifted - rounded) > 1e-6) {
    throw std::invalid_argument(std::string("[toMapfPath] ") + what + " " + std::to_string(t) +
                                " is not on the MAPF half-step grid");
  }
  return static_cast<std::int64_t>(rounded);
}

}  // namespace

std::vector<MapfPathEntry> toMapfPath(const track::MovingAiMap& map,
                                      const timing::Itinerary& itinerary) {
  std::vector<MapfPathEntry> path;
  path.reserve(itinerary.visits.size());
  for (std::size_t i = 0; i < itinerary.visits.size(); ++i) {
    const timing::Visit& visit = itinerary.visits[i];
    if (visit.station >= map.cell_of_station.size()) {
      throw std::invalid_argument("[toMapfPath] station index outside the grid");
    }
    MapfPathEntry entry;
    entry.cell = map.cell_of_station[visit.station];
    entry.t_in = i == 0 ? halfStep(visit.t_in, 0.0, "start time") : halfStep(visit.t_in, 0.5, "t_in");
    if (i + 1 < itinerary.visits.size()) entry.t_out = halfStep(visit.t_out, -0.5, "t_out");
    path.push_back(entry);
  }
  return path;
}

double MapfResult::socRatio() const {
  if (sum_of_shortest == 0) return soc == 0 ? 1.0 : static_cast<double>(soc);
  return static_cast<double>(soc) / static_cast<double>(sum_of_shortest);
}

ImproverOptions mapfImproverOptions(const MapfOptions& options, double first_runtime_s) {
  ImproverOptions improver_options;
  improver_options.time_limit_s = std::min(options.improve_time_s, options.time_limit_s - first_runtime_s);
  improver_options.interrupt_flag = options.interrupt_flag;
  improver_options.seed = options.seed;
  improver_options.neighbourhood_size = options.neighbourhood_size;
  improver_options.max_iterations = options.improve_iterations;
  improver_options.kinds[static_cast<std::size_t>(NeighbourhoodKind::PriorityOrder)] = options.order_moves;
  improver_options.delayed_first = true;  // pays on MAPF grids (ImproverOptions::delayed_first)
  return improver_options;
}

std::vector<Request> mapfRequests(const track::MovingAiMap& map,
                                  const std::vector<track::ScenarioAgent>& agents) {
  std::vector<Request> requests;
  requests.reserve(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto start = map.stationAt(agents[i].start.x, agents[i].start.y);
    const auto goal = map.stationAt(agents[i].goal.x, agents[i].goal.y);
    if (!start || !goal) {
      throw std::invalid_argument("[mapfRequests] agent " + std::to_string(i) +
                                  ": start or goal is not a passable cell");
    }
    Request request;
    request.robot = static_cast<common::RobotId>(i);
    request.start = *start;
    request.goal = *goal;
    requests.push_back(request);
  }
  return requests;
}

MapfResult solveMapf(const track::MovingAiMap& map, const std::vector<track::ScenarioAgent>& agents,
                     const MapfOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const track::Kinematics kinematics = mapfKinematics(map.cell_m);
  const std::vector<Request> requests = mapfRequests(map, agents);
  FleetPlanner planner(TimeWindowPlanner::Configuration(map.track, kinematics));
  FleetOptions fleet_options;
  fleet_options.time_limit_s = options.time_limit_s;
  fleet_options.max_restarts = options.max_restarts;
  fleet_options.interrupt_flag = options.interrupt_flag;
  fleet_options.unplanned_starts = options.unplanned_starts;
  fleet_options.seed = options.seed;
  fleet_options.order_rule = options.order_rule;
  fleet_options.fail_fast = true;
  FleetPlan plan = planner.plan(requests, fleet_options);
  const double first_runtime_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::size_t first_failures = plan.failures;
  const double first_sum = plan.sum_of_arrivals;
  ImprovementStats improvement;
  if (options.improve_time_s > 0.0) {
    const ImproverOptions improver_options = mapfImproverOptions(options, first_runtime_s);
    if (improver_options.time_limit_s > 0.0) {
      improvement = PlanImprover(planner.planner()).improve(requests, plan, improver_options);
    }
  }

  MapfResult result;
  result.attempts = plan.attempts;
  result.agents.reserve(agents.size());
  result.itineraries = plan.itineraries();
  // Shortest 4-connected path lengths from the planner's goal tables (in MAPF
  // mode the bound is exact: one second per move, arrival = t_in + t_e).
  TimeWindowPlanner& single = planner.planner();
  const double t_e = single.configuration().windowModel().goalEntry();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const RobotPlan& robot = plan.robots[i];
    MapfAgentResult agent;
    agent.id = i;
    agent.start = agents[i].start;
    agent.goal = agents[i].goal;
    agent.status = robot.status;
    agent.path = toMapfPath(map, robot.itinerary);
    const double bound = single.lowerBound(requests[i].start, requests[i].goal);
    agent.shortest = bound == common::kInfiniteTime ? -1 : halfStep(bound - t_e, 0.0, "bound");
    if (agent.shortest > 0) result.sum_of_shortest += agent.shortest;
    if (robot.status == PlanStatus::Success) {
      agent.arrival = halfStep(robot.itinerary.arrival, 0.0, "arrival");
      result.soc += agent.arrival;
      result.makespan = std::max(result.makespan, agent.arrival);
    } else {
      ++result.failures;
    }
    result.agents.push_back(std::move(agent));
  }
  result.solved = result.failures == 0;
  result.first_soc = static_cast<std::int64_t>(std::llround(first_sum));
  result.first_failures = first_failures;
  result.first_runtime_s = first_runtime_s;
  result.improvement = improvement;
  result.runtime_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace rail_planner::planning
