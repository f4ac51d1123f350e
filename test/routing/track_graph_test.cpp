#include "rail_planner/routing/track_graph.hpp"

#include <gtest/gtest.h>

#include <random>

#include <boost/range/iterator_range.hpp>

#include "routing/random_track.hpp"

namespace rail_planner::routing {
namespace {

TEST(TrackGraphTest, ArcsFollowTheMapNeighboursInOrder) {
  std::mt19937 rng(7);
  const track::Kinematics kinematics;
  for (int trial = 0; trial < 20; ++trial) {
    const track::TrackMap map = test::randomTreeTrack(rng, 8, kinematics, trial % 3 == 0);
    const TrackGraph graph(map);
    ASSERT_EQ(graph.stationCount(), map.stationCount());
    ASSERT_EQ(graph.arcCount(), 2 * map.segmentCount());
    ASSERT_EQ(boost::num_vertices(graph.graph()), map.stationCount());
    ASSERT_EQ(boost::num_edges(graph.graph()), 2 * map.segmentCount());
    for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
      const auto range = graph.arcsFrom(s);
      const auto& neighbours = map.neighbours(s);
      ASSERT_EQ(range.second - range.first, neighbours.size());
      // The Boost out-edges of s are the same arcs, with the same edge index.
      ArcIndex expected = range.first;
      for (const auto edge : boost::make_iterator_range(boost::out_edges(s, graph.graph()))) {
        const ArcIndex a = boost::get(boost::edge_index, graph.graph(), edge);
        EXPECT_EQ(a, expected);
        const auto& adjacent = neighbours[a - range.first];
        EXPECT_EQ(boost::target(edge, graph.graph()), adjacent.station);
        EXPECT_EQ(graph.graph()[edge].segment, adjacent.segment);
        EXPECT_DOUBLE_EQ(graph.graph()[edge].length_m, map.segment(adjacent.segment).length_m);
        EXPECT_EQ(graph.arcSource(a), s);
        EXPECT_EQ(graph.arcTarget(a), adjacent.station);
        EXPECT_EQ(graph.arcSegment(a), adjacent.segment);
        EXPECT_EQ(graph.findArc(s, adjacent.station), std::optional<ArcIndex>(a));
        const ArcView view = graph.arcView(a);
        EXPECT_EQ(view.from, s);
        EXPECT_EQ(view.to, adjacent.station);
        ++expected;
      }
      EXPECT_EQ(expected, range.second);
    }
  }
}

TEST(TrackGraphTest, FindArcOfUnjoinedStationsIsEmpty) {
  track::TrackMap map;
  for (int i = 0; i < 3; ++i) {
    track::Station station;
    station.id = i + 1;
    station.position_m = common::Point2(i, 0.0);
    map.addStation(station);
  }
  map.addSegment(0, 1);
  const TrackGraph graph(map);
  EXPECT_FALSE(graph.findArc(0, 2).has_value());
  EXPECT_FALSE(graph.findArc(2, 0).has_value());
  EXPECT_TRUE(graph.findArc(1, 0).has_value());
  EXPECT_THROW(graph.findArc(3, 0), std::out_of_range);
}

}  // namespace
}  // namespace rail_planner::routing
