// `rail_planner dispatch --config FILE --tasks FILE [--objective sum|makespan]
// [--budget S] [--baseline greedy] [--seed N] [--exact-times] [--coordinate]`:
// assigns a tasks file's notifications to the workshop's robots
// (tasks::Dispatcher) and prints, per robot, its deliveries in order with
// their times, then the totals and, for the dispatcher, the greedy
// baseline's totals beside them. --coordinate drives the legs through the
// Coordinator (conflict-free timed routes) and validates them. Exit code 0
// when every delivery has a robot (and, coordinated, every leg was driven),
// 3 otherwise (2 for files that cannot be used, 1 on other errors).
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/tasks/dispatcher.hpp"
#include "rail_planner/tasks/leg_runner.hpp"
#include "rail_planner/validation/validator.hpp"
#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::cli {
namespace {

struct DispatchArguments {
  std::string config;
  std::string tasks;
  std::string objective = "sum";
  double budget_s = 1.0;
  std::string baseline;
  std::uint64_t seed = 1;
  bool exact_times = false;
  bool coordinate = false;
};

std::string idOf(const track::TrackMap& map, common::StationIndex s) {
  return std::to_string(map.station(s).id);
}

void printAssignment(const track::TrackMap& map, const tasks::Assignment& a) {
  std::printf("%-6s %3s %-8s %-10s %5s %6s %5s %9s %9s %9s %8s\n", "robot", "#", "notif.",
              "material", "units", "depot", "ws", "depart_s", "arrive_s", "done_s", "late_s");
  for (const tasks::RobotSchedule& r : a.robots) {
    const std::string name = r.name.empty() ? std::to_string(r.robot) : r.name;
    if (r.deliveries.empty()) {
      std::printf("%-6s   -  (no deliveries)\n", name.c_str());
      continue;
    }
    for (std::size_t k = 0; k < r.deliveries.size(); ++k) {
      const tasks::PlannedDelivery& d = r.deliveries[k];
      std::string notification = std::to_string(d.notification);
      if (d.parts > 1) notification += "/" + std::to_string(d.part);
      char late[32] = "-";
      if (d.lateness > 0.0) std::snprintf(late, sizeof(late), "%.1f", d.lateness);
      std::printf("%-6s %3zu %-8s %-10s %5d %6s %5s %9.1f %9.1f %9.1f %8s\n", k == 0 ? name.c_str() : "",
                  k + 1, notification.c_str(), d.material.c_str(), d.units, idOf(map, d.depot).c_str(),
                  idOf(map, d.workstation).c_str(), d.depart, d.arrive, d.complete, late);
    }
    std::printf("%-6s     last delivery done at %.1f s, then home to %s\n", "", r.completion,
                idOf(map, r.home).c_str());
  }
  for (const tasks::UnassignedDelivery& u : a.unassigned) {
    std::printf("unassigned: notification %lld (%d %s to %s): %s\n",
                static_cast<long long>(u.delivery.notification), u.delivery.units,
                u.delivery.material.c_str(), idOf(map, u.delivery.workstation).c_str(), u.reason.c_str());
  }
}

void runDispatch(const DispatchArguments& args) {
  const track::WorkshopConfig workshop = track::loadWorkshopConfig(args.config);
  const tasks::TaskConfig config = tasks::loadTaskConfig(args.tasks, workshop);
  tasks::DispatchOptions options;
  options.objective =
      args.objective == "makespan" ? tasks::Objective::Makespan : tasks::Objective::SumOfCompletions;
  options.time_budget_s = args.budget_s;
  options.seed = args.seed;
  options.travel_times = args.exact_times ? tasks::TravelTimeModel::Fastest : tasks::TravelTimeModel::LowerBound;
  const bool greedy = args.baseline == "greedy";
  options.algorithm = greedy ? tasks::Algorithm::Greedy : tasks::Algorithm::RegretLocalSearch;
  tasks::Dispatcher dispatcher(workshop.track, workshop.kinematics, config.setup, options);
  const tasks::Assignment& a = dispatcher.addNotifications(config.notifications, 0.0);

  std::printf("dispatch: %zu notifications, %zu robots, objective %s, %s, %s travel times\n",
              config.notifications.size(), config.setup.robots.size(), tasks::toString(options.objective),
              greedy ? "greedy nearest-idle baseline" : "regret insertion + local search",
              args.exact_times ? "exact (turns included)" : "lower-bound");
  printAssignment(workshop.track, a);
  std::printf("totals: %s\n", a.summary().c_str());
  if (!greedy) {
    std::printf("search: %zu evaluations, %zu moves, %zu rounds, stopped: %s, %.3f s (construction %.3f s, objective %.1f)\n",
                a.stats.evaluations, a.stats.improvements, a.stats.rounds, tasks::toString(a.stats.stop),
                a.stats.runtime_s, a.stats.construction_s, a.stats.construction_objective);
    options.algorithm = tasks::Algorithm::Greedy;
    tasks::Dispatcher baseline(workshop.track, workshop.kinematics, config.setup, options);
    const tasks::Assignment& b = baseline.addNotifications(config.notifications, 0.0);
    const double ours = a.objectiveValue();
    const double theirs = b.objectiveValue();
    std::printf("greedy baseline: %s (the dispatcher's %s is %.1f %% lower)\n", b.summary().c_str(),
                tasks::toString(options.objective), theirs > 0.0 ? 100.0 * (theirs - ours) / theirs : 0.0);
  }
  bool driven = true;
  if (args.coordinate) {
    coordination::Coordinator coordinator(workshop.track, workshop.kinematics);
    const tasks::LegRun run = tasks::driveLegs(coordinator, a);
    const auto report = validation::validate(workshop.track, workshop.kinematics,
                                             coordinator.itineraries(), coordinator.closures());
    std::printf("coordinated: %zu/%zu legs driven, sum of completions %.1f s (%+.1f %% on the estimate), "
                "makespan %.1f s\n",
                run.legs_issued, run.legs, run.sum_of_completions,
                a.sum_of_completions > 0.0 ? 100.0 * (run.sum_of_completions - a.sum_of_completions) / a.sum_of_completions : 0.0,
                run.makespan);
    for (const common::RobotId robot : run.stuck) {
      std::printf("coordinated: robot %lld stands without a plan with legs left (%s)\n",
                  static_cast<long long>(robot), coordination::toString(coordinator.status(robot)));
    }
    std::printf("validator on the coordinated legs: %s\n", report.summary().c_str());
    driven = run.complete() && report.ok();
  } else {
    std::printf("times are the dispatcher's estimates: the coordinator adds the waiting that makes the legs conflict-free (--coordinate)\n");
  }
  exitCode() = a.unassigned.empty() && driven ? 0 : 3;
}

}  // namespace

void registerDispatchCommand(CLI::App& app) {
  auto args = std::make_shared<DispatchArguments>();
  CLI::App* command = app.add_subcommand(
      "dispatch",
      "Assign a tasks file's deliveries to the robots (MD-MTSP) and print the assignment; exit 3 "
      "when some delivery has no robot");
  command->add_option("--config", args->config, "workshop YAML file")->required()->check(CLI::ExistingFile);
  command->add_option("--tasks", args->tasks, "tasks YAML file (docs/dispatcher.md)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--objective", args->objective, "sum (of completion times) or makespan")
      ->capture_default_str()
      ->check(CLI::IsMember({"sum", "makespan"}));
  command->add_option("--budget", args->budget_s, "wall clock for the improvement in seconds")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--baseline", args->baseline, "greedy: the nearest-idle-robot baseline instead")
      ->check(CLI::IsMember({"greedy"}));
  command->add_option("--seed", args->seed, "seed of the search")->capture_default_str();
  command->add_flag("--exact-times", args->exact_times,
                    "exact Table 1 travel times with turns (one search per depot and station) "
                    "instead of the lower bounds");
  command->add_flag("--coordinate", args->coordinate,
                    "drive the legs through the coordinator (conflict-free timed routes) and validate them");
  command->callback([args]() { runDispatch(*args); });
}

}  // namespace rail_planner::cli
