#pragma once

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner_adapters/expected.hpp"
#include "rail_planner_adapters/rail_position.hpp"
#include "rail_planner_adapters/wire_codes.hpp"

namespace rail_planner_adapters {

/// What a robot reports about itself.
enum class RobotCondition {
  Ok,       ///< a heartbeat with its position
  Fault,    ///< it broke down
  Cleared,  ///< it is repaired
  Late      ///< it fell behind its reserved windows
};

/// "ok", "fault", "cleared", "late".
const char* toString(RobotCondition condition);

/**
 * A robot's report of where it is, on the core's side of the adapters
 * (RobotStatus on ROS, robot_state_t on LCM): plain indices and plan time,
 * one field per message field. The session's execution monitor will take the
 * same content (phase 2 maps this 1:1 onto its type).
 */
struct RobotReport {
  rail_planner::common::RobotId robot = 0;
  RobotCondition condition = RobotCondition::Ok;
  RailPosition position;
  double speed_mps = 0.0;                     ///< along its direction of travel, >= 0
  rail_planner::common::Duration delay_s = 0.0;  ///< Late: how much later it leaves its station (0: not stated)
  rail_planner::common::Time time = 0.0;      ///< plan time (seconds since the plan epoch), >= 0

  bool operator==(const RobotReport& other) const;
};

/// A report as the messages carry it: codes, station ids, plan time.
struct RobotReportFields {
  rail_planner::common::RobotId robot = 0;
  int condition = wire::kConditionOk;
  RailPositionFields position;
  double speed_mps = 0.0;
  double delay_s = 0.0;
  rail_planner::common::Time time = 0.0;
};

/**
 * Checks a message's report and resolves it against the map.
 * @param fields the message's content
 * @param map the track
 * @return the report, or why not: an unknown condition code, a bad position
 *         (see toRailPosition), a speed or delay that is negative or not
 *         finite, a delay on a report that is not Late, a time that is not
 *         finite or before the plan epoch
 */
Expected<RobotReport> toRobotReport(const RobotReportFields& fields, const rail_planner::track::TrackMap& map);

/// The message form of a report.
/// @param report the report
/// @param map the track
/// @return the fields, or why not (the conditions of toRobotReport)
Expected<RobotReportFields> toFields(const RobotReport& report, const rail_planner::track::TrackMap& map);

}  // namespace rail_planner_adapters
