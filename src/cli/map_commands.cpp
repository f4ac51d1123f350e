// `rail_planner map info`, `route`, `render`.
#include "cli/commands.hpp"

namespace rail_planner::cli {

void registerMapCommands(CLI::App& app) {
  (void)app;
}

}  // namespace rail_planner::cli
