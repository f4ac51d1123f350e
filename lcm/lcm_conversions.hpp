#pragma once

#include <cstdint>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner_adapters/expected.hpp"
#include "rail_planner_adapters/reserved_plan.hpp"
#include "rail_planner_adapters/robot_report.hpp"
#include "rail_planner_adapters/tdoa_cycle.hpp"
#include "rail_planner_lcm/reservation_t.hpp"
#include "rail_planner_lcm/robot_state_t.hpp"
#include "rail_planner_lcm/tdoa_cycle_t.hpp"

/**
 * Pure conversions between the LCM types (the files in lcmtypes/) and the core's
 * types, the LCM twin of ros/conversions.hpp: the same checks (through
 * rail_planner_adapters), the same ids. Times are LCM's `utime`, integer
 * microseconds since the Unix epoch, mapped to plan time through the plan
 * epoch (so plan times travel rounded to the microsecond); "open-ended" and
 * "none" are INT64_MAX (station_visit_t::OPEN_ENDED, reservation_t::NONE),
 * common::kInfiniteTime on the core's side. Bad input gives the reason, not a
 * value; only a plan epoch that is not a finite time >= 0 throws
 * std::invalid_argument (a programming error).
 */
namespace rail_planner_lcm {

using rail_planner_adapters::Expected;
using rail_planner_adapters::ReservedPlan;
using rail_planner_adapters::RobotReport;
using rail_planner_adapters::RobotTdoaCycle;

/// The `utime` standing for +inf (open-ended, none).
inline constexpr std::int64_t kNeverUtime = station_visit_t::OPEN_ENDED;

/// @param utime microseconds since the Unix epoch
/// @param epoch_unix_s the plan epoch
/// @return plan seconds of `utime` (negative before the epoch; +inf for kNeverUtime)
/// @throw std::invalid_argument on an epoch that is not finite and >= 0
rail_planner::common::Time toPlanTime(std::int64_t utime, double epoch_unix_s);

/// @param t plan seconds
/// @param epoch_unix_s the plan epoch
/// @return the `utime` of plan time t (kNeverUtime for +inf), or why not: NaN,
///         -inf, or a time beyond the int64 microsecond range
/// @throw std::invalid_argument on an epoch that is not finite and >= 0
Expected<std::int64_t> toUtime(rail_planner::common::Time t, double epoch_unix_s);

/// A robot's state from RAIL_PLANNER_STATE.
/// @param msg the message
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @return the report, or why not (rail_planner_adapters::toRobotReport)
Expected<RobotReport> fromLcm(const robot_state_t& msg, const rail_planner::track::TrackMap& map,
                              double epoch_unix_s);
/// The message of a report.
/// @param report the report
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @return the message, or why not (rail_planner_adapters::toFields, a bad time)
Expected<robot_state_t> toLcm(const RobotReport& report, const rail_planner::track::TrackMap& map,
                              double epoch_unix_s);

/// A reservation from RAIL_PLANNER_RESERVATION_<id> (the robot's side).
/// @param msg the message
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @return the plan, or why not (rail_planner_adapters::toReservedPlan; counts
///         that disagree with the arrays; a negative plan id)
Expected<ReservedPlan> fromLcm(const reservation_t& msg, const rail_planner::track::TrackMap& map,
                               double epoch_unix_s);
/// The message of a reservation.
/// @param plan the plan
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @param issued_utime when it is issued (the message's utime)
/// @return the message, or why not (rail_planner_adapters::toFields, a plan id
///         beyond int64, a time out of range)
Expected<reservation_t> toLcm(const ReservedPlan& plan, const rail_planner::track::TrackMap& map,
                              double epoch_unix_s, std::int64_t issued_utime);

/**
 * The messages of a whole fleet's reservations, one per plan in its order
 * (each to its robot's channel), with the fleet's pass order in the visits'
 * after_robots: per visit, the robot that holds that station last before it
 * (rail_planner_adapters::setPassOrder over the plans' itineraries; the
 * plans' own pass_after is replaced).
 * @param fleet every robot's plan
 * @param map the track (station ids)
 * @param epoch_unix_s the plan epoch
 * @param issued_utime when they are issued
 * @return per plan the message, or why not (as toLcm of one plan)
 */
std::vector<Expected<reservation_t>> toLcm(std::vector<ReservedPlan> fleet, const rail_planner::track::TrackMap& map,
                                          double epoch_unix_s, std::int64_t issued_utime);

/// A TDOA cycle from RAIL_PLANNER_TDOA.
/// @param msg the message
/// @param anchors the configured anchors (the message names their ids)
/// @param epoch_unix_s the plan epoch
/// @return the cycle, or why not (rail_planner_adapters::toTdoaCycle; counts
///         that disagree with the arrays)
Expected<RobotTdoaCycle> fromLcm(const tdoa_cycle_t& msg, const rail_planner::uwb::AnchorTable& anchors,
                                 double epoch_unix_s);
/// The message of a cycle.
/// @param cycle the cycle (pair indices are columns of `anchors`)
/// @param anchors the anchor table (ids)
/// @param epoch_unix_s the plan epoch
/// @return the message, or why not (rail_planner_adapters::toFields, a bad time)
Expected<tdoa_cycle_t> toLcm(const RobotTdoaCycle& cycle, const rail_planner::uwb::AnchorTable& anchors,
                             double epoch_unix_s);

}  // namespace rail_planner_lcm
