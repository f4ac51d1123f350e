// rostest: every kind of malformed input to the node (tasks, the services,
// robots/status, uwb/tdoa) → a ROS_WARN naming the problem (read from
// /rosout), an error reply where there is a reply, no robot's reservation
// changed, and the node still serving: a good task afterwards changes only
// its own robot's plan.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <rail_planner/RobotStatus.h>
#include <rail_planner/TdoaCycle.h>
#include <rosgraph_msgs/Log.h>

#include "node_client.hpp"

namespace rail_planner_ros::test {
namespace {

const std::vector<rp::common::RobotId> kFleet{1, 2, 3, 4, 5, 6};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The node's warnings, as /rosout carries them.
class Warnings {
 public:
  Warnings() {
    sub_ = node_.subscribe<rosgraph_msgs::Log>("/rosout", 100, [this](const rosgraph_msgs::Log::ConstPtr& msg) {
      if (msg->name == "/rail_planner" && msg->level == rosgraph_msgs::Log::WARN) seen_.push_back(msg->msg);
    });
  }
  /// Waits for a warning containing `text` (after the ones already taken).
  bool expect(const std::string& text) {
    bool hit = false;  // spinUntil asks once more at the end: take the warning once
    const bool found = spinUntil(
        [&] {
          if (hit) return true;
          for (std::size_t i = taken_; i < seen_.size(); ++i) {
            if (seen_[i].find(text) != std::string::npos) {
              taken_ = i + 1;
              hit = true;
              return true;
            }
          }
          return false;
        },
        10.0);
    if (!found) {
      std::string all;
      for (std::size_t i = taken_; i < seen_.size(); ++i) all += "\n  " + seen_[i];
      ADD_FAILURE() << "no warning containing \"" << text << "\"; since the last one taken:" << all;
    }
    return found;
  }
  /// Every warning seen, for the log.
  const std::vector<std::string>& all() const { return seen_; }

 private:
  ros::NodeHandle node_;
  ros::Subscriber sub_;
  std::vector<std::string> seen_;
  std::size_t taken_ = 0;
};

rail_planner::RobotStatus status(rp::common::RobotId robot, std::uint8_t code) {
  rail_planner::RobotStatus msg;
  msg.robot_id = robot;
  msg.status = code;
  msg.location = rail_planner::RobotStatus::AT_STATION;
  msg.station = 339;
  msg.stamp = ros::Time::now();
  return msg;
}

rail_planner::TdoaCycle cycle(rp::common::RobotId robot) {
  rail_planner::TdoaCycle msg;
  msg.robot_id = robot;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = "map";
  msg.anchor_a = {1, 1, 1};
  msg.anchor_b = {2, 3, 4};
  msg.range_diff_m = {10.0, -20.0, 5.0};
  msg.covariance_m2 = {0.01, 0.01, 0.01};
  return msg;
}

TEST(NodeBadInputTest, EveryMalformedInputIsWarnedAboutAndChangesNothing) {
  Warnings warnings;
  NodeClient client(kFleet);
  client.connect();
  const double epoch = client.epoch();
  // A fleet in motion (robots 1 and 2 tasked from their homes) and robot 6 broken down.
  ASSERT_TRUE(client.addTask(task(1, 339, 1127, 1)).ok);
  ASSERT_TRUE(client.addTask(task(2, 579, 152, 2)).ok);
  const auto fault = client.reportFault(6);
  ASSERT_TRUE(fault.ok) << fault.error;
  // (Each event may publish a robot more than once over the three: a robot
  // whose pass order changes when another is planned gets its plan again.)
  ASSERT_TRUE(spinUntil(
      [&] {
        const auto& one = client.paths(1);
        const auto& two = client.paths(2);
        const auto& six = client.paths(6);
        return !one.empty() && one.back().visits.back().station == 1127 && !two.empty() &&
               two.back().visits.back().station == 152 && !six.empty() &&
               six.back().status == rail_planner::ReservedPath::FAULTED;
      },
      30.0));
  spinUntil([] { return false; }, 0.5);
  std::map<rp::common::RobotId, std::size_t> counts;
  for (const auto robot : kFleet) counts[robot] = client.paths(robot).size();
  const auto before = client.all();

  ros::NodeHandle node;
  const ros::Publisher tasks = node.advertise<rail_planner::DeliveryTask>(kTasksTopic, 50);
  const ros::Publisher reports = node.advertise<rail_planner::RobotStatus>(kRobotStatusTopic, 50);
  const ros::Publisher tdoa = node.advertise<rail_planner::TdoaCycle>(kTdoaTopic, 50);
  ASSERT_TRUE(spinUntil([&] { return tasks.getNumSubscribers() > 0 && reports.getNumSubscribers() > 0 &&
                                     tdoa.getNumSubscribers() > 0; }, 30.0));

  // ------------------------------------------------------------ tasks --
  struct BadTask {
    rail_planner::DeliveryTask msg;
    std::string why;
  };
  std::vector<BadTask> bad_tasks;
  bad_tasks.push_back({task(11, 77, 1127), "from_station 77 is not a station"});
  bad_tasks.push_back({task(12, 339, 339, 1), "both 339"});
  bad_tasks.push_back({task(13, 675, 1127, 99), "robot 99 is not in the fleet"});
  bad_tasks.push_back({task(14, 915, 1127, 6), "robot 6 is faulted"});
  bad_tasks.push_back({task(15, 339, 1127, 1), "robot 1 is still underway"});
  {
    auto msg = task(16, 675, 1127);
    msg.robot_id = 5;  // has_robot forgotten
    bad_tasks.push_back({msg, "robot_id 5 is set but has_robot is false"});
    msg = task(17, 675, 1127, 5);
    msg.release_time = ros::Time(1.0);  // before the plan epoch
    bad_tasks.push_back({msg, "release_time is"});
    msg = task(18, 675, 1127, 5);
    msg.priority = -2;
    bad_tasks.push_back({msg, "priority -2"});
  }
  for (const auto& bad : bad_tasks) {
    SCOPED_TRACE("task " + std::to_string(bad.msg.task_id));
    tasks.publish(bad.msg);
    EXPECT_TRUE(warnings.expect(bad.why));
    auto reply = client.addTask(bad.msg);  // the service answers the same
    EXPECT_FALSE(reply.ok);
    EXPECT_NE(reply.error.find(bad.why), std::string::npos) << reply.error;
    EXPECT_TRUE(warnings.expect(bad.why));
  }

  // ---------------------------------------------------------- services --
  auto faulted = client.reportFault(99);
  EXPECT_FALSE(faulted.ok);
  EXPECT_NE(faulted.error.find("99"), std::string::npos) << faulted.error;
  EXPECT_TRUE(warnings.expect("report_fault of robot 99"));
  faulted = client.reportFault(6);  // already broken down
  EXPECT_FALSE(faulted.ok);
  EXPECT_TRUE(warnings.expect("report_fault of robot 6"));
  const auto cleared = client.clearFault(3);  // not faulted
  EXPECT_FALSE(cleared.ok);
  EXPECT_FALSE(cleared.error.empty());
  EXPECT_TRUE(warnings.expect("clear_fault of robot 3"));

  // ----------------------------------------------------- robots/status --
  std::vector<std::pair<rail_planner::RobotStatus, std::string>> bad_reports;
  bad_reports.push_back({status(99, rail_planner::RobotStatus::OK), "unknown robot 99"});
  auto msg = status(4, rail_planner::RobotStatus::OK);
  msg.station = 77;
  bad_reports.push_back({msg, "station 77 is not a station"});
  msg = status(4, rail_planner::RobotStatus::OK);
  msg.location = rail_planner::RobotStatus::ON_SEGMENT;
  msg.segment_from = 339;
  msg.segment_to = 387;
  msg.offset_m = kNaN;
  bad_reports.push_back({msg, "offset_m nan"});
  msg.segment_to = 1127;  // not joined
  msg.offset_m = 1.0;
  bad_reports.push_back({msg, "no segment joins stations 339 and 1127"});
  msg = status(4, 9);
  bad_reports.push_back({msg, "status 9 is not a status code"});
  msg = status(4, rail_planner::RobotStatus::OK);
  msg.speed_mps = -1.0;
  bad_reports.push_back({msg, "speed_mps -1"});
  msg = status(4, rail_planner::RobotStatus::OK);
  msg.stamp = ros::Time(5.0);  // before the plan epoch
  bad_reports.push_back({msg, "robot 4: stamp is"});
  msg = status(4, rail_planner::RobotStatus::FAULT);
  msg.stamp = ros::Time(epoch + 0.25);  // older than the last event
  bad_reports.push_back({msg, "out_of_order"});
  msg = status(5, rail_planner::RobotStatus::LATE);
  msg.location = rail_planner::RobotStatus::LOCATION_UNKNOWN;
  bad_reports.push_back({msg, "a late report needs a position"});
  msg = status(4, rail_planner::RobotStatus::CLEARED);  // not faulted
  bad_reports.push_back({msg, "cleared of robot 4"});
  for (const auto& [report, why] : bad_reports) {
    SCOPED_TRACE("robots/status: " + why);
    reports.publish(report);
    EXPECT_TRUE(warnings.expect(why));
  }

  // ---------------------------------------------------------- uwb/tdoa --
  std::vector<std::pair<rail_planner::TdoaCycle, std::string>> bad_cycles;
  auto c = cycle(1);
  c.anchor_b[1] = 42;
  bad_cycles.push_back({c, "anchor 42"});
  c = cycle(1);
  c.range_diff_m[0] = kNaN;
  bad_cycles.push_back({c, "range_diff_m[0] is not finite"});
  c = cycle(1);
  c.anchor_a.pop_back();
  bad_cycles.push_back({c, "have 2, 3 and 3 entries"});
  c = cycle(1);
  c.covariance_m2[2] = -0.01;
  bad_cycles.push_back({c, "covariance_m2[2]"});
  c = cycle(1);
  c.anchor_b[0] = 1;
  bad_cycles.push_back({c, "pairs anchor 1 with itself"});
  bad_cycles.push_back({cycle(99), "robot 99 is not in the fleet"});
  c = cycle(1);
  c.header.stamp = ros::Time(3.0);
  bad_cycles.push_back({c, "robot 1: stamp is"});
  for (const auto& [bad, why] : bad_cycles) {
    SCOPED_TRACE("uwb/tdoa: " + why);
    tdoa.publish(bad);
    EXPECT_TRUE(warnings.expect(why));
  }

  // Nothing changed for anyone.
  spinUntil([] { return false; }, 0.5);
  for (const auto robot : kFleet) EXPECT_EQ(client.paths(robot).size(), counts[robot]) << "robot " << robot;
  const auto after = client.all();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t r = 0; r < after.size(); ++r) {
    EXPECT_EQ(after[r].plan_id, before[r].plan_id) << "robot " << after[r].itinerary.robot;
    ASSERT_EQ(after[r].itinerary.visits.size(), before[r].itinerary.visits.size());
    for (std::size_t v = 0; v < after[r].itinerary.visits.size(); ++v) {
      EXPECT_EQ(after[r].itinerary.visits[v].t_in, before[r].itinerary.visits[v].t_in);
      EXPECT_EQ(after[r].itinerary.visits[v].t_out, before[r].itinerary.visits[v].t_out);
    }
  }

  // Still serving: a good task changes its robot's plan (and maybe those it meets), robot 6's not.
  const auto good = client.addTask(task(20, 675, 1139));
  ASSERT_TRUE(good.ok) << good.error;
  EXPECT_EQ(good.robot_id, 5);
  ASSERT_TRUE(spinUntil([&] { return client.paths(5).size() == counts[5] + 1; }, 10.0));
  EXPECT_EQ(client.paths(6).size(), counts[6]);
  EXPECT_TRUE(validateWire(client.all()).ok());
  for (const auto& text : warnings.all()) std::cout << "warning: " << text << "\n";
}

}  // namespace
}  // namespace rail_planner_ros::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_bad_input_test");
  return RUN_ALL_TESTS();
}
