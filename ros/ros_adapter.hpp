#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <geometry_msgs/Point.h>
#include <rail_planner/AddTask.h>
#include <rail_planner/ClearFault.h>
#include <rail_planner/DeliveryTask.h>
#include <rail_planner/ReportFault.h>
#include <rail_planner/RobotStatus.h>
#include <rail_planner/TdoaCycle.h>
#include <ros/ros.h>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/session/robot_choice.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner/uwb/tdoa_solver.hpp"
#include "rail_planner_adapters/reserved_plan.hpp"

namespace rail_planner_ros {

/// What the adapter needs besides the session.
struct AdapterSettings {
  std::string frame_id = "map";
  double dispatch_period_s = 0.5;
  /// At most one markers array per this period (after a change), s.
  double markers_period_s = 0.5;
  /// The anchors of uwb/tdoa; nullopt: cycles are refused (with a warning).
  std::optional<rail_planner::uwb::AnchorTable> anchors;
  /// How cycles are solved (the robust solver; known height).
  rail_planner::uwb::SolveOptions solve;
};

/**
 * The ROS side of one fleet session (STYLE.md section 5): each callback
 * converts the message (conversions.hpp, session_conversions.hpp), calls the
 * session (or the core's DeliveryDispatcher, which picks the robot of a task
 * that names none), converts what changed and publishes it. Bad input is
 * logged with ROS_WARN, answered where there is a reply, and changes nothing.
 *
 * Publishes each robot's reservation on robots/<id>/reserved_path (latched,
 * when it changes: plan_id + 1), all of them on reserved_paths (latched,
 * after every change and roll), the UWB pose on robots/<id>/pose and the
 * picture on markers (latched; at most every markers_period_s). A timer rolls the horizon every roll period
 * of the session (horizon_s / 2); another starts the loaded legs of robots
 * that reached their pickup. Single-threaded: run it with ros::spin().
 */
class RosAdapter {
 public:
  /**
   * Parks the workshop's fleet at its homes (FleetSession::start at the
   * session's clock), advertises, subscribes, publishes the first plans and
   * starts the timers.
   * @param node the handle the topics and services are relative to
   * @param session the fleet (its epoch: plan time 0 as ROS time)
   * @param settings frame, anchors, solver
   * @throw std::runtime_error when the fleet cannot be started
   */
  RosAdapter(ros::NodeHandle node, rail_planner::session::FleetSession session, AdapterSettings settings);

  RosAdapter(const RosAdapter&) = delete;
  RosAdapter& operator=(const RosAdapter&) = delete;

 private:
  void onTask(const rail_planner::DeliveryTask::ConstPtr& msg);
  void onTdoa(const rail_planner::TdoaCycle::ConstPtr& msg);
  void onStatus(const rail_planner::RobotStatus::ConstPtr& msg);
  bool onAddTask(rail_planner::AddTask::Request& request, rail_planner::AddTask::Response& response);
  bool onReportFault(rail_planner::ReportFault::Request& request, rail_planner::ReportFault::Response& response);
  bool onClearFault(rail_planner::ClearFault::Request& request, rail_planner::ClearFault::Response& response);
  void onRollTimer(const ros::TimerEvent& event);
  void onDispatchTimer(const ros::TimerEvent& event);
  void onMarkersTimer(const ros::WallTimerEvent& event);

  /// A task from the topic or the service: "" when it was planned, else why not.
  std::string addTask(const rail_planner::DeliveryTask& msg, rail_planner::common::RobotId* robot);
  /// A fault or its clearing at `stamp` (zero: now): "" when applied, else why not.
  std::string faultEvent(rail_planner::common::RobotId robot, const ros::Time& stamp, bool fault);
  /// "" for an applied result, else its status and message (and a ROS_WARN of `what`).
  std::string outcome(const rail_planner::session::SessionResult& result, const std::string& what);
  /// Plan time of ROS now.
  rail_planner::common::Time now() const;
  double epoch() const;
  /// Publishes the reservations that changed, all of them and the markers.
  void publishPlans();
  void publishMarkers();

  ros::NodeHandle node_;
  rail_planner::session::FleetSession session_;
  rail_planner::session::DeliveryDispatcher dispatcher_;
  AdapterSettings settings_;

  ros::Subscriber tasks_;
  ros::Subscriber tdoa_;
  ros::Subscriber status_;
  ros::ServiceServer add_task_;
  ros::ServiceServer report_fault_;
  ros::ServiceServer clear_fault_;
  ros::Publisher reserved_paths_;
  ros::Publisher markers_;
  std::map<rail_planner::common::RobotId, ros::Publisher> path_publishers_;
  std::map<rail_planner::common::RobotId, ros::Publisher> pose_publishers_;
  ros::Timer roll_timer_;
  ros::Timer dispatch_timer_;
  ros::WallTimer markers_timer_;
  bool markers_due_ = false;

  /// The last reservation published per robot.
  std::map<rail_planner::common::RobotId, rail_planner_adapters::ReservedPlan> published_;
  /// Where each robot was last seen (its pose), for the markers.
  std::map<rail_planner::common::RobotId, rail_planner::common::Point2> seen_at_;
};

}  // namespace rail_planner_ros
