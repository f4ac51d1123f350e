# The package's ROS messages and services. Included by the top-level
# CMakeLists.txt between find_package(catkin) and catkin_package(), as catkin
# requires; paths are relative to the repository root.
add_message_files(DIRECTORY ros/msg FILES
  DeliveryTask.msg
  TdoaCycle.msg
  RobotStatus.msg
  StationVisit.msg
  ReservedPath.msg
  ReservedPaths.msg)
add_service_files(DIRECTORY ros/srv FILES
  AddTask.srv
  ReportFault.srv
  ClearFault.srv)
generate_messages(DEPENDENCIES std_msgs)

# Users of the generated messages need message_runtime (catkin_package's CATKIN_DEPENDS).
set(RAIL_PLANNER_ROS_RUN_DEPENDS message_runtime)
