// The RViz picture of a fleet: track, stations, closed track, paths, robots.
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "adapters/adapter_fixtures.hpp"
#include "markers.hpp"
#include "rail_planner_adapters/rail_position.hpp"

namespace rail_planner_ros {
namespace {

namespace rp = rail_planner;
using visualization_msgs::Marker;

std::map<std::pair<std::string, int>, Marker> byKey(const visualization_msgs::MarkerArray& array) {
  std::map<std::pair<std::string, int>, Marker> markers;
  for (const auto& marker : array.markers) {
    if (marker.action != Marker::ADD) continue;
    EXPECT_TRUE(markers.emplace(std::make_pair(marker.ns, marker.id), marker).second) << marker.ns << " " << marker.id;
  }
  return markers;
}

TEST(MarkersTest, TheDemoFleetWithAFault) {
  const auto& workshop = rail_planner_adapters::test::demoWorkshop();
  const auto& map = workshop.track;
  const auto fleet = rail_planner_adapters::test::demoFleet();
  ASSERT_FALSE(fleet.closures.empty());
  const auto paths = rail_planner_adapters::test::itinerariesOf(fleet.plans);
  std::vector<RobotMarker> robots;
  for (const auto& path : paths) robots.push_back({path.robot, map.station(path.visits.front().station).position_m});
  const ros::Time stamp(1700000000, 5);
  const auto array = buildMarkers(map, paths, robots, fleet.closures, "map", stamp);
  ASSERT_TRUE(array) << array.error();

  ASSERT_FALSE(array->markers.empty());
  EXPECT_EQ(array->markers.front().action, Marker::DELETEALL);
  for (const auto& marker : array->markers) {
    EXPECT_EQ(marker.header.frame_id, "map");
    EXPECT_EQ(marker.header.stamp, stamp);
  }
  const auto markers = byKey(*array);
  const Marker& track = markers.at({kTrackNamespace, 0});
  EXPECT_EQ(track.type, Marker::LINE_LIST);
  EXPECT_EQ(track.points.size(), 2 * map.segmentCount());

  std::size_t stations = 0;
  for (int kind = 0; kind < 3; ++kind) {
    const auto it = markers.find({kStationsNamespace, kind});
    if (it != markers.end()) stations += it->second.points.size();
  }
  EXPECT_EQ(stations, map.stationCount());
  EXPECT_EQ(markers.at({kStationsNamespace, 0}).points.size(), 3u);  // M1, M2, M3

  // Robot 3's fault closes track: drawn in red.
  std::size_t closed_points = 0;
  for (int id = 0; id < 2; ++id) {
    const auto it = markers.find({kClosedNamespace, id});
    if (it == markers.end()) continue;
    EXPECT_FLOAT_EQ(it->second.color.r, 0.9F);
    EXPECT_FLOAT_EQ(it->second.color.g, 0.0F);
    closed_points += it->second.points.size();
  }
  std::size_t expected_points = 0;
  for (const auto& closure : fleet.closures) {
    expected_points += closure.resource == rp::timing::Closure::Resource::Segment ? 2 : 1;
  }
  EXPECT_EQ(closed_points, expected_points);

  for (const auto& path : paths) {
    const std::string id = std::to_string(path.robot);
    const auto it = markers.find({kPathNamespacePrefix + id, 0});
    ASSERT_NE(it, markers.end()) << "no path for robot " << id;
    EXPECT_EQ(it->second.type, Marker::LINE_STRIP);
    EXPECT_DOUBLE_EQ(it->second.points.front().x, map.station(path.visits.front().station).position_m.x());
    EXPECT_DOUBLE_EQ(it->second.points.back().y, map.station(path.visits.back().station).position_m.y());
    EXPECT_EQ(markers.at({kRobotNamespacePrefix + id, 0}).type, Marker::SPHERE);
    EXPECT_EQ(markers.at({kRobotNamespacePrefix + id, 1}).text, id);
    // One colour per robot, for its path and its body.
    EXPECT_FLOAT_EQ(markers.at({kRobotNamespacePrefix + id, 0}).color.b, it->second.color.b);
  }
}

TEST(MarkersTest, APathDrawsEachStationOnceAndSkipsWaits) {
  const auto map = rail_planner_adapters::test::smallWorkshop().track;
  rp::timing::Itinerary waits;
  waits.robot = 7;
  waits.visits = {{0, 0.0, 1.5}, {1, 9.5, 20.0}, {1, 20.0, 23.0}, {3, 35.0, rp::common::kInfiniteTime}};
  rp::timing::Itinerary standing;  // a one-station path has no line
  standing.robot = 8;
  standing.visits = {{2, 0.0, rp::common::kInfiniteTime}};
  const auto array = buildMarkers(map, {waits, standing}, {}, {}, "map", ros::Time());
  ASSERT_TRUE(array) << array.error();
  const auto markers = byKey(*array);
  EXPECT_EQ(markers.at({std::string(kPathNamespacePrefix) + "7", 0}).points.size(), 3u);
  EXPECT_EQ(markers.count({std::string(kPathNamespacePrefix) + "8", 0}), 0u);
  EXPECT_EQ(markers.count({kClosedNamespace, 0}), 0u);  // nothing closed: no empty list
}

TEST(MarkersTest, BadInputIsAnError) {
  const auto map = rail_planner_adapters::test::smallWorkshop().track;
  rp::timing::Itinerary outside;
  outside.robot = 7;
  outside.visits = {{0, 0.0, 1.5}, {9, 9.5, 20.0}};
  rp::timing::Closure closure;
  closure.resource = rp::timing::Closure::Resource::Segment;
  closure.index = 3;
  const RobotMarker nan_robot{4, {std::nan(""), 0.0}};
  EXPECT_EQ(buildMarkers(map, {}, {}, {}, "", ros::Time()).error(), "markers: empty frame id");
  EXPECT_NE(buildMarkers(map, {outside}, {}, {}, "map", ros::Time()).error().find("station index 9"), std::string::npos);
  EXPECT_NE(buildMarkers(map, {}, {}, {closure}, "map", ros::Time()).error().find("closed segment index 3"),
            std::string::npos);
  EXPECT_NE(buildMarkers(map, {}, {nan_robot}, {}, "map", ros::Time()).error().find("not finite"), std::string::npos);
  EXPECT_NE(buildMarkers(map, {}, {{4, {0, 0}}, {4, {1, 1}}}, {}, "map", ros::Time()).error().find("robot 4 twice"),
            std::string::npos);
  MarkerStyle zero;
  zero.robot_size_m = 0.0;
  EXPECT_FALSE(buildMarkers(map, {}, {}, {}, "map", ros::Time(), zero));
}

TEST(MarkersTest, RobotsAreDrawnWhereTheirReportSaysTheyAre) {
  const auto map = rail_planner_adapters::test::smallWorkshop().track;
  rail_planner_adapters::RailPositionFields fields;
  fields.location = rail_planner_adapters::wire::kLocationOnSegment;
  fields.segment_from = 10;
  fields.segment_to = 20;
  fields.offset_m = 2.5;
  const auto position = rail_planner_adapters::toRailPosition(fields, map).value();
  const auto point = rail_planner_adapters::pointOf(position, map).value();
  const auto array = buildMarkers(map, {}, {{7, point}}, {}, "map", ros::Time());
  ASSERT_TRUE(array) << array.error();
  const auto& body = byKey(*array).at({std::string(kRobotNamespacePrefix) + "7", 0});
  EXPECT_DOUBLE_EQ(body.pose.position.x, 2.5);
  EXPECT_DOUBLE_EQ(body.pose.position.y, 0.0);
}

}  // namespace
}  // namespace rail_planner_ros
