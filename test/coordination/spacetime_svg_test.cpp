#include "rail_planner/io/spacetime_svg.hpp"

#include <gtest/gtest.h>

#include "coordination/fixtures.hpp"
#include "rail_planner/coordination/conflict_detector.hpp"

namespace rail_planner::io {
namespace {

using coordination::test::demoKinematics;
using coordination::test::gridMap;
using coordination::test::timed;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(SpaceTimeSvgTest, DrawsOneCurvePerRobotAndBoxesEachConflictOnBothCurves) {
  const auto map = gridMap(3, 3);
  const auto k = demoKinematics();
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {3, 4, 5}, 0.0),
                                             timed(map, k, 2, {1, 4, 7}, 0.0, {1, 0, 0})};
  // Robot 2 waits 1 s at its start: still in the centre together with robot 1.
  const auto conflicts = coordination::ConflictDetector(map, k).detect(plans);
  ASSERT_EQ(conflicts.size(), 1u);
  SpaceTimeOptions options;
  options.title = "test";
  options.labels = {"r1 (P1)", "r2 (P2)"};
  options.markers.push_back({1, 2.0, "fault"});
  const std::string svg = renderSpaceTimeSvg(map, k, plans, conflicts, options);
  EXPECT_EQ(count(svg, "<polyline"), 2u);
  EXPECT_NE(svg.find("r1 (P1)"), std::string::npos);
  EXPECT_NE(svg.find("r2 (P2)"), std::string::npos);
  EXPECT_NE(svg.find("time (s)"), std::string::npos);
  EXPECT_NE(svg.find("distance along its route (m)"), std::string::npos);
  EXPECT_NE(svg.find("node @5"), std::string::npos);  // the conflict's kind and station id
  EXPECT_NE(svg.find(">fault<"), std::string::npos);
  EXPECT_NE(svg.find("conflict (1)"), std::string::npos);
  // One box per robot involved (red, translucent), plus the legend's sample.
  EXPECT_EQ(count(svg, "fill-opacity=\"0.22\""), 3u);
  // Robot 2's wait is a flat stretch: its curve starts with two points at the
  // same height (its start, 0 m along its route).
  const auto second = svg.find("<polyline", svg.find("<polyline") + 1);
  ASSERT_NE(second, std::string::npos);
  const auto points = svg.find("points=\"", second) + 8;
  const auto p1 = svg.find(' ', points);
  const auto p2 = svg.find(' ', p1 + 1);
  const std::string first_point = svg.substr(points, p1 - points);
  const std::string second_point = svg.substr(p1 + 1, p2 - p1 - 1);
  EXPECT_EQ(first_point.substr(first_point.find(',')), second_point.substr(second_point.find(',')));
  EXPECT_NE(first_point, second_point);
}

TEST(SpaceTimeSvgTest, NoConflictsNoBoxes) {
  const auto map = gridMap(3, 3);
  const auto k = demoKinematics();
  const std::vector<timing::Itinerary> plans{timed(map, k, 1, {3, 4, 5}, 0.0),
                                             timed(map, k, 2, {1, 4, 7}, 20.0)};
  const std::string svg = renderSpaceTimeSvg(map, k, plans, {}, SpaceTimeOptions{});
  EXPECT_EQ(count(svg, "fill-opacity=\"0.22\""), 1u);  // the legend sample only
  EXPECT_NE(svg.find("robot 1"), std::string::npos);   // default labels
  EXPECT_NE(svg.find("conflict (0)"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner::io
