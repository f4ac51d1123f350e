#pragma once

#include <cstdint>

#include "rail_planner/common/types.hpp"

namespace rail_planner::session {

/// A wall-clock instant as ROS carries it (ros::Time: sec, nsec): seconds and
/// nanoseconds since the Unix epoch (UTC), nanoseconds in [0, 10^9).
struct UnixStamp {
  std::int64_t seconds = 0;
  std::uint32_t nanoseconds = 0;
};

/**
 * The plan's epoch: the wall-clock instant that is plan time 0. The core
 * counts common::Time in seconds since it; front ends map their clocks here
 * and nowhere else (STYLE.md section 5): ROS time (sec, nsec), LCM stamps
 * (int64 microseconds, `utime`), or plain seconds since the Unix epoch.
 *
 * The origin is kept in integer nanoseconds, so a wall instant maps to plan
 * time and back to the same nanosecond while it lies within about 23 days
 * (2·10^15 ns) of the origin (one correctly rounded division and one
 * multiplication); farther out the error grows by about 1 ns per 10^15 ns.
 */
class PlanEpoch {
 public:
  /// @param origin_unix_ns plan time 0, in nanoseconds since the Unix epoch
  explicit PlanEpoch(std::int64_t origin_unix_ns = 0) : origin_ns_(origin_unix_ns) {}

  /**
   * @param seconds plan time 0 in seconds since the Unix epoch (e.g. ros::Time::toSec())
   * @return the epoch, rounded to the nanosecond
   * @throw std::invalid_argument on a non-finite or out-of-range value
   */
  static PlanEpoch atUnixSeconds(double seconds);

  /// @return an epoch at this instant of std::chrono::system_clock
  static PlanEpoch now();

  /// Plan time 0 in nanoseconds since the Unix epoch.
  std::int64_t originUnixNanoseconds() const { return origin_ns_; }
  /// Plan time 0 in seconds since the Unix epoch.
  double originUnixSeconds() const;

  /// @param unix_ns a wall instant in nanoseconds since the Unix epoch
  /// @return its plan time in seconds
  common::Time fromUnixNanoseconds(std::int64_t unix_ns) const;
  /// @param unix_us a wall instant in microseconds since the Unix epoch (an LCM `utime`)
  /// @return its plan time in seconds
  common::Time fromUnixMicroseconds(std::int64_t unix_us) const;
  /**
   * @param stamp a wall instant as (seconds, nanoseconds), e.g. a ros::Time
   * @return its plan time in seconds
   * @throw std::invalid_argument on nanoseconds >= 10^9
   */
  common::Time fromStamp(const UnixStamp& stamp) const;
  /// @param unix_s a wall instant in seconds since the Unix epoch
  /// @return its plan time in seconds (NaN and infinities pass through)
  common::Time fromUnixSeconds(double unix_s) const;

  /**
   * @param plan_t a plan time in seconds
   * @return the wall instant, rounded to the nearest nanosecond
   * @throw std::invalid_argument on a non-finite time or one outside the int64 range
   */
  std::int64_t toUnixNanoseconds(common::Time plan_t) const;
  /// As toUnixNanoseconds(), rounded to the nearest microsecond (an LCM `utime`).
  /// @throw std::invalid_argument as toUnixNanoseconds()
  std::int64_t toUnixMicroseconds(common::Time plan_t) const;
  /// As toUnixNanoseconds(), as (seconds, nanoseconds) for a ros::Time.
  /// @throw std::invalid_argument as toUnixNanoseconds()
  UnixStamp toStamp(common::Time plan_t) const;
  /// @param plan_t a plan time in seconds
  /// @return seconds since the Unix epoch (NaN and infinities pass through)
  double toUnixSeconds(common::Time plan_t) const;

 private:
  std::int64_t origin_ns_;
};

}  // namespace rail_planner::session
