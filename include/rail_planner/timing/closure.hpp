#pragma once

#include <cstdint>

#include "rail_planner/common/types.hpp"

namespace rail_planner::timing {

/// A piece of track shut for everyone during [from, until): the station or
/// segment a faulted robot stands on (ERRATA 10), or maintenance.
struct Closure {
  enum class Resource { Station, Segment };
  Resource resource = Resource::Station;
  std::uint32_t index = 0;                    ///< StationIndex or SegmentIndex
  common::Time from = 0.0;
  common::Time until = common::kInfiniteTime;
  common::RobotId cause = -1;                 ///< the faulted robot, -1 for none
};

}  // namespace rail_planner::timing
