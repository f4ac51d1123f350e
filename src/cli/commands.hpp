#pragma once

#include <CLI/CLI.hpp>

namespace rail_planner::cli {

// Each command family lives in its own file and registers its subcommands on
// the top-level app. A subcommand's callback does the work and returns the
// process exit code through `exitCode()`; errors are thrown and printed by main.

/// Exit code a subcommand callback set (0 when none did).
int& exitCode();

/// `map info`, `route`, `render` (src/cli/map_commands.cpp)
void registerMapCommands(CLI::App& app);

/// `route` (src/cli/route_command.cpp)
void registerRouteCommand(CLI::App& app);

/// `tdoa-experiment`, `locate` (src/cli/uwb_commands.cpp)
void registerUwbCommands(CLI::App& app);

/// `validate --config FILE plan.json` (src/cli/validate_command.cpp)
void registerValidateCommand(CLI::App& app);

/// `plan --config FILE --scenario NAME [--out DIR]` (src/cli/plan_command.cpp)
void registerPlanCommand(CLI::App& app);

/// `mapf --map M --scen S --agents K` (src/cli/mapf_command.cpp)
void registerMapfCommands(CLI::App& app);

/// `fleet --config FILE --requests FILE --out plan.json` (src/cli/fleet_command.cpp)
void registerFleetCommands(CLI::App& app);

/// `dispatch --config FILE --tasks FILE` (src/cli/dispatch_command.cpp)
void registerDispatchCommand(CLI::App& app);

/// `simulate --config FILE [--tasks FILE | --rate N] --robots N --hours H --seed S --out DIR` (src/cli/simulate_command.cpp)
void registerSimulateCommand(CLI::App& app);

}  // namespace rail_planner::cli
