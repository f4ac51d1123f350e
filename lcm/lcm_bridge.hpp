#pragma once

#include <map>
#include <mutex>
#include <string>

#include <lcm/lcm-cpp.hpp>
#include <ros/ros.h>

#include "rail_planner/ReservedPaths.h"
#include "rail_planner/common/types.hpp"
#include "rail_planner/track/workshop_config.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner_lcm/reservation_t.hpp"
#include "rail_planner_lcm/robot_state_t.hpp"
#include "rail_planner_lcm/tdoa_cycle_t.hpp"

namespace rail_planner_lcm {

/// What the bridge has passed on and dropped since it started.
struct BridgeCounts {
  int reservations_sent = 0;     ///< reservation_t published (republications included)
  int reservations_dropped = 0;  ///< paths that did not convert
  int reservations_unchanged = 0;  ///< paths as sent last (plan_id, valid_until): not sent again at once
  int states_sent = 0;           ///< RobotStatus published
  int states_dropped = 0;
  int heartbeats_skipped = 0;    ///< OK states not forwarded (heartbeat_rate_hz)
  int cycles_sent = 0;           ///< TdoaCycle published
  int cycles_dropped = 0;
};

/**
 * The LCM bridge (rail_planner_lcm_bridge): the node's ROS topics on one side,
 * the robots' LCM channels on the other.
 *  - ROS `reserved_paths` (ReservedPaths) → one reservation_t per robot on
 *    RAIL_PLANNER_RESERVATION_<id>, for each robot whose plan_id or
 *    valid_until changed (the node republishes every path on each change and
 *    roll); the latest of each robot
 *    is sent again every republish period, for robots that started late or
 *    lost one (a robot ignores a plan_id it drives already).
 *  - LCM RAIL_PLANNER_STATE (robot_state_t) → ROS `robots/status` (RobotStatus):
 *    LATE, FAULT and CLEARED always, OK heartbeats at most heartbeat_rate_hz
 *    per robot (0: every one), so that a large fleet's heartbeats do not
 *    queue up in front of the events on the way to the node.
 *  - LCM RAIL_PLANNER_TDOA (tdoa_cycle_t) → ROS `uwb/tdoa` (TdoaCycle).
 * Every message goes through bridge_conversions.hpp; one that does not
 * convert is logged with ROS_WARN (why) and dropped, and the bridge goes on.
 */
class LcmBridge {
 public:
  /**
   * Subscribes and advertises on both sides.
   * @param workshop the track (referenced; must outlive the bridge)
   * @param anchors the anchor table the node and the robots share
   * @param frame_id the anchors' frame, for TdoaCycle headers
   * @param republish_period_s resend the latest reservations this often (0: never)
   * @param heartbeat_rate_hz forward at most this many OK states per robot and second (0: all)
   * @param node the ROS node handle whose namespace the topics are in
   * @param lcm the LCM instance (referenced)
   */
  LcmBridge(const rail_planner::track::WorkshopConfig& workshop, rail_planner::uwb::AnchorTable anchors,
            std::string frame_id, double republish_period_s, double heartbeat_rate_hz, ros::NodeHandle& node,
            lcm::LCM& lcm);

  /// Handles what has arrived on LCM, waiting up to `timeout_ms`, and
  /// republishes when due. ROS callbacks run on the caller's spinner (the
  /// bridge's main runs a ros::AsyncSpinner, so that neither side waits for
  /// the other); the bridge's state is guarded for that.
  /// @return false when LCM failed
  bool spinOnce(int timeout_ms);

  /// @return a copy of the counts so far
  BridgeCounts counts() const;

  void onReservedPaths(const rail_planner::ReservedPaths::ConstPtr& msg);
  void onRobotState(const lcm::ReceiveBuffer* buffer, const std::string& channel, const robot_state_t* msg);
  void onTdoaCycle(const lcm::ReceiveBuffer* buffer, const std::string& channel, const tdoa_cycle_t* msg);

 private:
  void republishIfDue();

  const rail_planner::track::WorkshopConfig* workshop_;
  rail_planner::uwb::AnchorTable anchors_;
  std::string frame_id_;
  double republish_period_s_;
  double heartbeat_rate_hz_;
  lcm::LCM* lcm_;
  ros::Publisher status_pub_;
  ros::Publisher tdoa_pub_;
  ros::Subscriber paths_sub_;
  std::map<rail_planner::common::RobotId, reservation_t> latest_;
  std::map<rail_planner::common::RobotId, std::int64_t> last_heartbeat_utime_;
  ros::WallTime next_republish_;
  BridgeCounts counts_;
  mutable std::mutex mutex_;  ///< latest_, counts_ (ROS callbacks run on a spinner thread)
};

}  // namespace rail_planner_lcm
