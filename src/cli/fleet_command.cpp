// `rail_planner fleet --config FILE --requests FILE --out plan.json [--horizon S] [--improve S]`:
// prioritized time-window planning of a set of requests (format:
// docs/fleet_requests.md) on a workshop; a fleet session adopts the plan and
// writes it as plan.json (docs/plan_schema.md). Prints one line per robot and a summary; exit code 0 when
// every robot has a route, 3 when some have none (1 on errors, 2 for files
// that cannot be used).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/session_flags.hpp"
#include "rail_planner/planning/config_space_fleet.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/plan_improver.hpp"
#include "rail_planner/planning/request_loader.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/session/session_options.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::cli {
namespace {

struct FleetArguments {
  std::string config;
  std::string requests;
  std::string out;
  double time_limit_s = 10.0;
  std::size_t restarts = 0;
  bool lazy_starts = false;
  bool quiet = false;
  std::optional<double> horizon_s;
  track::SessionSettings session;  ///< --late-tolerance, --ahead-tolerance, --call-deadline
  std::string solver = "auto";
  double improve_s = 1.0;
  std::uint64_t seed = 1;
};

// plan.json with the first and the final cost added (readers ignore keys
// they do not know: docs/plan_schema.md).
std::string withImprovement(const std::string& document, const planning::ImprovementStats& stats,
                            const FleetArguments& args, double first_s) {
  const nlohmann::ordered_json record{
      {"first_solution",
       {{"sum_of_arrivals", stats.first_cost}, {"failures", stats.first_failures}, {"runtime_s", first_s}}},
      {"improvement",
       {{"budget_s", args.improve_s},
        {"sum_of_arrivals", stats.final_cost},
        {"failures", stats.final_failures},
        {"iterations", stats.iterations},
        {"improvements", stats.improvements},
        {"last_improvement_s", stats.last_improvement_s},
        {"runtime_s", stats.runtime_s},
        {"seed", args.seed}}}};
  const std::size_t close = document.rfind('}');
  if (close == std::string::npos) return document;
  std::string text = document.substr(0, close);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  text += ",\n  \"first_solution\": " + record["first_solution"].dump() + ",\n  \"improvement\": " +
          record["improvement"].dump() + "\n}\n";
  return text;
}

void runFleet(const FleetArguments& args) {
  const track::WorkshopConfig config = track::loadWorkshopConfig(args.config);
  const std::vector<planning::Request> requests =
      planning::loadFleetRequests(args.requests, config);
  planning::FleetPlanner planner(
      planning::TimeWindowPlanner::Configuration(config.track, config.kinematics));
  planning::FleetOptions options;
  options.time_limit_s = args.time_limit_s;
  options.max_restarts = args.restarts;
  options.unplanned_starts =
      args.lazy_starts ? planning::UnplannedStarts::Lazy : planning::UnplannedStarts::Held;
  // Every solver honours one-way segments (the config-space ones step only
  // the way a segment allows).
  const planning::FleetSolver solver = *planning::parseFleetSolver(args.solver);
  const auto started = std::chrono::steady_clock::now();
  planning::FleetPlan plan = planning::planFleetWith(planner, requests, options, solver);
  // The anytime improver within what is left of the time limit.
  const double first_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  planning::ImproverOptions improver_options;
  improver_options.time_limit_s = std::min(args.improve_s, args.time_limit_s - first_s);
  improver_options.seed = args.seed;
  planning::ImprovementStats improvement;
  improvement.first_cost = improvement.final_cost = plan.sum_of_arrivals;
  improvement.first_failures = improvement.final_failures = plan.failures;
  if (improver_options.time_limit_s > 0.0) {
    improvement = planning::PlanImprover(planner.planner()).improve(requests, plan, improver_options);
  }

  // The session adopts the plan as it is (so it could take events next) and
  // writes it.
  track::SessionSettings overrides = args.session;  // the command line overrides the file
  overrides.horizon_s = args.horizon_s;
  const session::SessionOptions session_options = session::sessionOptions(config, {}, overrides);
  session::FleetSession session(config, session_options);
  const session::SessionResult seeded = session.seed(plan, requests);
  if (!seeded) throw std::runtime_error("the fleet session refused the plan: " + seeded.message);
  if (!args.out.empty()) {
    std::ofstream out(args.out);
    if (!out) throw std::runtime_error("cannot write " + args.out);
    std::ostringstream document;
    session.writePlan(document);
    out << withImprovement(document.str(), improvement, args, first_s);
    if (!out) throw std::runtime_error("failed writing " + args.out);
  }
  if (!args.quiet) {
    for (const planning::RobotPlan& robot : plan.robots) {
      const timing::Itinerary& it = robot.itinerary;
      const auto& map = config.track;
      char line[256];
      if (robot.status == planning::PlanStatus::Success) {
        std::snprintf(line, sizeof(line),
                      "robot %lld (P%d): %lld -> %lld, arrives %.2f s, %.1f m, waits %.2f s, "
                      "%d turns",
                      static_cast<long long>(robot.robot), robot.priority,
                      static_cast<long long>(map.station(it.start()).id),
                      static_cast<long long>(map.station(it.goal()).id), it.arrival, it.distance_m,
                      it.waiting, it.turns);
      } else {
        std::snprintf(line, sizeof(line), "robot %lld (P%d): %s at %lld (%s)",
                      static_cast<long long>(robot.robot), robot.priority,
                      planning::toString(robot.status),
                      static_cast<long long>(map.station(it.start()).id), robot.message.c_str());
      }
      std::cout << line << '\n';
    }
  }
  std::cout << plan.summary() << '\n';
  char last[32] = "-";
  if (improvement.improvements > 0) {
    std::snprintf(last, sizeof(last), "%.3f s", first_s + improvement.last_improvement_s);
  }
  std::printf("improve: first sum of arrivals %.3f s (%zu failed, %.3f s), final %.3f s (%zu failed), "
              "%zu improvements in %zu neighbourhoods, last at %s\n",
              improvement.first_cost, improvement.first_failures, first_s, improvement.final_cost,
              improvement.final_failures, improvement.improvements, improvement.iterations, last);
  std::fflush(stdout);
  if (args.horizon_s || std::isfinite(session_options.horizon_s)) {
    std::cout << "session: planning window " << session_options.horizon_s << " s (to "
              << session.horizonEnd() << " s), rolled every " << session_options.rollPeriod()
              << " s for the events that follow\n";
  }
  const std::string monitor = monitorSummary(config.session, args.session, session_options);
  if (!monitor.empty()) std::cout << "session: " << monitor << '\n';
  exitCode() = plan.complete() ? 0 : 3;
}

}  // namespace

void registerFleetCommands(CLI::App& app) {
  auto args = std::make_shared<FleetArguments>();
  CLI::App* command = app.add_subcommand(
      "fleet",
      "Plan a set of requests in priority order and write plan.json; exit 3 when some robot "
      "has no route");
  command->add_option("--config", args->config, "workshop YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--requests", args->requests, "requests YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", args->out, "plan.json to write");
  command->add_option("--time-limit", args->time_limit_s, "wall clock limit in seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->add_option("--restarts", args->restarts,
                      "after failures, plan again with the failed robots first (gives up the "
                      "strict priority order)")
      ->capture_default_str();
  command->add_flag("--lazy-starts", args->lazy_starts,
                    "robots not yet planned do not block their starts (classic prioritized "
                    "planning, repaired when one fails)");
  command->add_flag("--quiet", args->quiet, "print the summary only");
  command->add_option("--solver", args->solver,
                      "prioritized, pibt, lacam (configuration-space search, then timed), or auto: "
                      "prioritized, then lacam on the whole fleet if a robot is left unplanned")
      ->capture_default_str()
      ->check(CLI::IsMember({"prioritized", "pibt", "lacam", "auto"}));
  command->add_option("--improve", args->improve_s,
                      "seconds for the anytime improver after the first plan (within --time-limit; "
                      "lowers the fleet's sum of arrivals, gives up the strict priority order); 0: "
                      "the first plan only")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--seed", args->seed, "the improver's seed (same seed, same search)")
      ->capture_default_str();
  command->add_option("--horizon", args->horizon_s,
                      "the fleet session's rolling-horizon window in seconds for events after the plan "
                      "(overrides the workshop's session.horizon_s; the plan itself is whole)")
      ->check(CLI::PositiveNumber);
  addSessionFlags(*command, args->session);
  command->callback([args]() { runFleet(*args); });
}

}  // namespace rail_planner::cli
