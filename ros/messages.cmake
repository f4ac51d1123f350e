# The package's ROS messages and services. Included by the top-level
# CMakeLists.txt between find_package(catkin) and catkin_package(), as catkin
# requires; paths are relative to the repository root.
set(RAIL_PLANNER_ROS_MESSAGES
  DeliveryTask.msg
  TdoaCycle.msg
  RobotStatus.msg
  StationVisit.msg
  ReservedPath.msg
  ReservedPaths.msg)
set(RAIL_PLANNER_ROS_SERVICES
  AddTask.srv
  ReportFault.srv
  ClearFault.srv)
add_message_files(DIRECTORY ros/msg FILES ${RAIL_PLANNER_ROS_MESSAGES})
add_service_files(DIRECTORY ros/srv FILES ${RAIL_PLANNER_ROS_SERVICES})
generate_messages(DEPENDENCIES std_msgs)

# rosmsg / rossrv read the definitions from <package>/msg or from the devel
# space's share/<package>/msg; ours live in ros/, so the devel space gets copies.
foreach(file ${RAIL_PLANNER_ROS_MESSAGES})
  configure_file(ros/msg/${file} ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/msg/${file} COPYONLY)
endforeach()
foreach(file ${RAIL_PLANNER_ROS_SERVICES})
  configure_file(ros/srv/${file} ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/srv/${file} COPYONLY)
endforeach()

# Users of the generated messages need message_runtime (catkin_package's CATKIN_DEPENDS).
set(RAIL_PLANNER_ROS_RUN_DEPENDS message_runtime)
