// rostest: real UWB measurements (the UTIL slice in ../shared/data/uwb) as
// TdoaCycle messages of a parked robot → the node's robust solve → poses on
// robots/<id>/pose within 0.1 m of the ground truth, with the solver's
// covariance. Skipped, visibly, without ../shared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <rail_planner/TdoaCycle.h>

#include "node_client.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "test_helpers.hpp"

namespace rail_planner_ros::test {
namespace {

constexpr rp::common::RobotId kRobot = 4;  // parked: the rail localizer does not follow it
constexpr double kWindowS = 0.02;           // a cycle: the rows within this of its first (as `locate`)
constexpr double kSigmaM = 0.1;             // per pair

struct Cycle {
  rail_planner::TdoaCycle msg;
  Eigen::Vector2d truth_m;
};

std::vector<Cycle> utilCycles(const std::vector<rp::uwb::TdoaRecord>& records, std::size_t count) {
  std::vector<Cycle> cycles;
  for (std::size_t row = 0; row < records.size() && cycles.size() < count;) {
    Cycle cycle;
    cycle.msg.robot_id = kRobot;
    cycle.msg.header.frame_id = "map";
    Eigen::Vector2d truth = Eigen::Vector2d::Zero();
    const double first_t = records[row].t_s;
    for (; row < records.size() && records[row].t_s - first_t < kWindowS; ++row) {
      cycle.msg.anchor_a.push_back(records[row].id_a);
      cycle.msg.anchor_b.push_back(records[row].id_b);
      cycle.msg.range_diff_m.push_back(records[row].range_diff_m);
      cycle.msg.covariance_m2.push_back(kSigmaM * kSigmaM);
      truth += records[row].truth_m->head<2>();
    }
    cycle.truth_m = truth / static_cast<double>(cycle.msg.range_diff_m.size());
    cycles.push_back(cycle);
  }
  return cycles;
}

TEST(NodePoseTest, RealTdoaCyclesGivePosesNearTheGroundTruthWithACovariance) {
  RAIL_PLANNER_REQUIRE_SHARED(anchors_path, "uwb/util_anchors_const1.csv");
  RAIL_PLANNER_REQUIRE_SHARED(tdoa_path, "uwb/util_const1-trial1-tdoa2_t30-60_tdoa.csv");
  const auto records = rp::uwb::loadTdoaCsv(tdoa_path);
  ASSERT_TRUE(records.front().truth_m);
  const auto cycles = utilCycles(records, 200);  // about 6 s of flight
  ASSERT_EQ(cycles.size(), 200u);

  NodeClient client({kRobot});
  client.connect();
  ros::NodeHandle node;
  std::map<ros::Time, geometry_msgs::PoseWithCovarianceStamped> poses;
  const ros::Subscriber sub = node.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      poseTopic(kRobot), 300,
      [&](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) { poses[msg->header.stamp] = *msg; });
  const ros::Publisher pub = node.advertise<rail_planner::TdoaCycle>(kTdoaTopic, 300);
  ASSERT_TRUE(spinUntil([&] { return pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }, 30.0));

  // Stamped as measured now (the session's clock only goes forward), 100 a second.
  std::map<ros::Time, Eigen::Vector2d> truth;
  for (const Cycle& cycle : cycles) {
    rail_planner::TdoaCycle msg = cycle.msg;
    msg.header.stamp = ros::Time::now();
    truth[msg.header.stamp] = cycle.truth_m;
    pub.publish(msg);
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  spinUntil([&] { return poses.size() >= cycles.size(); }, 10.0);
  ASSERT_GE(poses.size(), cycles.size() * 9 / 10) << "poses missing";

  std::vector<double> errors;
  double squared = 0.0;
  for (const auto& [stamp, pose] : poses) {
    ASSERT_TRUE(truth.count(stamp)) << "a pose with a stamp no cycle had";
    EXPECT_EQ(pose.header.frame_id, "map");
    const auto& c = pose.pose.covariance;
    EXPECT_GT(c[0], 0.0);
    EXPECT_GT(c[7], 0.0);
    EXPECT_GT(c[14], 0.0);  // a 3-D fix: z from the solver too
    EXPECT_NEAR(c[1], c[6], 1e-12);  // symmetric
    EXPECT_LT(c[0], 1.0);   // the solver's, not "not estimated"
    EXPECT_EQ(c[35], kNotEstimatedVariance);
    const Eigen::Vector2d xy(pose.pose.pose.position.x, pose.pose.pose.position.y);
    const double error = (xy - truth.at(stamp)).norm();
    errors.push_back(error);
    squared += error * error;
  }
  std::sort(errors.begin(), errors.end());
  const double rmse = std::sqrt(squared / static_cast<double>(errors.size()));
  const double within = static_cast<double>(std::lower_bound(errors.begin(), errors.end(), 0.1) - errors.begin()) /
                        static_cast<double>(errors.size());
  std::cout << poses.size() << " poses: xy RMSE " << rmse << " m, median " << errors[errors.size() / 2]
            << " m, " << 100.0 * within << "% within 0.1 m\n";
  EXPECT_LT(rmse, 0.1);
  EXPECT_LT(errors[errors.size() / 2], 0.1);
  EXPECT_GE(within, 0.95);
}

TEST(NodePoseTest, ACycleWithAnUnknownAnchorGivesNoPoseAndTheNodeStaysUp) {
  RAIL_PLANNER_REQUIRE_SHARED(anchors_path, "uwb/util_anchors_const1.csv");
  NodeClient client({kRobot});
  client.connect();
  ros::NodeHandle node;
  int poses = 0;
  const ros::Subscriber sub = node.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      poseTopic(kRobot), 10, [&](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr&) { ++poses; });
  const ros::Publisher pub = node.advertise<rail_planner::TdoaCycle>(kTdoaTopic, 10);
  ASSERT_TRUE(spinUntil([&] { return pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; }, 30.0));
  rail_planner::TdoaCycle msg;
  msg.robot_id = kRobot;
  msg.header.stamp = ros::Time::now();
  msg.anchor_a = {0, 1, 2};
  msg.anchor_b = {1, 2, 99};
  msg.range_diff_m = {0.1, 0.2, 0.3};
  msg.covariance_m2 = {0.01, 0.01, 0.01};
  pub.publish(msg);
  spinUntil([&] { return poses > 0; }, 2.0);
  EXPECT_EQ(poses, 0);
  EXPECT_TRUE(ros::service::exists(std::string("/") + kAddTaskService, false)) << "the node went down";
}

}  // namespace
}  // namespace rail_planner_ros::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_pose_test");
  return RUN_ALL_TESTS();
}
