// The `rail_planner` command line: registers the command families and turns
// errors into a message on stderr and a non-zero exit code.
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "rail_planner/common/config_error.hpp"

namespace rail_planner::cli {
int& exitCode() {
  static int code = 0;
  return code;
}
}  // namespace rail_planner::cli

int main(int argc, char** argv) {
  CLI::App app{"rail_planner: conflict-free timed routes and UWB positioning for rail robots"};
  app.require_subcommand(1);
  rail_planner::cli::registerMapCommands(app);
  rail_planner::cli::registerMapfCommands(app);
  rail_planner::cli::registerFleetCommands(app);
  rail_planner::cli::registerDispatchCommand(app);
  rail_planner::cli::registerPlanCommand(app);
  rail_planner::cli::registerRouteCommand(app);
  rail_planner::cli::registerSimulateCommand(app);
  rail_planner::cli::registerUwbCommands(app);
  rail_planner::cli::registerValidateCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const rail_planner::common::ConfigError& error) {
    std::cerr << "error: " << error.what() << '\n';
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "error: " << error.what() << '\n';
    return 1;
  }
  return rail_planner::cli::exitCode();
}
