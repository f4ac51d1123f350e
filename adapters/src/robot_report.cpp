#include "rail_planner_adapters/robot_report.hpp"

#include <string>

#include "internal/checks.hpp"

namespace rail_planner_adapters {

namespace {

/// The checks both directions share, on the plain numbers.
std::optional<ConversionError> checkNumbers(RobotCondition condition, double speed_mps, double delay_s,
                                            double time) {
  if (!internal::finiteNonNegative(speed_mps)) {
    return conversionError("speed_mps ", speed_mps, " is not a finite speed >= 0");
  }
  if (!internal::finiteNonNegative(delay_s)) {
    return conversionError("delay_s ", delay_s, " is not a finite delay >= 0");
  }
  if (delay_s != 0.0 && condition != RobotCondition::Late) {
    return conversionError("delay_s ", delay_s, " on a report that is not LATE (it is ", toString(condition), ")");
  }
  return internal::checkPlanTime("stamp", time);
}

std::optional<RobotCondition> conditionFromCode(int code) {
  switch (code) {
    case wire::kConditionOk: return RobotCondition::Ok;
    case wire::kConditionFault: return RobotCondition::Fault;
    case wire::kConditionCleared: return RobotCondition::Cleared;
    case wire::kConditionLate: return RobotCondition::Late;
    default: return std::nullopt;
  }
}

int codeOf(RobotCondition condition) {
  switch (condition) {
    case RobotCondition::Ok: return wire::kConditionOk;
    case RobotCondition::Fault: return wire::kConditionFault;
    case RobotCondition::Cleared: return wire::kConditionCleared;
    case RobotCondition::Late: return wire::kConditionLate;
  }
  return wire::kConditionOk;
}

/// "robot 7: <reason>".
ConversionError aboutRobot(rail_planner::common::RobotId robot, const std::string& reason) {
  return conversionError("robot ", robot, ": ", reason);
}

}  // namespace

const char* toString(RobotCondition condition) {
  switch (condition) {
    case RobotCondition::Ok: return "ok";
    case RobotCondition::Fault: return "fault";
    case RobotCondition::Cleared: return "cleared";
    case RobotCondition::Late: return "late";
  }
  return "unknown";
}

bool RobotReport::operator==(const RobotReport& other) const {
  return robot == other.robot && condition == other.condition && position == other.position &&
         speed_mps == other.speed_mps && delay_s == other.delay_s && time == other.time;
}

Expected<RobotReport> toRobotReport(const RobotReportFields& fields, const rail_planner::track::TrackMap& map) {
  const auto condition = conditionFromCode(fields.condition);
  if (!condition) {
    return aboutRobot(fields.robot, "status " + std::to_string(fields.condition) +
                                        " is not a status code (0 ok, 1 fault, 2 cleared, 3 late)");
  }
  if (auto error = checkNumbers(*condition, fields.speed_mps, fields.delay_s, fields.time)) {
    return aboutRobot(fields.robot, error->message);
  }
  auto position = toRailPosition(fields.position, map);
  if (!position) return aboutRobot(fields.robot, position.error());
  RobotReport report;
  report.robot = fields.robot;
  report.condition = *condition;
  report.position = std::move(position).value();
  report.speed_mps = fields.speed_mps;
  report.delay_s = fields.delay_s;
  report.time = fields.time;
  return report;
}

Expected<RobotReportFields> toFields(const RobotReport& report, const rail_planner::track::TrackMap& map) {
  if (auto error = checkNumbers(report.condition, report.speed_mps, report.delay_s, report.time)) {
    return aboutRobot(report.robot, error->message);
  }
  auto position = toFields(report.position, map);
  if (!position) return aboutRobot(report.robot, position.error());
  RobotReportFields fields;
  fields.robot = report.robot;
  fields.condition = codeOf(report.condition);
  fields.position = std::move(position).value();
  fields.speed_mps = report.speed_mps;
  fields.delay_s = report.delay_s;
  fields.time = report.time;
  return fields;
}

}  // namespace rail_planner_adapters
