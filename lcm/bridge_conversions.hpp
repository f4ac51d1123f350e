#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rail_planner/track/track_map.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner/RobotStatus.h"
#include "rail_planner/ReservedPaths.h"
#include "rail_planner/TdoaCycle.h"
#include "rail_planner_adapters/expected.hpp"
#include "rail_planner_lcm/reservation_t.hpp"
#include "rail_planner_lcm/robot_state_t.hpp"
#include "rail_planner_lcm/tdoa_cycle_t.hpp"

/**
 * What the LCM bridge translates, as pure functions: each message goes
 * through the core-side structs of rail_planner_adapters with the existing
 * conversions (ros/conversions.hpp one way, lcm_conversions.hpp the other),
 * so both formats are checked exactly as the node and the robots check them.
 *
 * Both formats carry absolute times, so the bridge needs no clock and no
 * planner epoch: each message is read and written with the same epoch, its
 * own earliest time in whole seconds (messageEpoch()), and comes out at the
 * same instants (to the microsecond LCM keeps).
 */
namespace rail_planner_lcm {

using rail_planner_adapters::Expected;

/// @param earliest_unix_s the earliest time a message names, seconds since the Unix epoch
/// @return that time in whole seconds, 0 for anything earlier or not finite
double messageEpoch(double earliest_unix_s);

/**
 * One reservation_t per path of a ReservedPaths (to publish on
 * reservationChannel(robot_id)), in the message's order.
 * @param msg the planner's reservations
 * @param map the track (station ids)
 * @return per path the LCM message, or why not (fromRos, toLcm): a bad path
 *         does not stop the others
 */
std::vector<Expected<reservation_t>> reservationsOf(const rail_planner::ReservedPaths& msg,
                                                    const rail_planner::track::TrackMap& map);

/// A robot's state from LCM as the node's `robots/status` message.
/// @param msg the robot's message
/// @param map the track (station ids)
/// @return the ROS message, or why not (fromLcm, toRos)
Expected<rail_planner::RobotStatus> robotStatusOf(const robot_state_t& msg, const rail_planner::track::TrackMap& map);

/// A TDOA cycle from LCM as the node's `uwb/tdoa` message.
/// @param msg the robot's message
/// @param anchors the anchor table the robots and the node share
/// @param frame_id header.frame_id: the anchors' frame
/// @return the ROS message, or why not (fromLcm, toRos)
Expected<rail_planner::TdoaCycle> tdoaCycleOf(const tdoa_cycle_t& msg, const rail_planner::uwb::AnchorTable& anchors,
                                              const std::string& frame_id);

}  // namespace rail_planner_lcm
