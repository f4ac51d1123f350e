#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <rail_planner/DeliveryTask.h>
#include <rail_planner/ReservedPath.h>
#include <rail_planner/ReservedPaths.h>
#include <rail_planner/RobotStatus.h>
#include <rail_planner/TdoaCycle.h>
#include <ros/time.h>

#include "rail_planner/localization/rail_localizer.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner/track/workshop_config.hpp"
#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner_adapters/delivery_order.hpp"
#include "rail_planner_adapters/expected.hpp"
#include "rail_planner_adapters/reserved_plan.hpp"
#include "rail_planner_adapters/robot_report.hpp"
#include "rail_planner_adapters/tdoa_cycle.hpp"

/**
 * Pure conversions between the package's ROS messages and the core's types
 * (cartographer_ros msg_conversion.h): no node, no master, no clock. Stations
 * and robots travel as the workshop file's ids; times as ROS times through
 * the plan epoch (time_conversions.hpp). Every conversion of bad input
 * returns the reason instead of a value: the node logs it (ROS_WARN), answers
 * it where there is a reply, and keeps running.
 *
 * All functions throw std::invalid_argument only for a plan epoch that is no
 * ROS time (a programming error, not bad input).
 */
namespace rail_planner_ros {

using rail_planner_adapters::DeliveryOrder;
using rail_planner_adapters::Expected;
using rail_planner_adapters::ReservedPlan;
using rail_planner_adapters::RobotReport;
using rail_planner_adapters::RobotTdoaCycle;

/// The variance a pose reports for what is not estimated: its orientation
/// (rad²), and z of a 2-D fix (m²).
inline constexpr double kNotEstimatedVariance = 1e6;

// ------------------------------------------------------------ DeliveryTask --

/**
 * A task from `tasks` or the add_task service.
 * @param msg the message
 * @param workshop its track (station ids) and fleet (robot ids)
 * @param epoch_unix_s the plan epoch
 * @param now the plan time a zero release_time stands for
 * @return the order, or why not (rail_planner_adapters::toDeliveryOrder)
 */
Expected<DeliveryOrder> fromRos(const rail_planner::DeliveryTask& msg,
                                const rail_planner::track::WorkshopConfig& workshop, double epoch_unix_s,
                                rail_planner::common::Time now);

/// The message of an order.
/// @param order the order
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @return the message, or why not (a bad index or time)
Expected<rail_planner::DeliveryTask> toRos(const DeliveryOrder& order, const rail_planner::track::TrackMap& map,
                                           double epoch_unix_s);

// --------------------------------------------------------------- TdoaCycle --

/**
 * A cycle from `uwb/tdoa`.
 * @param msg the message (header.stamp: when it was measured)
 * @param anchors the configured anchors (the message names their ids)
 * @param epoch_unix_s the plan epoch
 * @return the cycle, or why not (rail_planner_adapters::toTdoaCycle)
 */
Expected<RobotTdoaCycle> fromRos(const rail_planner::TdoaCycle& msg, const rail_planner::uwb::AnchorTable& anchors,
                                 double epoch_unix_s);

/// The message of a cycle.
/// @param cycle the cycle (pair indices are columns of `anchors`)
/// @param anchors the anchor table (ids)
/// @param epoch_unix_s the plan epoch
/// @param frame_id header.frame_id: the anchors' frame
/// @return the message, or why not (rail_planner_adapters::toFields, a bad time)
Expected<rail_planner::TdoaCycle> toRos(const RobotTdoaCycle& cycle, const rail_planner::uwb::AnchorTable& anchors,
                                        double epoch_unix_s, const std::string& frame_id);

// ------------------------------------------------------------- RobotStatus --

/// A report from `robots/status`.
/// @param msg the message
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @return the report, or why not (rail_planner_adapters::toRobotReport)
Expected<RobotReport> fromRos(const rail_planner::RobotStatus& msg, const rail_planner::track::TrackMap& map,
                              double epoch_unix_s);

/// The message of a report.
/// @param report the report
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @return the message, or why not (rail_planner_adapters::toFields, a bad time)
Expected<rail_planner::RobotStatus> toRos(const RobotReport& report, const rail_planner::track::TrackMap& map,
                                          double epoch_unix_s);

// ------------------------------------------------- ReservedPath(s) --

/**
 * The message of a robot's reservation.
 * @param plan the itinerary and what the coordinator says about it
 * @param map the track (station ids)
 * @param epoch_unix_s the plan epoch
 * @param issued header.stamp: when the plan was issued
 * @param frame_id header.frame_id: the map frame
 * @return the message, or why not (rail_planner_adapters::toFields, a time
 *         outside ROS's range)
 */
Expected<rail_planner::ReservedPath> toRos(const ReservedPlan& plan, const rail_planner::track::TrackMap& map,
                                           double epoch_unix_s, const ros::Time& issued, const std::string& frame_id);

/// A reservation from a message (a robot's side, and the tests' validator).
/// @param msg the message
/// @param map the track (station ids)
/// @param epoch_unix_s the plan epoch
/// @return the plan, or why not (rail_planner_adapters::toReservedPlan, open_ended
///         and t_out disagreeing)
Expected<ReservedPlan> fromRos(const rail_planner::ReservedPath& msg, const rail_planner::track::TrackMap& map,
                               double epoch_unix_s);

/// Every robot's reservation in one message.
/// @param plans one per robot
/// @param map, epoch_unix_s, issued, frame_id as for one ReservedPath
/// @return the message, or the first plan's failure
Expected<rail_planner::ReservedPaths> toRos(const std::vector<ReservedPlan>& plans,
                                            const rail_planner::track::TrackMap& map, double epoch_unix_s,
                                            const ros::Time& issued, const std::string& frame_id);

/// The reservations of a ReservedPaths.
/// @param msg the message
/// @param map, epoch_unix_s as for one ReservedPath
/// @return the plans, or the first path's failure
Expected<std::vector<ReservedPlan>> fromRos(const rail_planner::ReservedPaths& msg,
                                            const rail_planner::track::TrackMap& map, double epoch_unix_s);

// -------------------------------------------------------------------- pose --

/**
 * A robot's pose from its UWB fix and the rail localizer: the position is the
 * rail-snapped one (x, y of the estimate; z of the fix when it is 3-D, else
 * 0), the position covariance is the solver's (the 2×2 or 3×3 block; with a
 * known height its z entries are 0; a 2-D fix's z variance is
 * kNotEstimatedVariance), the orientation is not estimated (identity,
 * variance kNotEstimatedVariance).
 * @param fix the solver's result (must be a success)
 * @param on_rail the localizer's estimate after the fix (its time is the stamp)
 * @param epoch_unix_s the plan epoch
 * @param frame_id the anchors' frame
 * @return the message, or why not: a failed fix, a fix or covariance of the
 *         wrong size or not finite, a non-finite estimate, an empty frame id,
 *         a bad time
 */
Expected<geometry_msgs::PoseWithCovarianceStamped> toRos(const rail_planner::uwb::SolverResult& fix,
                                                         const rail_planner::localization::RailEstimate& on_rail,
                                                         double epoch_unix_s, const std::string& frame_id);

}  // namespace rail_planner_ros
