#pragma once

// What the node's rostests share: a client of the running node (its
// reservations as they arrive, its epoch, its services), the demo workshop,
// and the validator on what came over the wire.
#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <rail_planner/AddTask.h>
#include <rail_planner/ClearFault.h>
#include <rail_planner/ReportFault.h>
#include <rail_planner/ReservedPath.h>
#include <rail_planner/ReservedPaths.h>
#include <ros/ros.h>

#include "conversions.hpp"
#include "node_constants.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner_ros::test {

namespace rp = rail_planner;

/// Spins until `done()` or `seconds` of wall time have passed; returns done().
template <typename Done>
bool spinUntil(Done done, double seconds) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (!done() && ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

/// The demo workshop the node runs by default.
inline const rp::track::WorkshopConfig& demoWorkshop() {
  static const rp::track::WorkshopConfig config =
      rp::track::loadWorkshopConfig(std::string(TEST_DATA_DIR) + "/workshop_demo.yaml");
  return config;
}

inline rp::common::StationIndex station(rp::common::StationId id) { return *demoWorkshop().track.findStation(id); }

/// The plans as far as the node vouches for them (visits entered by valid_until;
/// a held robot's stand cut there, at least 3 s), then the independent validator.
inline rp::validation::ValidationReport validateWire(const std::vector<ReservedPlan>& plans) {
  std::vector<rp::timing::Itinerary> cut;
  for (const ReservedPlan& plan : plans) {
    rp::timing::Itinerary it = plan.itinerary;
    std::size_t keep = 0;
    while (keep < it.visits.size() && it.visits[keep].t_in <= plan.valid_until) ++keep;
    it.visits.resize(keep);
    if (!it.visits.empty() && it.visits.back().t_out == rp::common::kInfiniteTime &&
        plan.status == rp::coordination::RobotStatus::Held) {
      it.visits.back().t_out = std::max(plan.valid_until, it.visits.back().t_in + 3.0);
    }
    cut.push_back(it);
  }
  return rp::validation::validate(demoWorkshop().track, demoWorkshop().kinematics, cut, {});
}

/// The node as a robot or a user sees it.
class NodeClient {
 public:
  explicit NodeClient(std::vector<rp::common::RobotId> robots) : robots_(std::move(robots)) {
    all_ = node_.subscribe<rail_planner::ReservedPaths>(
        kReservedPathsTopic, 10, [this](const rail_planner::ReservedPaths::ConstPtr& msg) { latest_ = *msg; ++all_count_; });
    for (const auto robot : robots_) {
      per_robot_.push_back(node_.subscribe<rail_planner::ReservedPath>(
          reservedPathTopic(robot), 10,
          [this, robot](const rail_planner::ReservedPath::ConstPtr& msg) { paths_[robot].push_back(*msg); }));
    }
  }

  /// Waits for the node: its services, its epoch parameter and its first plans.
  void connect() {
    ASSERT_TRUE(ros::service::waitForService(std::string("/") + kAddTaskService, ros::Duration(30.0)));
    ASSERT_TRUE(spinUntil([&] { return latest_ && paths_.size() == robots_.size(); }, 30.0))
        << "no reservations from the node";
    ASSERT_TRUE(ros::param::get("/rail_planner/plan_epoch_unix_s", epoch_)) << "the node sets its plan epoch";
  }

  double epoch() const { return epoch_; }
  const std::optional<rail_planner::ReservedPaths>& latest() const { return latest_; }
  int allCount() const { return all_count_; }
  /// Every reservation of one robot received so far, in order.
  const std::vector<rail_planner::ReservedPath>& paths(rp::common::RobotId robot) { return paths_[robot]; }
  /// The robot's newest reservation, converted.
  ReservedPlan plan(rp::common::RobotId robot) {
    const auto plan = fromRos(paths_.at(robot).back(), demoWorkshop().track, epoch_);
    EXPECT_TRUE(plan) << plan.error();
    return plan.ok() ? plan.value() : ReservedPlan{};
  }
  /// The newest reserved_paths, converted.
  std::vector<ReservedPlan> all() const {
    const auto plans = fromRos(*latest_, demoWorkshop().track, epoch_);
    EXPECT_TRUE(plans) << plans.error();
    return plans.ok() ? plans.value() : std::vector<ReservedPlan>{};
  }

  rail_planner::AddTask::Response addTask(const rail_planner::DeliveryTask& task) {
    rail_planner::AddTask call;
    call.request.task = task;
    EXPECT_TRUE(ros::service::call(kAddTaskService, call));
    return call.response;
  }
  rail_planner::ReportFault::Response reportFault(rp::common::RobotId robot) {
    rail_planner::ReportFault call;
    call.request.robot_id = robot;
    EXPECT_TRUE(ros::service::call(kReportFaultService, call));
    return call.response;
  }
  rail_planner::ClearFault::Response clearFault(rp::common::RobotId robot) {
    rail_planner::ClearFault call;
    call.request.robot_id = robot;
    EXPECT_TRUE(ros::service::call(kClearFaultService, call));
    return call.response;
  }

 private:
  ros::NodeHandle node_;
  std::vector<rp::common::RobotId> robots_;
  ros::Subscriber all_;
  std::vector<ros::Subscriber> per_robot_;
  std::optional<rail_planner::ReservedPaths> latest_;
  int all_count_ = 0;
  std::map<rp::common::RobotId, std::vector<rail_planner::ReservedPath>> paths_;
  double epoch_ = 0.0;
};

/// A task message.
inline rail_planner::DeliveryTask task(std::uint64_t id, rp::common::StationId from, rp::common::StationId to,
                                       std::optional<rp::common::RobotId> robot = std::nullopt) {
  rail_planner::DeliveryTask msg;
  msg.task_id = id;
  msg.from_station = from;
  msg.to_station = to;
  msg.has_robot = robot.has_value();
  msg.robot_id = robot.value_or(0);
  return msg;
}

}  // namespace rail_planner_ros::test
