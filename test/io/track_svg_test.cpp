// The track SVG draws an arrowhead on each one-way segment, pointing its
// driving direction, and nothing extra on a two-way map.
#include "rail_planner/io/track_svg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace rail_planner::io {
namespace {

struct Point {
  double x, y;
};

/// The polygons inside <g class="one-way">, each as its points.
std::vector<std::vector<Point>> oneWayArrows(const std::string& svg) {
  std::vector<std::vector<Point>> arrows;
  const auto begin = svg.find("<g class=\"one-way\">");
  if (begin == std::string::npos) return arrows;
  const auto end = svg.find("</g>", begin);
  std::size_t at = begin;
  while ((at = svg.find("<polygon points=\"", at)) != std::string::npos && at < end) {
    at += 17;
    std::istringstream points(svg.substr(at, svg.find('"', at) - at));
    std::vector<Point> polygon;
    double x = 0, y = 0;
    char comma = 0;
    while (points >> x >> comma >> y) polygon.push_back({x, y});
    arrows.push_back(polygon);
  }
  return arrows;
}

track::TrackMap square(bool one_way) {
  track::TrackMap map;
  const double xy[4][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  for (int i = 0; i < 4; ++i) map.addStation({i + 1, track::StationKind::Junction, {xy[i][0], xy[i][1]}, ""});
  const auto way = one_way ? track::SegmentDirection::Forward : track::SegmentDirection::Both;
  map.addSegment(1, 0, std::nullopt, way);  // 2 -> 1: towards -x
  map.addSegment(1, 2, std::nullopt, way);  // 2 -> 3: towards +y
  map.addSegment(2, 3);
  map.addSegment(3, 0);
  return map;
}

TEST(TrackSvgTest, OneWaySegmentsGetAnArrowInTheirDirection) {
  const std::string svg = renderTrackSvg(square(true), {});
  const auto arrows = oneWayArrows(svg);
  ASSERT_EQ(arrows.size(), 2u) << svg;
  for (const auto& arrow : arrows) ASSERT_EQ(arrow.size(), 3u);
  // The tip is the first point; the base is the mean of the other two.
  const auto along = [](const std::vector<Point>& arrow) {
    return Point{arrow[0].x - 0.5 * (arrow[1].x + arrow[2].x), arrow[0].y - 0.5 * (arrow[1].y + arrow[2].y)};
  };
  const Point first = along(arrows[0]);  // 2 -> 1
  EXPECT_LT(first.x, 0.0);
  EXPECT_NEAR(first.y, 0.0, 1e-6);
  const Point second = along(arrows[1]);  // 2 -> 3 (canvas y grows with metres y)
  EXPECT_NEAR(second.x, 0.0, 1e-6);
  EXPECT_GT(second.y, 0.0);
  EXPECT_NE(svg.find(">one-way<"), std::string::npos);  // in the legend
}

TEST(TrackSvgTest, ATwoWayMapDrawsNoArrows) {
  const std::string svg = renderTrackSvg(square(false), {});
  EXPECT_EQ(svg.find("one-way"), std::string::npos);
  EXPECT_TRUE(oneWayArrows(svg).empty());
}

}  // namespace
}  // namespace rail_planner::io
