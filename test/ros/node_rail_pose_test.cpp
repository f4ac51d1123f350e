// rostest: UWB on the rail. A robot drives its reservation; TDOA cycles
// computed from where its plan has it (anchors of config/anchors_demo.csv,
// tag height 0.5 m) give poses on robots/<id>/pose that the rail localizer
// puts on its route, within 0.1 m of the planned point; the robot is on
// plan, so its reservation stays. Cycles from a robot that has not left its
// start make it late: the node re-plans it (a new plan_id, a later arrival).
#include <gtest/gtest.h>

#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <rail_planner/TdoaCycle.h>

#include "node_client.hpp"
#include "rail_planner/session/execution_monitor.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"

namespace rail_planner_ros::test {
namespace {

constexpr rp::common::RobotId kRobot = 1;      // drives on plan
constexpr rp::common::RobotId kLateRobot = 2;  // stays at home (one node for both tests)
constexpr double kTagHeightM = 0.5;

/// An exact TDOA cycle of a tag at `xy` (pairs: anchor 1 with each other anchor).
rail_planner::TdoaCycle cycleAt(const rp::uwb::AnchorTable& anchors, rp::common::RobotId robot,
                                const rp::common::Point2& xy, ros::Time stamp) {
  rail_planner::TdoaCycle msg;
  msg.robot_id = robot;
  msg.header.stamp = stamp;
  msg.header.frame_id = "map";
  const Eigen::Vector3d tag(xy.x(), xy.y(), kTagHeightM);
  const double d0 = (anchors.positions_m.col(0) - tag).norm();
  for (Eigen::Index k = 1; k < anchors.positions_m.cols(); ++k) {
    msg.anchor_a.push_back(anchors.ids[0]);
    msg.anchor_b.push_back(anchors.ids[static_cast<std::size_t>(k)]);
    msg.range_diff_m.push_back((anchors.positions_m.col(k) - tag).norm() - d0);
    msg.covariance_m2.push_back(0.05 * 0.05);
  }
  return msg;
}

class NodeRailPoseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    anchors_ = rp::uwb::loadAnchorsCsv(std::string(TEST_DATA_DIR) + "/anchors_demo.csv");
    client_.connect();
    poses_sub_ = node_.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
        poseTopic(kRobot), 100,
        [this](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) { poses_.push_back(*msg); });
    tdoa_ = node_.advertise<rail_planner::TdoaCycle>(kTdoaTopic, 100);
    ASSERT_TRUE(spinUntil([&] { return tdoa_.getNumSubscribers() > 0 && poses_sub_.getNumPublishers() > 0; }, 30.0));
  }

  rp::uwb::AnchorTable anchors_;
  NodeClient client_{{kRobot, kLateRobot}};
  ros::NodeHandle node_;
  ros::Subscriber poses_sub_;
  ros::Publisher tdoa_;
  std::vector<geometry_msgs::PoseWithCovarianceStamped> poses_;
};

TEST_F(NodeRailPoseTest, FixesOfARobotOnPlanArePutOnItsRouteAndChangeNothing) {
  const auto reply = client_.addTask(task(1, 339, 1127, kRobot));
  ASSERT_TRUE(reply.ok) << reply.error;
  ASSERT_TRUE(spinUntil([&] { return client_.paths(kRobot).size() == 2; }, 30.0));
  const ReservedPlan plan = client_.plan(kRobot);
  const auto& workshop = demoWorkshop();
  const auto route = rp::session::plannedRoute(workshop.track, rp::timing::WindowModel(workshop.kinematics),
                                               plan.itinerary);
  // Ten cycles a second for 4 s from its departure on, as its plan has it.
  const double epoch = client_.epoch();
  const double start = std::max(plan.itinerary.departure, ros::Time::now().toSec() - epoch);
  spinUntil([&] { return ros::Time::now().toSec() - epoch >= start; }, 10.0);
  std::vector<rp::common::Point2> planned;
  for (int k = 0; k < 40; ++k) {
    const ros::Time stamp = ros::Time::now();
    const double t = stamp.toSec() - epoch;
    planned.push_back(route.pointAt(route.expectedArcLength(t)));
    tdoa_.publish(cycleAt(anchors_, kRobot, planned.back(), stamp));
    spinUntil([] { return false; }, 0.1);
  }
  ASSERT_TRUE(spinUntil([&] { return poses_.size() == planned.size(); }, 10.0)) << poses_.size() << " poses";
  for (std::size_t k = 0; k < poses_.size(); ++k) {
    const auto& p = poses_[k].pose.pose.position;
    EXPECT_NEAR(p.x, planned[k].x(), 0.1) << "pose " << k;
    EXPECT_NEAR(p.y, planned[k].y(), 0.1) << "pose " << k;
    EXPECT_GT(poses_[k].pose.covariance[0], 0.0);
    EXPECT_EQ(poses_[k].pose.covariance[14], 0.0) << "a known height";
  }
  spinUntil([] { return false; }, 0.3);
  EXPECT_EQ(client_.paths(kRobot).size(), 2u) << "on plan: no new reservation";
}

TEST_F(NodeRailPoseTest, FixesOfARobotThatHasNotLeftMakeItLateAndReplanned) {
  const auto reply = client_.addTask(task(2, 579, 152, kLateRobot));
  ASSERT_TRUE(reply.ok) << reply.error;
  const std::size_t plans = client_.paths(kLateRobot).size() + 1;
  ASSERT_TRUE(spinUntil([&] { return client_.paths(kLateRobot).size() == plans; }, 30.0));
  const ReservedPlan plan = client_.plan(kLateRobot);
  const auto home = demoWorkshop().track.station(station(579)).position_m;
  // It stands at home while its plan has it drive off: late by more than the tolerance (2 s) soon.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(15.0);
  while (client_.paths(kLateRobot).size() == plans && ros::WallTime::now() < end) {
    tdoa_.publish(cycleAt(anchors_, kLateRobot, home, ros::Time::now()));
    spinUntil([] { return false; }, 0.1);
  }
  ASSERT_GT(client_.paths(kLateRobot).size(), plans) << "no new plan for the late robot";
  const ReservedPlan replanned = client_.plan(kLateRobot);
  EXPECT_GT(replanned.plan_id, plan.plan_id);
  EXPECT_GT(replanned.itinerary.arrival, plan.itinerary.arrival) << "late: it arrives later";
  EXPECT_EQ(replanned.itinerary.goal(), station(152));
}

}  // namespace
}  // namespace rail_planner_ros::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_rail_pose_test");
  return RUN_ALL_TESTS();
}
