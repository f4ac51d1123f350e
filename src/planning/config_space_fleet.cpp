#include "rail_planner/planning/config_space_fleet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "rail_planner/planning/config_space_timing.hpp"
#include "rail_planner/planning/plan_improver.hpp"
#include "rail_planner/reservation/reservation_table.hpp"

namespace rail_planner::planning {

using common::StationIndex;
using common::Time;
using Clock = std::chrono::steady_clock;

const char* toString(FleetSolver solver) {
  switch (solver) {
    case FleetSolver::Prioritized: return "prioritized";
    case FleetSolver::Pibt: return "pibt";
    case FleetSolver::Lacam: return "lacam";
    case FleetSolver::Auto: return "auto";
  }
  return "unknown";
}

std::optional<FleetSolver> parseFleetSolver(const std::string& name) {
  for (const FleetSolver solver :
       {FleetSolver::Prioritized, FleetSolver::Pibt, FleetSolver::Lacam, FleetSolver::Auto}) {
    if (name == toString(solver)) return solver;
  }
  return std::nullopt;
}

namespace {

// Auto: the share of the time limit prioritized planning gets before the
// config-space solver takes over.
constexpr double kPrioritizedShare = 0.5;

PlanStatus planStatusOf(const ConfigSpaceResult& result) {
  switch (result.status) {
    case ConfigSpaceStatus::Solved: return PlanStatus::Success;
    case ConfigSpaceStatus::Timeout:
    case ConfigSpaceStatus::WorkLimit: return PlanStatus::Timeout;
    case ConfigSpaceStatus::Interrupted: return PlanStatus::Interrupted;
    case ConfigSpaceStatus::NoSolution:
      return result.message.find("cannot reach") != std::string::npos ? PlanStatus::NoPath
                                                                        : PlanStatus::WindowInfeasible;
    case ConfigSpaceStatus::StepLimit: return PlanStatus::WindowInfeasible;
  }
  return PlanStatus::WindowInfeasible;
}

bool hasDeadline(const std::vector<Request>& requests) {
  return std::any_of(requests.begin(), requests.end(),
                     [](const Request& r) { return std::isfinite(r.deadline); });
}

double secondsSince(Clock::time_point started) {
  return std::chrono::duration<double>(Clock::now() - started).count();
}

// Breadth-first step count between two cells, one-way segments only their way (-1 when none).
std::int64_t shortestSteps(const track::TrackMap& map, StationIndex from, StationIndex to) {
  std::vector<std::int64_t> distance(map.stationCount(), -1);
  std::vector<StationIndex> queue{from};
  distance[from] = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const StationIndex v = queue[head];
    if (v == to) return distance[v];
    for (const track::Adjacent& a : map.neighbours(v)) {
      if (!a.drivable || distance[a.station] >= 0) continue;
      distance[a.station] = distance[v] + 1;
      queue.push_back(a.station);
    }
  }
  return -1;
}

}  // namespace

FleetPlan planFleetInConfigSpace(const track::TrackMap& map, const track::Kinematics& kinematics,
                                 const std::vector<Request>& requests, const ConfigSpaceOptions& options,
                                 ConfigSpaceResult* search) {
  const auto started = Clock::now();
  const std::string where = "[planFleetInConfigSpace] ";
  const timing::WindowModel model(kinematics);
  std::unordered_set<common::RobotId> ids;
  std::vector<StationIndex> starts;
  std::vector<StationIndex> goals;
  Time epoch = 0.0;
  for (const Request& request : requests) {
    const std::string robot = "robot " + std::to_string(request.robot);
    if (!ids.insert(request.robot).second) throw std::invalid_argument(where + "duplicate " + robot);
    if (!std::isfinite(request.release_time)) {
      throw std::invalid_argument(where + robot + ": release time must be finite");
    }
    if (std::isfinite(request.deadline)) {
      throw std::invalid_argument(where + robot +
                                  ": has a deadline; the config-space solver does not plan to deadlines "
                                  "(use the prioritized solver)");
    }
    epoch = std::min(epoch, request.release_time);
    starts.push_back(request.start);
    goals.push_back(request.goal);
  }
  const ConfigSpaceSolver solver(map);
  ConfigSpaceResult result = solver.solve(starts, goals, options);  // checks stations, shared starts/goals

  FleetPlan plan{{}, reservation::ReservationTable(map, kinematics)};
  plan.robots.resize(requests.size());
  if (result) {
    std::vector<timing::Itinerary> itineraries = timeStepPlan(map, model, result.plan, requests, epoch);
    for (std::size_t i = 0; i < requests.size(); ++i) {
      RobotPlan& robot = plan.robots[i];
      robot.robot = requests[i].robot;
      robot.priority = requests[i].priority;
      robot.status = PlanStatus::Success;
      robot.rank = i;
      robot.itinerary = std::move(itineraries[i]);
      plan.reservations.reserve(robot.itinerary);
      const timing::Itinerary& it = robot.itinerary;
      ++plan.succeeded;
      plan.sum_of_arrivals += it.arrival;
      plan.sum_of_travel_times += it.travel_time;
      plan.makespan = std::max(plan.makespan, it.arrival);
      plan.total_waiting += it.waiting;
      plan.total_distance_m += it.distance_m;
      plan.total_weighted_distance += it.weighted_distance;
      plan.total_turns += it.turns;
    }
  } else {
    const PlanStatus status = planStatusOf(result);
    for (std::size_t i = 0; i < requests.size(); ++i) {
      RobotPlan& robot = plan.robots[i];
      robot.robot = requests[i].robot;
      robot.priority = requests[i].priority;
      robot.status = status;
      robot.message = std::string("config-space solver: ") + toString(result.status) + ": " + result.message;
      robot.rank = i;
      timing::Itinerary& standing = robot.itinerary;
      standing.robot = requests[i].robot;
      standing.priority = requests[i].priority;
      standing.visits = {timing::Visit{requests[i].start, epoch, common::kInfiniteTime}};
      standing.departure = common::kInfiniteTime;
      standing.arrival = common::kInfiniteTime;
      plan.reservations.holdStation(requests[i].robot, requests[i].start, epoch);
      ++plan.failures;
    }
  }
  plan.attempts = 1;
  plan.expansions = result.nodes;
  plan.runtime_s = secondsSince(started);
  if (search != nullptr) *search = std::move(result);
  return plan;
}

FleetPlan planFleetWith(FleetPlanner& planner, const std::vector<Request>& requests,
                        const FleetOptions& options, FleetSolver solver) {
  const auto started = Clock::now();
  const TimeWindowPlanner::Configuration& configuration = planner.planner().configuration();
  ConfigSpaceOptions search;
  search.time_limit_s = options.time_limit_s;
  search.interrupt_flag = options.interrupt_flag;
  search.seed = options.seed;
  search.algorithm = solver == FleetSolver::Pibt ? ConfigSpaceAlgorithm::Pibt : ConfigSpaceAlgorithm::Lacam;
  if (solver == FleetSolver::Pibt || solver == FleetSolver::Lacam) {
    return planFleetInConfigSpace(configuration.map(), configuration.kinematics(), requests, search);
  }
  if (solver == FleetSolver::Prioritized) return planner.plan(requests, options);
  // Auto: prioritized planning within half the time (when it fails it spends
  // all it is given), the config-space solver within the rest.
  FleetOptions first = options;
  if (!hasDeadline(requests)) first.time_limit_s = kPrioritizedShare * options.time_limit_s;
  FleetPlan prioritized = planner.plan(requests, first);
  if (prioritized.complete() || hasDeadline(requests)) return prioritized;
  // Goals shared by two robots: nobody can plan both (the step search rejects them).
  std::unordered_set<StationIndex> goals;
  for (const Request& request : requests) {
    if (!goals.insert(request.goal).second) return prioritized;
  }
  search.time_limit_s = std::max(0.0, options.time_limit_s - secondsSince(started));
  FleetPlan fallback =
      planFleetInConfigSpace(configuration.map(), configuration.kinematics(), requests, search);
  if (!fallback.complete()) return prioritized;
  fallback.attempts += prioritized.attempts;
  fallback.expansions += prioritized.expansions;
  fallback.runtime_s = secondsSince(started);
  return fallback;
}

MapfResult solveMapfWith(const track::MovingAiMap& map, const std::vector<track::ScenarioAgent>& agents,
                         const MapfOptions& options, FleetSolver solver, std::uint64_t seed) {
  const auto started = Clock::now();
  MapfResult prioritized;
  if (solver == FleetSolver::Prioritized) return solveMapf(map, agents, options);
  if (solver == FleetSolver::Auto) {
    MapfOptions first = options;
    first.time_limit_s = kPrioritizedShare * options.time_limit_s;
    prioritized = solveMapf(map, agents, first);
    if (prioritized.solved) return prioritized;
  }
  const std::vector<Request> requests = mapfRequests(map, agents);
  ConfigSpaceOptions search;
  search.algorithm = solver == FleetSolver::Pibt ? ConfigSpaceAlgorithm::Pibt : ConfigSpaceAlgorithm::Lacam;
  search.time_limit_s = std::max(0.0, options.time_limit_s - secondsSince(started));
  search.interrupt_flag = options.interrupt_flag;
  search.seed = seed;
  FleetPlan plan = planFleetInConfigSpace(map.track, mapfKinematics(map.cell_m), requests, search);
  if (solver == FleetSolver::Auto && !plan.complete()) return prioritized;
  // The anytime improver on the configuration-space plan, as solveMapf does.
  const double first_runtime_s = secondsSince(started);
  const std::size_t first_failures = plan.failures;
  const double first_sum = plan.sum_of_arrivals;
  ImprovementStats improvement;
  const ImproverOptions improver_options = mapfImproverOptions(options, first_runtime_s);
  if (options.improve_time_s > 0.0 && improver_options.time_limit_s > 0.0) {
    TimeWindowPlanner planner(TimeWindowPlanner::Configuration(map.track, mapfKinematics(map.cell_m)));
    improvement = PlanImprover(planner).improve(requests, plan, improver_options);
  }

  MapfResult result;
  result.attempts = plan.attempts + prioritized.attempts;
  result.itineraries = plan.itineraries();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const RobotPlan& robot = plan.robots[i];
    MapfAgentResult agent;
    agent.id = i;
    agent.start = agents[i].start;
    agent.goal = agents[i].goal;
    agent.status = robot.status;
    agent.path = toMapfPath(map, robot.itinerary);
    agent.shortest = shortestSteps(map.track, requests[i].start, requests[i].goal);
    if (agent.shortest > 0) result.sum_of_shortest += agent.shortest;
    if (robot.status == PlanStatus::Success) {
      agent.arrival = std::llround(robot.itinerary.arrival);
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
  result.runtime_s = secondsSince(started);
  return result;
}

}  // namespace rail_planner::planning
