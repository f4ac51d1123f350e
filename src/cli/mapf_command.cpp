// `rail_planner mapf --map M.map --scen S.scen --agents K [--time-limit S]
// [--improve S] [--out plan.json]`: MAPF compatibility mode (issue 3 item 5) on Moving AI
// benchmark files. Prints one summary line; exit code 0 when every agent has
// a path, 3 when some have none (errors: 1, or 2 for unreadable files).
//
// JSON time convention (integer MAPF timesteps): a path entry [x, y, t_in,
// t_out] says the agent arrives at cell (x, y) at timestep t_in (0 for the
// start) and is there through timestep t_out; it is at the next entry's cell
// at t_out + 1. A wait is a longer [t_in, t_out]. The last entry's t_out is
// null: the agent stays at its goal. soc = Σ over agents of the timestep it
// reaches its goal for good (the last entry's t_in); makespan = the largest.
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "rail_planner/io/plan_status.hpp"
#include "rail_planner/planning/config_space_fleet.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

namespace rail_planner::cli {
namespace {

struct MapfArguments {
  std::string map;
  std::string scen;
  std::size_t agents = 0;
  double time_limit_s = 60.0;
  std::size_t restarts = 100;
  bool hold_starts = false;
  double improve_s = 1.0;
  std::string order = "shortest_first";
  std::uint64_t seed = 1;
  std::string out;
  std::string solver = "auto";
};

constexpr const char* kTimeConvention =
    "path entries [x, y, t_in, t_out] in integer timesteps: the agent arrives at (x, y) at t_in "
    "(0 for the start) and is there through t_out, at the next cell at t_out + 1; the last t_out "
    "is null (it stays at its goal); soc = sum of the arrival timesteps at the goals";

nlohmann::ordered_json toJson(const planning::MapfResult& result, const MapfArguments& args) {
  using json = nlohmann::ordered_json;
  json agents = json::array();
  for (const planning::MapfAgentResult& agent : result.agents) {
    json path = json::array();
    for (const planning::MapfPathEntry& entry : agent.path) {
      path.push_back({entry.cell.x, entry.cell.y, entry.t_in,
                      entry.t_out ? json(*entry.t_out) : json(nullptr)});
    }
    const io::PlanOutcome outcome = io::planStatus(agent.status);  // plan.json's status set
    json entry{{"id", agent.id},
               {"start", {agent.start.x, agent.start.y}},
               {"goal", {agent.goal.x, agent.goal.y}},
               {"status", io::toString(outcome.status)}};
    if (!outcome.reason.empty()) entry["reason"] = outcome.reason;
    entry["path"] = std::move(path);
    agents.push_back(std::move(entry));
  }
  return json{{"solved", result.solved},
          {"soc", result.soc},
          {"makespan", result.makespan},
          {"runtime_s", result.runtime_s},
          {"map", args.map},
          {"scen", args.scen},
          {"failures", result.failures},
          {"sum_of_individual_shortest", result.sum_of_shortest},
          {"soc_ratio", result.socRatio()},
          {"attempts", result.attempts},
          {"first_solution",
           {{"order", args.order},
            {"soc", result.first_soc},
            {"failures", result.first_failures},
            {"runtime_s", result.first_runtime_s}}},
          {"improvement",
           {{"budget_s", args.improve_s},
            {"iterations", result.improvement.iterations},
            {"improvements", result.improvement.improvements},
            {"last_improvement_s", result.improvement.last_improvement_s},
            {"runtime_s", result.improvement.runtime_s},
            {"seed", args.seed}}},
          {"time_convention", kTimeConvention},
          {"agents", std::move(agents)}};
}

void runMapf(const MapfArguments& args) {
  const track::MovingAiMap map = track::loadMovingAiMap(args.map, 1.0);
  const std::vector<track::ScenarioAgent> agents = track::loadMovingAiScenario(args.scen, args.agents);
  track::checkScenarioAgainstMap(agents, map, args.scen);
  if (agents.size() < args.agents) {
    std::cerr << "warning: " << args.scen << " has only " << agents.size() << " agents\n";
  }
  planning::MapfOptions options;
  options.time_limit_s = args.time_limit_s;
  options.max_restarts = args.restarts;
  options.unplanned_starts =
      args.hold_starts ? planning::UnplannedStarts::Held : planning::UnplannedStarts::Lazy;
  options.improve_time_s = args.improve_s;
  options.order_rule = *planning::parseOrderRule(args.order);  // checked by the option
  options.seed = args.seed;
  const planning::MapfResult result = planning::solveMapfWith(
      map, agents, options, *planning::parseFleetSolver(args.solver), args.seed);

  if (!args.out.empty()) {
    std::ofstream out(args.out);
    if (!out) throw std::runtime_error("cannot write " + args.out);
    // One agent a line: readable, and small enough for 1,000 agents.
    const nlohmann::ordered_json document = toJson(result, args);
    out << "{\n";
    for (auto it = document.begin(); it != document.end(); ++it) {
      if (it.key() == "agents") continue;
      out << "  " << nlohmann::json(it.key()).dump() << ": " << it.value().dump() << ",\n";
    }
    out << "  \"agents\": [";
    const auto& list = document["agents"];
    for (std::size_t i = 0; i < list.size(); ++i) {
      out << (i == 0 ? "\n    " : ",\n    ") << list[i].dump();
    }
    out << "\n  ]\n}\n";
    if (!out) throw std::runtime_error("failed writing " + args.out);
  }
  std::ostringstream line;
  line << "solved: " << (result.solved ? "yes" : "no") << ", agents: " << agents.size()
       << " (" << result.failures << " failed), soc: " << result.soc
       << ", makespan: " << result.makespan << ", soc/sum_shortest: " << std::fixed
       << std::setprecision(3) << result.socRatio() << ", runtime: " << result.runtime_s
       << " s, attempts: " << result.attempts;
  std::cout << line.str() << '\n';
  std::ostringstream improve;
  improve << std::fixed << std::setprecision(3) << "improve: first soc " << result.first_soc << " ("
          << result.first_failures << " failed, " << result.first_runtime_s << " s), final soc "
          << result.soc << " (" << result.failures << " failed), " << result.improvement.improvements
          << " improvements in " << result.improvement.iterations << " neighbourhoods, last at ";
  if (result.improvement.improvements > 0) {
    improve << result.first_runtime_s + result.improvement.last_improvement_s << " s";
  } else {
    improve << "-";
  }
  std::cout << improve.str() << '\n';
  exitCode() = result.solved ? 0 : 3;
}

}  // namespace

void registerMapfCommands(CLI::App& app) {
  auto args = std::make_shared<MapfArguments>();
  CLI::App* command = app.add_subcommand(
      "mapf",
      "MAPF compatibility mode on Moving AI files: prioritized time-window planning, unit cells; "
      "exit 0 when solved, 3 when some agent has no path");
  command->add_option("--map", args->map, "Moving AI .map file")->required()->check(CLI::ExistingFile);
  command->add_option("--scen", args->scen, "Moving AI .scen file")->required()->check(CLI::ExistingFile);
  command->add_option("--agents", args->agents, "the first K agents of the scenario")
      ->required()
      ->check(CLI::PositiveNumber);
  command->add_option("--time-limit", args->time_limit_s, "wall clock limit in seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->add_option("--restarts", args->restarts,
                      "restarts with the failed agents first, within the time limit")
      ->capture_default_str();
  command->add_flag("--hold-starts", args->hold_starts,
                    "agents not yet planned block their start cells (the rail fleet's rule)");
  command->add_option("--improve", args->improve_s,
                      "seconds for the anytime improver after the first solution (within "
                      "--time-limit); 0: the first solution only")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_option("--order", args->order,
                      "the first solution's planning order: shortest_first (short trips park before "
                      "long ones pass), blocking (starts on others' routes first, goals on them last), "
                      "longest_first, robot_id (scenario order)")
      ->capture_default_str()
      ->check(CLI::IsMember({"shortest_first", "blocking", "longest_first", "robot_id"}));
  command->add_option("--seed", args->seed, "the improver's seed (same seed, same search)")
      ->capture_default_str();
  command->add_option("--out", args->out, "write the solution as JSON (see the time convention)");
  command->add_option("--solver", args->solver,
                      "prioritized, pibt, lacam (configuration-space search), or auto: prioritized, "
                      "then lacam within the time left if an agent is left unplanned")
      ->capture_default_str()
      ->check(CLI::IsMember({"prioritized", "pibt", "lacam", "auto"}));
  command->callback([args]() { runMapf(*args); });
}

}  // namespace rail_planner::cli
