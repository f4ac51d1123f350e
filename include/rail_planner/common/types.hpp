#pragma once

#include <cstdint>
#include <limits>

namespace rail_planner::common {

/// Time in seconds since the plan's epoch. The core never uses ros::Time.
using Time = double;
/// A duration in seconds.
using Duration = double;

/// The end of an open-ended window (a parked robot) or of a closure.
inline constexpr Time kInfiniteTime = std::numeric_limits<double>::infinity();
/// Tolerance for comparing times that come from sums of kinematic terms.
inline constexpr Duration kTimeEpsilon = 1e-9;

/// A station as the user numbers it (the paper's station numbers).
using StationId = std::int64_t;
/// A robot as the user numbers it.
using RobotId = std::int64_t;

/// Dense index of a station inside a TrackMap: 0 .. stationCount()-1.
using StationIndex = std::uint32_t;
/// Dense index of a segment inside a TrackMap: 0 .. segmentCount()-1.
using SegmentIndex = std::uint32_t;

inline constexpr StationIndex kNoStation = std::numeric_limits<StationIndex>::max();
inline constexpr SegmentIndex kNoSegment = std::numeric_limits<SegmentIndex>::max();

}  // namespace rail_planner::common
