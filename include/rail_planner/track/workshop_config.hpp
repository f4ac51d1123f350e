#pragma once

#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/session_settings.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::track {

/// A robot of the fleet as configured.
struct RobotSpec {
  common::RobotId id = 0;
  common::StationId home = 0;   ///< the station (usually a material station) it starts from
  int priority = 1;             ///< smaller = higher (ERRATA 10); 0 is reserved for faults
  double payload_kg = 0.0;      ///< optional capacity, 0 when not given
  std::string name;             ///< optional label
};

/// Everything one workshop YAML file holds.
struct WorkshopConfig {
  std::string name;             ///< the file's `name:` (or its stem)
  std::string source_file;      ///< where it was loaded from, for messages
  TrackMap track;
  Kinematics kinematics;
  std::vector<RobotSpec> fleet;
  SessionSettings session;      ///< the optional `session:` section
};

}  // namespace rail_planner::track
