// SessionOptions: ranges, the workshop file's session: section, the coordinator's options.
#include "rail_planner/session/session_options.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "rail_planner/common/config_error.hpp"

namespace rail_planner::session {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// (key, message) of every value out of range.
std::vector<std::pair<std::string, std::string>> rangeProblems(const SessionOptions& o) {
  std::vector<std::pair<std::string, std::string>> out;
  const auto positive = [&](const char* key, double value, bool infinite_ok) {
    const bool ok = infinite_ok ? value > 0.0 : (std::isfinite(value) && value > 0.0);
    if (!ok) {
      out.emplace_back(key, std::string("must be ") + (infinite_ok ? "> 0" : "finite and > 0") +
                                ", got " + number(value));
    }
  };
  positive("horizon_s", o.horizon_s, true);
  if (o.roll_period_s != 0.0) {
    positive("roll_period_s", o.roll_period_s, false);
    if (!std::isfinite(o.horizon_s)) {
      out.emplace_back("roll_period_s", "needs a horizon_s (without one nothing rolls)");
    } else if (o.roll_period_s >= o.horizon_s) {
      out.emplace_back("roll_period_s", "must be below horizon_s (" + number(o.horizon_s) +
                                            "), or the window runs out between rolls; got " +
                                            number(o.roll_period_s));
    }
  }
  positive("late_tolerance_s", o.late_tolerance_s, false);
  positive("ahead_tolerance_s", o.ahead_tolerance_s, false);
  positive("call_deadline_s", o.call_deadline_s, true);
  positive("planner_time_limit_s", o.planner_time_limit_s, true);
  if (!std::isfinite(o.initial_improve_s) || o.initial_improve_s < 0.0) {
    out.emplace_back("initial_improve_s", "must be a finite number >= 0, got " + number(o.initial_improve_s));
  }
  return out;
}

/// Whether `settings` gives the key named `key` ("horizon_s", ...).
bool isSet(const track::SessionSettings& settings, const std::string& key) {
  if (key == "horizon_s") return settings.horizon_s.has_value();
  if (key == "roll_period_s") return settings.roll_period_s.has_value();
  if (key == "late_tolerance_s") return settings.late_tolerance_s.has_value();
  if (key == "ahead_tolerance_s") return settings.ahead_tolerance_s.has_value();
  if (key == "call_deadline_s") return settings.call_deadline_s.has_value();
  if (key == "planner_time_limit_s") return settings.planner_time_limit_s.has_value();
  if (key == "initial_improve_s") return settings.initial_improve_s.has_value();
  return false;
}

}  // namespace

double SessionOptions::rollPeriod() const {
  if (!std::isfinite(horizon_s)) return common::kInfiniteTime;
  return roll_period_s > 0.0 ? roll_period_s : 0.5 * horizon_s;
}

std::vector<std::string> SessionOptions::problems() const {
  std::vector<std::string> out;
  for (const auto& [key, message] : rangeProblems(*this)) out.push_back(key + ": " + message);
  return out;
}

coordination::CoordinatorOptions SessionOptions::coordinatorOptions() const {
  coordination::CoordinatorOptions c;
  c.horizon_s = horizon_s;
  c.planner_time_limit_s = planner_time_limit_s;
  c.planner_max_expansions = planner_max_expansions;
  c.bound_replanning_by_delay_waiting = bound_replanning_by_delay_waiting;
  c.verify_whole_fleet = verify_whole_fleet;
  return c;
}

SessionOptions applySettings(const track::SessionSettings& settings, SessionOptions defaults) {
  SessionOptions o = std::move(defaults);
  if (settings.horizon_s) o.horizon_s = *settings.horizon_s;
  if (settings.roll_period_s) o.roll_period_s = *settings.roll_period_s;
  if (settings.late_tolerance_s) o.late_tolerance_s = *settings.late_tolerance_s;
  if (settings.ahead_tolerance_s) o.ahead_tolerance_s = *settings.ahead_tolerance_s;
  if (settings.call_deadline_s) o.call_deadline_s = *settings.call_deadline_s;
  if (settings.planner_time_limit_s) o.planner_time_limit_s = *settings.planner_time_limit_s;
  if (settings.initial_improve_s) o.initial_improve_s = *settings.initial_improve_s;
  return o;
}

SessionOptions sessionOptions(const track::WorkshopConfig& config, SessionOptions defaults,
                              const track::SessionSettings& overrides) {
  const SessionOptions o = applySettings(overrides, applySettings(config.session, std::move(defaults)));
  std::vector<common::ConfigProblem> problems;
  for (const auto& [key, message] : rangeProblems(o)) {
    const bool from_command_line = isSet(overrides, key);
    const auto line = config.session.line_of.find(key);
    const int at = from_command_line || line == config.session.line_of.end() ? 0 : line->second;
    problems.push_back(common::ConfigProblem{
        "session." + key, at, 0, message + (from_command_line ? " (set on the command line)" : "")});
  }
  if (!problems.empty()) {
    throw common::ConfigError(config.source_file.empty() ? config.name : config.source_file, problems);
  }
  return o;
}

}  // namespace rail_planner::session
