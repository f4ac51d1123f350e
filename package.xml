<?xml version="1.0"?>
<package format="3">
  <name>rail_planner</name>
  <version>0.1.0</version>
  <description>
    Planning and positioning core for fleets of rail-mounted logistics robots:
    time-windowed Dijkstra, conflict coordination, task assignment, a plan
    validator and UWB TDOA localisation, with a ROS 1 node and LCM robot
    messages.
  </description>
  <maintainer email="rail-planner@example.com">rail_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>cmake</buildtool_depend>

  <depend>eigen</depend>
  <depend>boost</depend>
  <depend>yaml-cpp</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend>

  <depend condition="$ROS_VERSION == 1">roscpp</depend>
  <depend condition="$ROS_VERSION == 1">roslib</depend>
  <depend condition="$ROS_VERSION == 1">std_msgs</depend>
  <depend condition="$ROS_VERSION == 1">geometry_msgs</depend>
  <depend condition="$ROS_VERSION == 1">visualization_msgs</depend>
  <build_depend condition="$ROS_VERSION == 1">message_generation</build_depend>
  <exec_depend condition="$ROS_VERSION == 1">message_runtime</exec_depend>
  <depend>lcm</depend>

  <test_depend>gtest</test_depend>
  <test_depend condition="$ROS_VERSION == 1">rostest</test_depend>
  <test_depend condition="$ROS_VERSION == 1">rospy</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
