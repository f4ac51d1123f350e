#include "ros_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include <rail_planner/ReservedPath.h>
#include <rail_planner/ReservedPaths.h>
#include <visualization_msgs/MarkerArray.h>

#include "conversions.hpp"
#include "markers.hpp"
#include "node_constants.hpp"
#include "session_conversions.hpp"
#include "time_conversions.hpp"

namespace rail_planner_ros {

namespace rp = rail_planner;
using rp::common::RobotId;
using rp::common::Time;
using rp::session::SessionResult;

namespace {
/// Queue depth of the subscriptions: bursts of a fleet's reports.
constexpr std::uint32_t kQueue = 100;
}  // namespace

RosAdapter::RosAdapter(ros::NodeHandle node, rp::session::FleetSession session, AdapterSettings settings)
    : node_(std::move(node)), session_(std::move(session)), settings_(std::move(settings)) {
  const auto fleet = parkedAtHome(session_.config(), 0.0);
  if (!fleet) throw std::runtime_error(fleet.error());
  const auto started = session_.start(*fleet);
  if (!started) throw std::runtime_error("the fleet cannot be parked at its homes: " + started.message);

  reserved_paths_ = node_.advertise<rail_planner::ReservedPaths>(kReservedPathsTopic, 1, true);
  markers_ = node_.advertise<visualization_msgs::MarkerArray>(kMarkersTopic, 1, true);
  for (const RobotId robot : session_.coordinator().robots()) {
    path_publishers_[robot] = node_.advertise<rail_planner::ReservedPath>(reservedPathTopic(robot), 1, true);
    pose_publishers_[robot] = node_.advertise<geometry_msgs::PoseWithCovarianceStamped>(poseTopic(robot), 10);
  }
  // Plan time 0 as ROS time, for tools that read plan times (and the tests).
  ros::NodeHandle("~").setParam("plan_epoch_unix_s", epoch());
  publishPlans();

  tasks_ = node_.subscribe(kTasksTopic, kQueue, &RosAdapter::onTask, this);
  tdoa_ = node_.subscribe(kTdoaTopic, kQueue, &RosAdapter::onTdoa, this);
  status_ = node_.subscribe(kRobotStatusTopic, kQueue, &RosAdapter::onStatus, this);
  add_task_ = node_.advertiseService(kAddTaskService, &RosAdapter::onAddTask, this);
  report_fault_ = node_.advertiseService(kReportFaultService, &RosAdapter::onReportFault, this);
  clear_fault_ = node_.advertiseService(kClearFaultService, &RosAdapter::onClearFault, this);

  const double roll_period = session_.options().rollPeriod();
  if (std::isfinite(roll_period)) {
    roll_timer_ = node_.createTimer(ros::Duration(roll_period), &RosAdapter::onRollTimer, this);
  }
  dispatch_timer_ = node_.createTimer(ros::Duration(settings_.dispatch_period_s), &RosAdapter::onDispatchTimer, this);
  markers_timer_ =
      node_.createWallTimer(ros::WallDuration(settings_.markers_period_s), &RosAdapter::onMarkersTimer, this);
  publishMarkers();
  ROS_INFO("rail_planner: %zu robots on %s (%zu stations), horizon %.1f s, frame %s, %s", fleet->size(),
           session_.config().name.c_str(), session_.map().stationCount(), session_.options().horizon_s,
           settings_.frame_id.c_str(), settings_.anchors ? "UWB anchors loaded" : "no UWB anchors");
}

double RosAdapter::epoch() const { return session_.epoch().originUnixSeconds(); }

Time RosAdapter::now() const { return std::max(toPlanTime(ros::Time::now(), epoch()), session_.now()); }

std::string RosAdapter::outcome(const SessionResult& result, const std::string& what) {
  if (result.applied()) return "";
  std::string why = what + ": " + rp::session::toString(result.status) + ": " + result.message;
  if (result.status == rp::session::SessionStatus::OutOfOrder) {
    // Reports stamped just before an event the node took at ROS now: expected now and then.
    ROS_WARN_THROTTLE(1.0, "%s", why.c_str());
  } else {
    ROS_WARN("%s", why.c_str());
  }
  return why;
}

// ------------------------------------------------------------------ tasks --

std::string RosAdapter::addTask(const rail_planner::DeliveryTask& msg, RobotId* robot) {
  const Time t = now();
  const auto order = fromRos(msg, session_.config(), epoch(), t);
  if (!order) {
    ROS_WARN("tasks: %s", order.error().c_str());
    return order.error();
  }
  const auto dispatched = dispatcher_.dispatch(session_, toDelivery(*order), t);
  const std::string why = outcome(dispatched.session, "tasks");
  if (!why.empty()) return why;
  if (robot && dispatched.robot) *robot = *dispatched.robot;
  publishPlans();
  return "";
}

void RosAdapter::onTask(const rail_planner::DeliveryTask::ConstPtr& msg) { addTask(*msg, nullptr); }

bool RosAdapter::onAddTask(rail_planner::AddTask::Request& request, rail_planner::AddTask::Response& response) {
  response.error = addTask(request.task, &response.robot_id);
  response.ok = response.error.empty();
  return true;
}

// ----------------------------------------------------------------- faults --

std::string RosAdapter::faultEvent(RobotId robot, const ros::Time& stamp, bool fault) {
  const char* what = fault ? "report_fault" : "clear_fault";
  const Time t = stamp.isZero() ? now() : toPlanTime(stamp, epoch());
  const SessionResult result = fault ? session_.robotFault(robot, t) : session_.faultCleared(robot, t);
  const std::string why = outcome(result, std::string(what) + " of robot " + std::to_string(robot));
  if (why.empty()) publishPlans();
  return why;
}

bool RosAdapter::onReportFault(rail_planner::ReportFault::Request& request,
                               rail_planner::ReportFault::Response& response) {
  response.error = faultEvent(request.robot_id, request.stamp, true);
  response.ok = response.error.empty();
  return true;
}

bool RosAdapter::onClearFault(rail_planner::ClearFault::Request& request,
                              rail_planner::ClearFault::Response& response) {
  response.error = faultEvent(request.robot_id, request.stamp, false);
  response.ok = response.error.empty();
  return true;
}

// ----------------------------------------------------------------- status --

void RosAdapter::onStatus(const rail_planner::RobotStatus::ConstPtr& msg) {
  const auto report = fromRos(*msg, session_.map(), epoch());
  if (!report) {
    ROS_WARN("robots/status: %s", report.error().c_str());
    return;
  }
  using rail_planner_adapters::RobotCondition;
  using Kind = rail_planner_adapters::RailPosition::Kind;
  const std::string what = std::string("robots/status: ") + rail_planner_adapters::toString(report->condition) +
                           " of robot " + std::to_string(report->robot);
  const auto& where = report->position;
  SessionResult result;
  switch (report->condition) {
    case RobotCondition::Fault: {
      // Where it says it stands, when it says so (else where its plan has it).
      std::optional<rp::session::RailPosition> at;
      if (where.kind != Kind::Unknown) {
        const auto position = toSessionPosition(where, session_.map());
        if (!position) {
          ROS_WARN("%s: %s", what.c_str(), position.error().c_str());
          return;
        }
        at = *position;
      }
      result = session_.robotFault(report->robot, report->time, at);
      break;
    }
    case RobotCondition::Cleared:
      result = session_.faultCleared(report->robot, report->time);
      break;
    case RobotCondition::Late:
      if (report->delay_s > 0.0 && where.kind != Kind::Unknown) {
        // The station it is in, or the one it is driving into.
        const auto station = where.kind == Kind::AtStation ? where.station : where.to;
        result = session_.robotLate(report->robot, station, report->delay_s, report->time);
        break;
      }
      [[fallthrough]];  // no delay stated: the monitor works it out from the position
    case RobotCondition::Ok: {
      if (where.kind == Kind::Unknown) {
        if (report->condition == RobotCondition::Late) {
          ROS_WARN("%s: a late report needs a position (AT_STATION or ON_SEGMENT)", what.c_str());
        }
        return;  // a heartbeat
      }
      const auto position = toSessionPosition(where, session_.map());
      if (!position) {
        ROS_WARN("%s: %s", what.c_str(), position.error().c_str());
        return;
      }
      result = session_.reportPosition(report->robot, *position, report->time);
      if (result.applied()) {
        if (const auto point = rail_planner_adapters::pointOf(where, session_.map())) seen_at_[report->robot] = *point;
      }
      break;
    }
  }
  if (!outcome(result, what).empty()) return;
  if (result.coordinated) publishPlans();
}

// ------------------------------------------------------------------- UWB --

void RosAdapter::onTdoa(const rail_planner::TdoaCycle::ConstPtr& msg) {
  if (!settings_.anchors) {
    ROS_WARN_THROTTLE(10.0, "uwb/tdoa: no anchors configured (~anchors_file): cycle of robot %ld dropped",
                      static_cast<long>(msg->robot_id));
    return;
  }
  const auto cycle = fromRos(*msg, *settings_.anchors, epoch());
  if (!cycle) {
    ROS_WARN("uwb/tdoa: %s", cycle.error().c_str());
    return;
  }
  const auto publisher = pose_publishers_.find(cycle->robot);
  if (publisher == pose_publishers_.end()) {
    ROS_WARN("uwb/tdoa: robot %ld is not in the fleet", static_cast<long>(cycle->robot));
    return;
  }
  const auto fix = rp::uwb::solveTdoa(settings_.anchors->positions_m, cycle->measurement, settings_.solve);
  if (!fix) {
    ROS_WARN("uwb/tdoa: robot %ld at %.3f s: no fix (%s) %s", static_cast<long>(cycle->robot), cycle->time,
             rp::uwb::toString(fix.status), fix.detail.c_str());
    return;
  }
  const Eigen::Matrix2d covariance = fix.covariance.topLeftCorner<2, 2>();
  const SessionResult result = session_.reportFix(cycle->robot, cycle->time, fix.position_m.head<2>(), covariance);
  if (!outcome(result, "uwb/tdoa of robot " + std::to_string(cycle->robot)).empty()) return;
  using rp::localization::FixOutcome;
  std::optional<Expected<geometry_msgs::PoseWithCovarianceStamped>> pose;
  if (!result.fix) {  // not followed on the rail: the fix as it is
    pose = poseOfFix(fix, cycle->time, epoch(), settings_.frame_id);
  } else if (result.fix->outcome != FixOutcome::RejectedOutlier && result.fix->outcome != FixOutcome::RejectedOffTrack) {
    pose = toRos(fix, result.fix->estimate, epoch(), settings_.frame_id);
  } else {
    ROS_DEBUG("uwb/tdoa: robot %ld: the rail localizer rejected the fix (%s)", static_cast<long>(cycle->robot),
              rp::localization::toString(result.fix->outcome));
  }
  if (pose && !*pose) ROS_WARN("uwb/tdoa: robot %ld: %s", static_cast<long>(cycle->robot), pose->error().c_str());
  if (pose && *pose) {
    publisher->second.publish(pose->value());
    seen_at_[cycle->robot] = {pose->value().pose.pose.position.x, pose->value().pose.pose.position.y};
  }
  if (result.coordinated) publishPlans();
}

// ----------------------------------------------------------------- timers --

void RosAdapter::onRollTimer(const ros::TimerEvent&) {
  const SessionResult result = session_.tick(now());
  if (!outcome(result, "horizon roll").empty()) return;
  if (result.coordinated) publishPlans();
}

void RosAdapter::onDispatchTimer(const ros::TimerEvent&) {
  bool changed = false;
  for (const auto& started : dispatcher_.advance(session_, now())) {
    changed = outcome(started.session, "task " + std::to_string(started.task)).empty() || changed;
  }
  if (changed) publishPlans();
}

// ------------------------------------------------------------- publishing --

void RosAdapter::publishPlans() {
  const ros::Time stamp = ros::Time::now();
  std::vector<ReservedPlan> all;
  for (const RobotId robot : session_.coordinator().robots()) {
    const auto last = published_.find(robot);
    all.push_back(reservedPlan(session_, robot, last == published_.end() ? 0 : last->second.plan_id));
  }
  // The pass order (issue 15): part of each plan, so a robot whose order
  // changed gets its plan again with a new plan_id.
  rail_planner_adapters::setPassOrder(all);
  for (ReservedPlan& plan : all) {
    const RobotId robot = plan.itinerary.robot;
    auto last = published_.find(robot);
    const bool changed = last == published_.end() || !samePlan(plan, last->second);
    if (changed) {
      if (last != published_.end()) ++plan.plan_id;
      const auto msg = toRos(plan, session_.map(), epoch(), stamp, settings_.frame_id);
      if (!msg) {
        ROS_ERROR("robot %ld: its plan cannot be sent: %s", static_cast<long>(robot), msg.error().c_str());
      } else {
        auto publisher = path_publishers_.find(robot);
        if (publisher == path_publishers_.end()) {
          publisher = path_publishers_
                          .emplace(robot, node_.advertise<rail_planner::ReservedPath>(reservedPathTopic(robot), 1, true))
                          .first;
        }
        publisher->second.publish(*msg);
      }
      published_[robot] = plan;
    }
  }
  const auto msg = toRos(all, session_.map(), epoch(), stamp, settings_.frame_id);
  if (msg) {
    reserved_paths_.publish(*msg);
  } else {
    ROS_ERROR("reserved_paths cannot be sent: %s", msg.error().c_str());
  }
  markers_due_ = true;  // drawn by the markers timer: the whole track is too much for every event
}

void RosAdapter::onMarkersTimer(const ros::WallTimerEvent&) {
  if (!markers_due_) return;
  markers_due_ = false;
  publishMarkers();
}

void RosAdapter::publishMarkers() {
  const Time t = now();
  std::vector<RobotMarker> robots;
  std::vector<rp::timing::Itinerary> paths;
  for (const RobotId robot : session_.coordinator().robots()) {
    paths.push_back(session_.coordinator().itinerary(robot));
    const auto seen = seen_at_.find(robot);
    if (seen != seen_at_.end()) {
      robots.push_back({robot, seen->second});
    } else if (const auto route = session_.plannedRoute(robot)) {
      robots.push_back({robot, route->pointAt(route->expectedArcLength(t))});
    }
  }
  const auto msg = buildMarkers(session_.map(), paths, robots, session_.coordinator().closures(), settings_.frame_id,
                                ros::Time::now());
  if (msg) {
    markers_.publish(*msg);
  } else {
    ROS_ERROR("markers cannot be drawn: %s", msg.error().c_str());
  }
}

}  // namespace rail_planner_ros
