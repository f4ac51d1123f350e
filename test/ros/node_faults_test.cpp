// rostest: a fault reported to the node → the robots whose paths cross where
// the faulted robot stands get new paths that avoid it; the validator finds
// everything that came over the wire conflict-free; clearing the fault
// re-plans the robot.
#include <gtest/gtest.h>

#include <iostream>
#include <optional>
#include <set>

#include <visualization_msgs/MarkerArray.h>

#include "node_client.hpp"

namespace rail_planner_ros::test {
namespace {

const std::vector<rp::common::RobotId> kFleet{1, 2, 3, 4, 5, 6};

/// A station robot `a` passes (mid-visit at `t`) that robot `b` enters after `a` has left it.
struct Crossing {
  rp::common::RobotId a = 0;
  rp::common::RobotId b = 0;
  rp::common::StationIndex station = 0;
  rp::common::Time t = 0.0;  ///< plan time: the middle of a's visit
};

std::optional<Crossing> findCrossing(const std::vector<ReservedPlan>& plans, rp::common::Time after,
                                     rp::common::Time before) {
  std::optional<Crossing> best;
  for (const auto& a : plans) {
    const auto& va = a.itinerary.visits;
    for (std::size_t i = 1; i + 1 < va.size(); ++i) {  // not its start or goal
      const double mid = 0.5 * (va[i].t_in + va[i].t_out);
      if (mid < after || mid > before || mid > a.valid_until) continue;
      for (const auto& b : plans) {
        if (b.itinerary.robot == a.itinerary.robot) continue;
        for (const auto& vb : b.itinerary.visits) {
          if (vb.station == va[i].station && vb.t_in > va[i].t_out && (!best || mid < best->t)) {
            best = Crossing{a.itinerary.robot, b.itinerary.robot, va[i].station, mid};
          }
        }
      }
    }
  }
  return best;
}

/// The newest markers of a namespace and id; nullptr when absent.
const visualization_msgs::Marker* findMarker(const visualization_msgs::MarkerArray& array, const std::string& ns,
                                             int id) {
  for (const auto& marker : array.markers) {
    if (marker.ns == ns && marker.id == id && marker.action == visualization_msgs::Marker::ADD) return &marker;
  }
  return nullptr;
}

TEST(NodeFaultsTest, AFaultGivesNewPathsAroundTheStoppedRobot) {
  NodeClient client(kFleet);
  ros::NodeHandle node;
  std::optional<visualization_msgs::MarkerArray> markers;
  const ros::Subscriber marker_sub = node.subscribe<visualization_msgs::MarkerArray>(
      kMarkersTopic, 10, [&](const visualization_msgs::MarkerArray::ConstPtr& msg) { markers = *msg; });
  client.connect();
  ASSERT_TRUE(spinUntil([&] { return markers.has_value(); }, 10.0)) << "no markers (latched)";
  {
    const auto* track = findMarker(*markers, "track", 0);
    ASSERT_NE(track, nullptr);
    EXPECT_EQ(track->header.frame_id, "map");
    EXPECT_EQ(track->points.size(), 2 * demoWorkshop().track.segmentCount());
    EXPECT_EQ(findMarker(*markers, "closed", 1), nullptr) << "nothing closed yet";
    for (const auto robot : kFleet) EXPECT_NE(findMarker(*markers, "robot/" + std::to_string(robot), 0), nullptr);
  }
  // Three robots east along the middle aisle (row 12) and the loop: their routes share stations.
  for (const auto& [id, from, to, robot] : std::vector<std::tuple<int, int, int, int>>{
           {1, 579, 665, 2}, {2, 339, 660, 1}, {3, 819, 1145, 3}, {4, 435, 613, 4}}) {
    const auto reply = client.addTask(task(id, from, to, robot));
    ASSERT_TRUE(reply.ok) << reply.error;
  }
  ASSERT_TRUE(spinUntil([&] { return client.paths(2).size() >= 2 && client.paths(1).size() >= 2 &&
                                     client.paths(3).size() >= 2 && client.paths(4).size() >= 2; }, 30.0));
  spinUntil([] { return false; }, 0.5);  // let every latched update in
  const double epoch = client.epoch();
  const double now = (ros::Time::now().toSec() - epoch);
  // Before the first roll (at 30 s), so that the fault is the newest event whatever the timing.
  const auto crossing = findCrossing(client.all(), now + 2.0, std::min(now + 20.0, 28.0));
  ASSERT_TRUE(crossing) << "no two robots share a station before 28 s: pick other tasks";
  std::cout << "robot " << crossing->a << " breaks down at station "
            << demoWorkshop().track.station(crossing->station).id << " at " << crossing->t << " s; robot "
            << crossing->b << " was to pass it later\n";
  const auto before = client.all();
  const auto b_plans = client.paths(crossing->b).size();
  const auto a_plans = client.paths(crossing->a).size();

  // Robot a breaks down in the middle of its visit there (the stamp says when).
  spinUntil([&] { return ros::Time::now().toSec() - epoch >= crossing->t; }, 45.0);
  rail_planner::ReportFault call;
  call.request.robot_id = crossing->a;
  call.request.stamp = ros::Time(epoch + crossing->t);
  ASSERT_TRUE(ros::service::call(kReportFaultService, call));
  ASSERT_TRUE(call.response.ok) << call.response.error;

  ASSERT_TRUE(spinUntil([&] { return client.paths(crossing->a).size() > a_plans &&
                                     client.paths(crossing->b).size() > b_plans; }, 30.0))
      << "no new plans after the fault of robot " << crossing->a;
  spinUntil([] { return false; }, 0.5);
  const auto faulted = client.plan(crossing->a);
  EXPECT_EQ(faulted.status, rp::coordination::RobotStatus::Faulted);
  EXPECT_EQ(faulted.itinerary.priority, 0);
  EXPECT_GT(faulted.plan_id, before[static_cast<std::size_t>(crossing->a - 1)].plan_id);
  ASSERT_FALSE(faulted.itinerary.visits.empty());
  EXPECT_EQ(faulted.itinerary.visits.back().station, crossing->station) << "it stops where it broke down";
  EXPECT_EQ(faulted.itinerary.visits.back().t_out, rp::common::kInfiniteTime);

  // Nobody enters the closed station after the fault.
  for (const auto& plan : client.all()) {
    if (plan.itinerary.robot == crossing->a) continue;
    for (const auto& visit : plan.itinerary.visits) {
      if (visit.station == crossing->station) {
        EXPECT_LT(visit.t_out, crossing->t) << "robot " << plan.itinerary.robot << " passes the closed station";
      }
    }
  }
  const auto report = validateWire(client.all());
  EXPECT_TRUE(report.ok()) << report.summary();

  // RViz shows the closed station in red, and the detour.
  spinUntil([&] { return findMarker(*markers, "closed", 1) != nullptr; }, 5.0);
  const auto* closed = findMarker(*markers, "closed", 1);
  ASSERT_NE(closed, nullptr) << "no closed station in the markers";
  EXPECT_GT(closed->color.r, 0.8F);
  EXPECT_LT(closed->color.g, 0.2F);
  const auto& where = demoWorkshop().track.station(crossing->station).position_m;
  ASSERT_EQ(closed->points.size(), 1u);
  EXPECT_NEAR(closed->points[0].x, where.x(), 1e-9);
  EXPECT_NEAR(closed->points[0].y, where.y(), 1e-9);
  const auto* detour = findMarker(*markers, "reserved_path/" + std::to_string(crossing->b), 0);
  ASSERT_NE(detour, nullptr);
  EXPECT_GE(detour->points.size(), 2u);

  // Repaired: it drives on.
  const auto cleared = client.clearFault(crossing->a);
  ASSERT_TRUE(cleared.ok) << cleared.error;
  ASSERT_TRUE(spinUntil([&] { return client.paths(crossing->a).back().status != rail_planner::ReservedPath::FAULTED; },
                        30.0));
  EXPECT_EQ(client.plan(crossing->a).status, rp::coordination::RobotStatus::Planned);
  spinUntil([] { return false; }, 0.5);
  EXPECT_TRUE(validateWire(client.all()).ok());

  // Clearing it twice is an error, answered.
  const auto again = client.clearFault(crossing->a);
  EXPECT_FALSE(again.ok);
  EXPECT_FALSE(again.error.empty());
}

}  // namespace
}  // namespace rail_planner_ros::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "node_faults_test");
  return RUN_ALL_TESTS();
}
