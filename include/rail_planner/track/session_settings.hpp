#pragma once

#include <map>
#include <optional>
#include <string>

namespace rail_planner::track {

/**
 * The optional `session:` section of a workshop file: how a fleet session
 * runs the coordinator on this workshop. Plain values as the file gives them
 * (nullopt: not in the file, the session's default applies). The loader
 * checks each value (a finite number > 0, initial_improve_s >= 0; roll_period_s below horizon_s when
 * both are given); the session module turns them into its options and checks
 * them again with the defaults and command-line values they meet there.
 *
 *   session: {horizon_s: 60, roll_period_s: 30, late_tolerance_s: 2.0}
 */
struct SessionSettings {
  /// Rolling-horizon window in seconds (> 0); absent: whole plans.
  std::optional<double> horizon_s;
  /// How often the session rolls the window on (> 0; default horizon_s / 2).
  std::optional<double> roll_period_s;
  /// Execution monitor: a robot reported this much behind its windows (> 0 s) is late.
  std::optional<double> late_tolerance_s;
  /// Execution monitor: a robot reported this much ahead of its windows (> 0 s) is ahead.
  std::optional<double> ahead_tolerance_s;
  /// Wall-clock budget of one session call (an event or a roll), seconds > 0.
  std::optional<double> call_deadline_s;
  /// Wall-clock limit of one planner search, seconds > 0.
  std::optional<double> planner_time_limit_s;
  /// Seconds the anytime improver spends on the session's first plan (>= 0;
  /// 0 = the coordinator's plan as it is, the session's default).
  std::optional<double> initial_improve_s;
  /// The 1-based line of each key the file gives ("horizon_s" -> 12), so that
  /// later checks can point at it.
  std::map<std::string, int> line_of;
};

}  // namespace rail_planner::track
