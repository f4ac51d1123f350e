// `rail_planner validate --config FILE plan.json`: the independent validator on
// a plan file. Prints each violation and a summary; exit code 1 when there is
// a violation, 0 when the plan is conflict-free (2 for an unreadable file, by main).
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "rail_planner/io/plan_json.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::cli {
namespace {

struct ValidateArguments {
  std::string config;
  std::string plan;
  double kinematic_tolerance = 1e-6;
  bool mapf = false;
  bool quiet = false;
};

/// "v_s 1 (config 1.2), L_a 0.4 (config 0.5)"; empty when they agree.
std::string kinematicsDifference(const track::Kinematics& plan, const track::Kinematics& config) {
  std::ostringstream out;
  const auto compare = [&](const char* key, double a, double b) {
    if (a == b) return;
    if (out.tellp() > 0) out << ", ";
    out << key << ' ' << a << " (config " << b << ')';
  };
  compare("v_s", plan.straight_speed_mps, config.straight_speed_mps);
  compare("v_g", plan.turn_speed_mps, config.turn_speed_mps);
  compare("L_n", plan.station_zone_m, config.station_zone_m);
  compare("L_a", plan.robot_length_m, config.robot_length_m);
  compare("max_robots_per_segment", plan.max_robots_per_segment, config.max_robots_per_segment);
  compare("turn_angle_deg", plan.turn_angle_deg, config.turn_angle_deg);
  return out.str();
}

void runValidate(const ValidateArguments& args) {
  const track::WorkshopConfig config = track::loadWorkshopConfig(args.config);
  const io::PlanDocument plan = io::readPlanJson(args.plan, config.track);
  const std::string difference = kinematicsDifference(plan.kinematics, config.kinematics);
  if (!difference.empty()) {
    std::cerr << "warning: " << args.plan << ": kinematics differ from " << args.config << ": "
              << difference << "; validating with the plan's\n";
  }
  std::vector<timing::Itinerary> itineraries;
  itineraries.reserve(plan.robots.size());
  for (const io::PlannedRobot& robot : plan.robots) itineraries.push_back(robot.itinerary);

  validation::ValidatorOptions options =
      args.mapf ? validation::ValidatorOptions::mapf() : validation::ValidatorOptions{};
  options.kinematic_tolerance = args.kinematic_tolerance;
  const validation::ValidationReport report =
      validation::validate(config.track, plan.kinematics, itineraries, plan.closures, options);
  if (!args.quiet) {
    for (const validation::Violation& violation : report.violations) {
      std::cout << violation.describe(config.track) << '\n';
    }
  }
  std::cout << args.plan << ": " << report.summary() << '\n';
  exitCode() = report.ok() ? 0 : 1;
}

}  // namespace

void registerValidateCommand(CLI::App& app) {
  auto args = std::make_shared<ValidateArguments>();
  CLI::App* command = app.add_subcommand(
      "validate", "Check a plan.json with the independent validator; exit 1 on any violation");
  command->add_option("--config", args->config, "workshop YAML file the plan was made for")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("plan", args->plan, "plan.json to check")->required()->check(CLI::ExistingFile);
  command->add_option("--kinematic-tolerance", args->kinematic_tolerance,
                      "slack in seconds for the kinematic equalities")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--mapf", args->mapf, "MAPF mode: no turn cost");
  command->add_flag("-q,--quiet", args->quiet, "print the summary line only");
  command->callback([args] { runValidate(*args); });
}

}  // namespace rail_planner::cli
