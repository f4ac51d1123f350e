#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "rail_planner/session/session_options.hpp"

#include "rail_planner/track/session_settings.hpp"

namespace rail_planner::cli {

/**
 * Adds the fleet session's flags that override a workshop's `session:`
 * section: `--late-tolerance`, `--ahead-tolerance`, `--call-deadline`
 * (seconds, > 0). `--horizon` stays with each command, whose help says what
 * the window means there.
 *
 * @param command the subcommand that runs a session
 * @param settings receives the values given (the rest stay nullopt)
 */
void addSessionFlags(CLI::App& command, track::SessionSettings& settings);

/**
 * The execution monitor's tolerances and the call deadline in force, as the
 * commands print them when the workshop or the command line sets one:
 * "late tolerance 3 s, ahead tolerance 2 s, call deadline 0.5 s" (or "none").
 *
 * @param file the workshop's `session:` section
 * @param command_line what the flags gave
 * @param options the options in force
 * @return the line, or "" when neither sets any of the three
 */
std::string monitorSummary(const track::SessionSettings& file, const track::SessionSettings& command_line,
                           const session::SessionOptions& options);

}  // namespace rail_planner::cli
