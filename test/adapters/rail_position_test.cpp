// RailPosition: the messages' station ids resolved against the track, and back.
#include <gtest/gtest.h>

#include "adapter_fixtures.hpp"
#include "rail_planner_adapters/rail_position.hpp"

namespace rail_planner_adapters {
namespace {

using test::smallWorkshop;

RailPositionFields onSegment(rail_planner::common::StationId from, rail_planner::common::StationId to, double offset) {
  RailPositionFields fields;
  fields.location = wire::kLocationOnSegment;
  fields.segment_from = from;
  fields.segment_to = to;
  fields.offset_m = offset;
  return fields;
}

TEST(RailPositionTest, ResolvesStationsAndSegmentsBothWays) {
  const auto map = smallWorkshop().track;
  RailPositionFields at;
  at.location = wire::kLocationAtStation;
  at.station = 30;
  const auto station = toRailPosition(at, map);
  ASSERT_TRUE(station) << station.error();
  EXPECT_EQ(station->kind, RailPosition::Kind::AtStation);
  EXPECT_EQ(station->station, 2u);

  // Driving 40 → 20 on the 12 m segment: the direction is the order of the ids.
  const auto segment = toRailPosition(onSegment(40, 20, 3.5), map);
  ASSERT_TRUE(segment) << segment.error();
  EXPECT_EQ(segment->kind, RailPosition::Kind::OnSegment);
  EXPECT_EQ(segment->segment, map.findSegment(1, 3).value());
  EXPECT_EQ(segment->from, 3u);
  EXPECT_EQ(segment->to, 1u);
  EXPECT_DOUBLE_EQ(segment->offset_m, 3.5);

  for (const auto& position : {station.value(), segment.value(), RailPosition{}}) {
    const auto fields = toFields(position, map);
    ASSERT_TRUE(fields) << fields.error();
    const auto back = toRailPosition(*fields, map);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(*back, position);
  }
  const auto fields = toFields(*segment, map);
  EXPECT_EQ(fields->segment_from, 40);
  EXPECT_EQ(fields->segment_to, 20);
}

TEST(RailPositionTest, OffsetUsesTheSegmentLengthNotTheStraightDistance) {
  const auto map = smallWorkshop().track;
  // 11 m is past the 10 m straight distance but on the 12 m segment.
  const auto position = toRailPosition(onSegment(20, 40, 11.0), map);
  ASSERT_TRUE(position) << position.error();
  const auto point = pointOf(*position, map);
  ASSERT_TRUE(point);
  EXPECT_NEAR(point->x(), 10.0, 1e-12);
  EXPECT_NEAR(point->y(), 10.0 * 11.0 / 12.0, 1e-12);
  EXPECT_FALSE(pointOf(RailPosition{}, map));
  const auto at_end = toRailPosition(onSegment(20, 40, 12.0 + 5e-7), map);  // rounding: clamped
  ASSERT_TRUE(at_end) << at_end.error();
  EXPECT_DOUBLE_EQ(at_end->offset_m, 12.0);
}

TEST(RailPositionTest, RejectsWhatTheTrackDoesNotHave) {
  const auto map = smallWorkshop().track;
  RailPositionFields unknown_station;
  unknown_station.location = wire::kLocationAtStation;
  unknown_station.station = 99;
  const std::vector<std::pair<RailPositionFields, std::string>> cases = {
      {unknown_station, "station 99 is not a station"},
      {onSegment(10, 30, 1.0), "no segment joins stations 10 and 30"},
      {onSegment(20, 20, 1.0), "no segment joins stations 20 and 20"},
      {onSegment(10, 99, 1.0), "segment_to 99 is not a station"},
      {onSegment(10, 20, -0.5), "offset_m -0.5 is outside segment 10-20 [0, 10] m"},
      {onSegment(10, 20, 10.1), "outside segment 10-20"},
      {onSegment(10, 20, std::nan("")), "offset_m nan"},
      {RailPositionFields{7, 0, 0, 0, 0.0}, "location 7 is not a location code"},
  };
  for (const auto& [fields, expected] : cases) {
    const auto position = toRailPosition(fields, map);
    ASSERT_FALSE(position) << expected;
    EXPECT_NE(position.error().find(expected), std::string::npos) << position.error();
  }
}

TEST(RailPositionTest, FieldsOfABadPositionAreAnError) {
  const auto map = smallWorkshop().track;
  RailPosition outside;
  outside.kind = RailPosition::Kind::AtStation;
  outside.station = 9;
  EXPECT_NE(toFields(outside, map).error().find("station index 9 is outside the track"), std::string::npos);
  RailPosition wrong_segment;
  wrong_segment.kind = RailPosition::Kind::OnSegment;
  wrong_segment.from = 0;
  wrong_segment.to = 1;
  wrong_segment.segment = 2;  // joins 20 and 40, not 10 and 20
  EXPECT_NE(toFields(wrong_segment, map).error().find("does not join stations 10 and 20"), std::string::npos);
  EXPECT_FALSE(pointOf(outside, map));
}

}  // namespace
}  // namespace rail_planner_adapters
