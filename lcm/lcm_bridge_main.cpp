// rail_planner_lcm_bridge: the node's ROS topics <-> the robots' LCM channels.
//   rosrun rail_planner rail_planner_lcm_bridge _config_file:=WORKSHOP.yaml [_lcm_url:=URL]
//       [_anchors_file:=CSV] [_frame_id:=map] [_republish_period_s:=1.0] [_heartbeat_rate_hz:=0]
// Stops cleanly on SIGTERM or SIGINT.
#include <atomic>
#include <cmath>
#include <csignal>
#include <exception>
#include <string>

#include <lcm/lcm-cpp.hpp>
#include <ros/ros.h>

#include "lcm_bridge.hpp"
#include "lcm_channels.hpp"
#include "rail_planner/sim/uwb_tag.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int /*signal*/) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "rail_planner_lcm_bridge", ros::init_options::NoSigintHandler);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  ros::NodeHandle node;
  ros::NodeHandle params("~");
  const auto config_file = params.param<std::string>("config_file", "");
  const auto url = params.param<std::string>("lcm_url", rail_planner_lcm::kDefaultUrl);
  const auto anchors_file = params.param<std::string>("anchors_file", "");
  const auto frame_id = params.param<std::string>("frame_id", "map");
  const auto republish_period_s = params.param<double>("republish_period_s", 1.0);
  const auto heartbeat_rate_hz = params.param<double>("heartbeat_rate_hz", 0.0);
  if (!(std::isfinite(republish_period_s) && republish_period_s >= 0.0) ||
      !(std::isfinite(heartbeat_rate_hz) && heartbeat_rate_hz >= 0.0)) {
    ROS_FATAL("rail_planner_lcm_bridge: ~republish_period_s and ~heartbeat_rate_hz must be finite and >= 0");
    return 1;
  }
  if (config_file.empty()) {
    ROS_FATAL("rail_planner_lcm_bridge: ~config_file (the workshop YAML) is required");
    return 1;
  }
  try {
    const auto workshop = rail_planner::track::loadWorkshopConfig(config_file);
    auto anchors = anchors_file.empty() ? rail_planner::sim::anchorsAroundTrack(workshop.track)
                                        : rail_planner::uwb::loadAnchorsCsv(anchors_file);
    lcm::LCM lcm(url);
    if (!lcm.good()) {
      ROS_FATAL_STREAM("rail_planner_lcm_bridge: LCM cannot start on " << url);
      return 1;
    }
    rail_planner_lcm::LcmBridge bridge(workshop, std::move(anchors), frame_id, republish_period_s, heartbeat_rate_hz, node, lcm);
    ROS_INFO_STREAM("rail_planner_lcm_bridge: " << workshop.name << " on " << url);
    ros::AsyncSpinner spinner(1);  // ROS callbacks on their own thread: neither side polls the other
    spinner.start();
    while (!g_stop && ros::ok()) {
      if (!bridge.spinOnce(100)) {
        if (g_stop) break;  // the signal interrupted LCM's wait
        ROS_FATAL("rail_planner_lcm_bridge: LCM failed");
        return 1;
      }
    }
    spinner.stop();
    const auto c = bridge.counts();
    ROS_INFO_STREAM("rail_planner_lcm_bridge: stopped; sent " << c.reservations_sent << " reservations, "
                                                              << c.states_sent << " states ("
                                                              << c.heartbeats_skipped << " heartbeats skipped), "
                                                              << c.cycles_sent
                                                              << " cycles; dropped " << c.reservations_dropped << ", "
                                                              << c.states_dropped << ", " << c.cycles_dropped);
    ros::shutdown();
    return 0;
  } catch (const std::exception& error) {
    ROS_FATAL_STREAM("rail_planner_lcm_bridge: " << error.what());
    return 1;
  }
}
