// Plan quality against time (issue 13): MAPF mode on the shared Moving AI
// maps, first k agents of -random-1.scen (rail_ring: its -k30 scenario), at
// improvement budgets 0, 1 and 5 s. Per run: the first solution's soc / Σ
// shortest and time, the final soc / Σ shortest, the improvements and when the
// last came, the wall time including loading, and the validator's verdict.
// Then the rail model: fleets on the fab layouts (load port to load port,
// priorities 1-3, rail kinematics = the track::Kinematics defaults, as
// planning_bench's BM_Fleet), Σ arrival over Σ solo arrival (each robot
// alone on the empty track).
//
//   plan_improver_bench [--data DIR] [--budgets 0,1,5] [--seed N] [--only NAME] [--size N]
//                       [--order robot_id|longest_first|blocking]
//                       [--iterations N] [--order-moves 0|1] [--verbose]
//
// --order-moves 0|1 turns the improver's priority-order moves off or on for
// every instance (default: MapfOptions' off for MAPF, ImproverOptions' on for
// the rail model).
// --verbose adds the neighbourhood kinds' kept / tried counts and final weights.
// --iterations N stops each improvement after N neighbourhoods (the budget
// still bounds it: compare variants by work done, not by a loaded clock);
// cpu_s: the process' CPU time for the run (on a loaded machine the wall
// time is up to several times that).
//
// DIR defaults to ../shared/data beside the checkout; instances whose files
// are absent are reported as skipped.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <algorithm>
#include <numeric>
#include <random>

#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/planning/plan_improver.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace {

using namespace rail_planner;
using Clock = std::chrono::steady_clock;

struct Instance {
  const char* name;
  const char* map;
  const char* scen;
  std::size_t agents;
};

const Instance kInstances[] = {
    {"warehouse-200", "mapf/dev/warehouse-10-20-10-2-1.map", "mapf/dev/warehouse-10-20-10-2-1-random-1.scen", 200},
    {"warehouse-400", "mapf/dev/warehouse-10-20-10-2-1.map", "mapf/dev/warehouse-10-20-10-2-1-random-1.scen", 400},
    {"random-32-32-10-200", "mapf/dev/random-32-32-10.map", "mapf/dev/random-32-32-10-random-1.scen", 200},
    {"den520d-300", "mapf/dev/den520d.map", "mapf/dev/den520d-random-1.scen", 300},
    {"rail_ring-30", "mapf/synthetic/rail_ring.map", "mapf/synthetic/rail_ring-k30.scen", 30},
};

struct RailInstance {
  const char* name;
  const char* map;
  std::size_t robots;
};

const RailInstance kRailInstances[] = {
    {"fab_small-40", "fab/fab_small.map", 40},
    {"fab20k-100", "fab/fab20k.map", 100},
};

// One rail fleet run: first plan (FleetPlanner defaults, Held starts, robot
// id order within a priority), then the improver for `budget` seconds.
void runRail(const RailInstance& instance, const std::string& path, double budget, std::uint64_t seed,
             std::size_t iterations, int order_moves, bool verbose) {
  const std::clock_t cpu_started = std::clock();
  const auto started = Clock::now();
  const track::MovingAiMap grid = track::loadMovingAiMap(path, 1.0);
  const track::TrackMap& map = grid.track;
  std::vector<common::StationIndex> ports;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.neighbours(s).size() == 1) ports.push_back(s);
  }
  std::mt19937 random(7);
  std::shuffle(ports.begin(), ports.end(), random);
  std::vector<planning::Request> requests;
  for (std::size_t i = 0; i < instance.robots && 2 * i + 1 < ports.size(); ++i) {
    planning::Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.priority = 1 + static_cast<int>(i % 3);
    r.start = ports[2 * i];
    r.goal = ports[2 * i + 1];
    requests.push_back(r);
  }
  const track::Kinematics kinematics{};
  planning::FleetPlanner planner(planning::TimeWindowPlanner::Configuration(map, kinematics));
  planning::FleetOptions options;
  options.time_limit_s = 600.0;
  planning::FleetPlan plan = planner.plan(requests, options);
  const double first_s = std::chrono::duration<double>(Clock::now() - started).count();
  planning::ImproverOptions improver_options;
  improver_options.time_limit_s = budget;
  improver_options.seed = seed;
  improver_options.max_iterations = iterations;
  if (order_moves >= 0) {
    improver_options.kinds[static_cast<std::size_t>(planning::NeighbourhoodKind::PriorityOrder)] = order_moves == 1;
  }
  planning::ImprovementStats stats;
  stats.first_cost = stats.final_cost = plan.sum_of_arrivals;
  stats.first_failures = stats.final_failures = plan.failures;
  if (budget > 0.0) stats = planning::PlanImprover(planner.planner()).improve(requests, plan, improver_options);
  const double wall = std::chrono::duration<double>(Clock::now() - started).count();
  const double cpu = static_cast<double>(std::clock() - cpu_started) / CLOCKS_PER_SEC;
  // The bound, untimed: each robot alone on the empty track.
  const reservation::ReservationTable empty(map, kinematics);
  double solo = 0.0;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const auto alone = planner.planner().plan(requests[i], empty);
    if (alone && plan.robots[i].status == planning::PlanStatus::Success) solo += alone.itinerary.arrival;
  }
  const auto report = validation::validate(map, kinematics, plan.itineraries());
  std::printf("%-20s %6.2f %8.3f %8.3f %8.3f %8.3f %7.3f %6zu %8.3f %4zu->%-4zu %s\n", instance.name, budget,
              stats.first_cost / solo, first_s, stats.final_cost / solo, wall, cpu, stats.improvements,
              stats.improvements > 0 ? first_s + stats.last_improvement_s : 0.0, stats.first_failures,
              stats.final_failures, report.ok() ? "ok" : report.summary().c_str());
  if (verbose) {
    std::printf("  %s:", stats.summary().c_str());
    for (std::size_t k = 0; k < planning::kNeighbourhoodKindCount; ++k) {
      std::printf(" %s %zu/%zu", planning::toString(static_cast<planning::NeighbourhoodKind>(k)), stats.improved[k],
                  stats.tried[k]);
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}

std::vector<double> parseBudgets(const std::string& text) {
  std::vector<double> budgets;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) budgets.push_back(std::stod(item));
  return budgets;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = SHARED_DATA_DIR;
  std::vector<double> budgets{0.0, 1.0, 5.0};
  std::uint64_t seed = 1;
  std::string only;
  bool verbose = false;
  int order_moves = -1;  // -1: each model's default (MAPF off, rail on)
  std::size_t size = 8;
  std::size_t iterations = 0;
  planning::OrderRule order = planning::MapfOptions{}.order_rule;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--verbose") {
      verbose = true;
      --i;

    } else if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", argv[i]);
      return 1;
    } else if (flag == "--data") {
      data = argv[i + 1];
    } else if (flag == "--budgets") {
      budgets = parseBudgets(argv[i + 1]);
    } else if (flag == "--seed") {
      seed = std::stoull(argv[i + 1]);
    } else if (flag == "--order") {
      const auto parsed = planning::parseOrderRule(argv[i + 1]);
      if (!parsed) {
        std::fprintf(stderr, "unknown order rule %s\n", argv[i + 1]);
        return 1;
      }
      order = *parsed;
    } else if (flag == "--order-moves") {
      order_moves = std::stoi(argv[i + 1]) != 0 ? 1 : 0;
    } else if (flag == "--iterations") {
      iterations = std::stoul(argv[i + 1]);
    } else if (flag == "--size") {
      size = std::stoul(argv[i + 1]);
    } else if (flag == "--only") {
      only = argv[i + 1];
    } else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 1;
    }
  }
  std::printf("%-20s %6s %8s %8s %8s %8s %7s %6s %8s %9s %s\n", "instance", "budget", "first", "first_s",
              "final", "wall_s", "cpu_s", "impr", "last_s", "failures", "validator");
  for (const Instance& instance : kInstances) {
    if (!only.empty() && only != instance.name) continue;
    const std::string map_path = data + "/" + instance.map;
    const std::string scen_path = data + "/" + instance.scen;
    if (!std::filesystem::exists(map_path) || !std::filesystem::exists(scen_path)) {
      std::printf("%-20s skipped: %s or %s is absent\n", instance.name, map_path.c_str(), scen_path.c_str());
      continue;
    }
    for (const double budget : budgets) {
      const std::clock_t cpu_started = std::clock();
      const auto started = Clock::now();
      const track::MovingAiMap map = track::loadMovingAiMap(map_path, 1.0);
      const auto agents = track::loadMovingAiScenario(scen_path, instance.agents);
      planning::MapfOptions options;
      options.improve_time_s = budget;
      options.seed = seed;
      options.neighbourhood_size = size;
      options.improve_iterations = iterations;
      if (order_moves >= 0) options.order_moves = order_moves == 1;
      options.order_rule = order;
      const planning::MapfResult result = planning::solveMapf(map, agents, options);
      const double wall = std::chrono::duration<double>(Clock::now() - started).count();
      const double cpu = static_cast<double>(std::clock() - cpu_started) / CLOCKS_PER_SEC;
      const double load = wall - result.runtime_s;
      const auto report = validation::validate(map.track, planning::mapfKinematics(), result.itineraries,
                                               {}, validation::ValidatorOptions::mapf());
      const double shortest = static_cast<double>(std::max<std::int64_t>(1, result.sum_of_shortest));
      std::printf("%-20s %6.2f %8.3f %8.3f %8.3f %8.3f %7.3f %6zu %8.3f %4zu->%-4zu %s\n", instance.name, budget,
                  static_cast<double>(result.first_soc) / shortest, load + result.first_runtime_s,
                  result.socRatio(), wall, cpu, result.improvement.improvements,
                  result.improvement.improvements > 0
                      ? load + result.first_runtime_s + result.improvement.last_improvement_s
                      : 0.0,
                  result.first_failures, result.failures, report.ok() ? "ok" : report.summary().c_str());
      if (verbose) {
        const auto& stats = result.improvement;
        std::printf("  %zu neighbourhoods (%zu cut, %zu incomplete):", stats.iterations, stats.cut,
                    stats.incomplete);
        for (std::size_t k = 0; k < planning::kNeighbourhoodKindCount; ++k) {
          std::printf(" %s %zu/%zu (w %.3f)", planning::toString(static_cast<planning::NeighbourhoodKind>(k)),
                      stats.improved[k], stats.tried[k], stats.weights[k]);
        }
        std::printf("\n");
      }
      std::fflush(stdout);
    }
  }
  for (const RailInstance& instance : kRailInstances) {
    if (!only.empty() && only != instance.name) continue;
    const std::string path = data + "/" + instance.map;
    if (!std::filesystem::exists(path)) {
      std::printf("%-20s skipped: %s is absent\n", instance.name, path.c_str());
      continue;
    }
    for (const double budget : budgets) runRail(instance, path, budget, seed, iterations, order_moves, verbose);
  }
  return 0;
}
