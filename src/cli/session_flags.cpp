#include "cli/session_flags.hpp"

#include <cmath>
#include <sstream>

namespace rail_planner::cli {

void addSessionFlags(CLI::App& command, track::SessionSettings& settings) {
  command
      .add_option("--late-tolerance", settings.late_tolerance_s,
                  "execution monitor: seconds behind its windows before a robot is late "
                  "(overrides the workshop's session.late_tolerance_s)")
      ->check(CLI::PositiveNumber);
  command
      .add_option("--ahead-tolerance", settings.ahead_tolerance_s,
                  "execution monitor: seconds ahead of its windows before a robot is ahead "
                  "(overrides the workshop's session.ahead_tolerance_s)")
      ->check(CLI::PositiveNumber);
  command
      .add_option("--call-deadline", settings.call_deadline_s,
                  "wall-clock budget in seconds of one session call that coordinates "
                  "(overrides the workshop's session.call_deadline_s)")
      ->check(CLI::PositiveNumber);
}

std::string monitorSummary(const track::SessionSettings& file, const track::SessionSettings& command_line,
                           const session::SessionOptions& options) {
  const auto set = [](const track::SessionSettings& s) {
    return s.late_tolerance_s || s.ahead_tolerance_s || s.call_deadline_s;
  };
  if (!set(file) && !set(command_line)) return "";
  std::ostringstream out;
  out << "late tolerance " << options.late_tolerance_s << " s, ahead tolerance "
      << options.ahead_tolerance_s << " s, call deadline ";
  if (std::isfinite(options.call_deadline_s)) {
    out << options.call_deadline_s << " s";
  } else {
    out << "none";
  }
  return out.str();
}

}  // namespace rail_planner::cli
