#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/session/execution_monitor.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/session/robot_choice.hpp"
#include "rail_planner/track/workshop_config.hpp"
#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner_adapters/delivery_order.hpp"
#include "rail_planner_adapters/expected.hpp"
#include "rail_planner_adapters/rail_position.hpp"
#include "rail_planner_adapters/reserved_plan.hpp"

/**
 * Pure conversions between the adapters' core-side structs and the session's
 * types (the node's other half of conversions.hpp): no node, no master.
 */
namespace rail_planner_ros {

/// The session's delivery of an order (the same fields).
rail_planner::session::Delivery toDelivery(const rail_planner_adapters::DeliveryOrder& order);

/**
 * A reported rail position as the session's execution monitor takes it.
 * @param position the report's position (AtStation or OnSegment)
 * @param map the track it was resolved on
 * @return the position, or why not: an unknown location, indices outside the map
 */
rail_planner_adapters::Expected<rail_planner::session::RailPosition> toSessionPosition(
    const rail_planner_adapters::RailPosition& position, const rail_planner::track::TrackMap& map);

/// The fleet of a workshop parked at its homes: one request home → home per
/// robot, with its priority, released at plan time `t`.
/// @param workshop the workshop (its fleet's homes are station ids of its track)
/// @param t the release
/// @return one request per robot, or why not: a home that is not a station
rail_planner_adapters::Expected<std::vector<rail_planner::planning::Request>> parkedAtHome(
    const rail_planner::track::WorkshopConfig& workshop, rail_planner::common::Time t);

/**
 * A robot's reservation as the session has it now: its current itinerary,
 * status, strategy and the horizon end.
 * @param session the fleet
 * @param robot a robot of it
 * @param plan_id the id to give the plan
 * @return the plan
 * @throw std::invalid_argument for a robot not in the fleet
 */
rail_planner_adapters::ReservedPlan reservedPlan(const rail_planner::session::FleetSession& session,
                                                 rail_planner::common::RobotId robot, std::uint64_t plan_id);

/// Whether two plans reserve the same: robot, priority, status, strategy,
/// every visit's station and times, and the pass order (plan_id and valid_until aside).
bool samePlan(const rail_planner_adapters::ReservedPlan& a, const rail_planner_adapters::ReservedPlan& b);

/**
 * The pose of a fix that is not on the rail (a robot the rail localizer does
 * not follow: parked, held, faulted): the solver's position and covariance
 * as they are, otherwise as toRos(fix, on_rail, ...).
 * @param fix the solver's result (a success)
 * @param t its plan time (the stamp)
 * @param epoch_unix_s the plan epoch
 * @param frame_id the anchors' frame
 * @return the message, or why not (as toRos of a pose)
 */
rail_planner_adapters::Expected<geometry_msgs::PoseWithCovarianceStamped> poseOfFix(
    const rail_planner::uwb::SolverResult& fix, rail_planner::common::Time t, double epoch_unix_s,
    const std::string& frame_id);

}  // namespace rail_planner_ros
