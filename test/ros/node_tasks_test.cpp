// rostest: the node on a real master. Tasks in (the service and the topic),
// a reserved path per robot out; the validator finds what came over the
// wire conflict-free; a task that names no robot goes to the nearest idle one;
// a robot away from the pickup drives there, then the loaded leg.
// The node is started by launch/rail_planner.launch.
#include <gtest/gtest.h>

#include "node_client.hpp"

namespace rail_planner_ros::test {
namespace {

const std::vector<rp::common::RobotId> kFleet{1, 2, 3, 4, 5, 6};

TEST(NodeTasksTest, TasksInAReservedPathPerRobotOutConflictFree) {
  NodeClient client(kFleet);
  client.connect();
  // launch/rail_planner.launch loaded the parameters.
  std::string frame;
  double horizon = 0.0;
  EXPECT_TRUE(ros::param::get("/rail_planner/frame_id", frame));
  EXPECT_EQ(frame, "map");
  EXPECT_TRUE(ros::param::get("/rail_planner/horizon_s", horizon));
  EXPECT_EQ(horizon, 60.0);
  for (const auto robot : kFleet) {  // parked at home: plan 0, one open-ended visit
    ASSERT_EQ(client.paths(robot).size(), 1u);
    EXPECT_EQ(client.paths(robot)[0].plan_id, 0u);
    ASSERT_EQ(client.paths(robot)[0].visits.size(), 1u);
    EXPECT_TRUE(client.paths(robot)[0].visits[0].open_ended);
  }

  // Robot 1 is parked at M1 = 339: it drives the loaded leg at once.
  auto reply = client.addTask(task(1, 339, 1127, 1));
  ASSERT_TRUE(reply.ok) << reply.error;
  EXPECT_EQ(reply.robot_id, 1);
  // No robot named, pickup at M2 = 579 where robot 2 is parked: robot 2.
  reply = client.addTask(task(2, 579, 152));
  ASSERT_TRUE(reply.ok) << reply.error;
  EXPECT_EQ(reply.robot_id, 2);
  // Named robot 6 (at 915) to a pickup elsewhere: it first drives to the pickup.
  reply = client.addTask(task(3, 863, 660, 6));
  ASSERT_TRUE(reply.ok) << reply.error;
  EXPECT_EQ(reply.robot_id, 6);
  // And one on the topic, no robot named, pickup at M3 = 819: robot 3, parked there.
  ros::NodeHandle node;
  const ros::Publisher tasks = node.advertise<rail_planner::DeliveryTask>(kTasksTopic, 10);
  ASSERT_TRUE(spinUntil([&] { return tasks.getNumSubscribers() > 0; }, 30.0));
  tasks.publish(task(4, 819, 1065));

  const std::map<rp::common::RobotId, rp::common::StationId> goal{{1, 1127}, {2, 152}, {6, 863}, {3, 1065}};
  ASSERT_TRUE(spinUntil(
      [&] {
        for (const auto& [robot, to] : goal) {
          const auto& paths = client.paths(robot);
          if (paths.empty() || paths.back().visits.back().station != to) return false;
        }
        return true;
      },
      30.0))
      << "a tasked robot's new plan did not arrive";
  for (const auto& [robot, to] : goal) {
    const auto& last = client.paths(robot).back();
    EXPECT_GE(last.plan_id, 1u) << "robot " << robot;
    EXPECT_EQ(last.status, rail_planner::ReservedPath::PLANNED) << "robot " << robot;
    EXPECT_GT(last.visits.size(), 2u) << "robot " << robot;
    EXPECT_GT(last.distance_m, 0.0) << "robot " << robot;
    EXPECT_LT(last.valid_until, ros::TIME_MAX) << "rolling horizon: robot " << robot;
  }
  // The untasked robots keep their first plan.
  for (const auto robot : {4, 5}) EXPECT_EQ(client.paths(robot).size(), 1u) << "robot " << robot;

  // reserved_paths: every robot, the same newest plans, conflict-free.
  ASSERT_TRUE(spinUntil([&] { return client.latest() && client.all().size() == kFleet.size() &&
                                     client.all()[2].itinerary.goal() == station(1065); }, 10.0));
  const auto plans = client.all();
  for (const auto& plan : plans) {
    const auto& mine = client.paths(plan.itinerary.robot).back();
    EXPECT_EQ(plan.plan_id, mine.plan_id) << "robot " << plan.itinerary.robot;
  }
  const auto report = validateWire(plans);
  EXPECT_TRUE(report.ok()) << report.summary();
}

TEST(NodeTasksTest, ARobotAwayFromThePickupDrivesThereThenTheLoadedLeg) {
  NodeClient client(kFleet);
  client.connect();
  // Robot 2 left M2 = 579 in the test before; robot 5 (at 675, two cells south) picks up there.
  const auto before = client.paths(5).size();
  const auto reply = client.addTask(task(5, 579, 599, 5));
  ASSERT_TRUE(reply.ok) << reply.error;
  ASSERT_TRUE(spinUntil([&] { return client.paths(5).size() > before; }, 30.0));
  EXPECT_EQ(client.paths(5).back().visits.back().station, 579) << "first to the pickup";
  ASSERT_TRUE(spinUntil([&] { return client.paths(5).back().visits.back().station == 599; }, 60.0))
      << "the loaded leg did not start";
  const auto& path = client.paths(5).back();
  bool passes_pickup = false;
  for (const auto& visit : path.visits) passes_pickup = passes_pickup || visit.station == 579;
  EXPECT_TRUE(passes_pickup);
  spinUntil([] { return false; }, 0.5);
  const auto report = validateWire(client.all());
  EXPECT_TRUE(report.ok()) << report.summary();
}

}  // namespace
}  // namespace rail_planner_ros::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_test");
  return RUN_ALL_TESTS();
}
