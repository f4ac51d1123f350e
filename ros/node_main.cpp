// rosrun rail_planner node _config_file:=FILE: the fleet session of one
// workshop on ROS (STYLE.md section 5: load, build the core, build the
// adapter, spin). Parameters: node_parameters.hpp, docs/ros_lcm.md.
#include <ros/package.h>
#include <ros/ros.h>

#include "node_parameters.hpp"
#include "ros_adapter.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "rail_planner");
  ros::NodeHandle node;
  ros::NodeHandle private_node("~");
  rail_planner_ros::NodeParameters parameters = rail_planner_ros::readParameters(private_node);
  if (parameters.config_file.empty()) {
    parameters.config_file = ros::package::getPath("rail_planner") + "/config/workshop_demo.yaml";
  }
  try {
    auto setup = rail_planner_ros::buildSession(parameters, ros::Time::now().toSec());
    rail_planner_ros::RosAdapter adapter(node, std::move(setup.session), std::move(setup.settings));
    ros::spin();
  } catch (const std::exception& error) {  // common::ConfigError names the file and key
    ROS_FATAL("rail_planner: %s", error.what());
    return 1;
  }
  return 0;
}
