// The plan epoch: ROS time <-> plan seconds, nanoseconds kept, TIME_MAX = +inf.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "time_conversions.hpp"

namespace rail_planner_ros {
namespace {

constexpr double kEpoch = 1700000000.25;

TEST(TimeConversionsTest, RoundTripsToTheNanosecond) {
  for (const double t : {0.0, 1.5, 123.456789123, 86400.000000001, -2.5}) {
    const auto stamp = toRosTime(t, kEpoch);
    ASSERT_TRUE(stamp) << stamp.error();
    EXPECT_NEAR(toPlanTime(*stamp, kEpoch), t, 1e-9) << t;
  }
  EXPECT_EQ(toRosTime(0.0, kEpoch).value(), ros::Time(1700000000, 250000000));
  EXPECT_DOUBLE_EQ(toPlanTime(ros::Time(1700000010, 750000000), kEpoch), 10.5);
  EXPECT_DOUBLE_EQ(toPlanTime(ros::Time(1700000000, 0), kEpoch), -0.25);  // before the epoch
}

TEST(TimeConversionsTest, TheLargestRosTimeIsInfinity) {
  EXPECT_EQ(toRosTime(rail_planner::common::kInfiniteTime, kEpoch).value(), ros::TIME_MAX);
  EXPECT_EQ(toPlanTime(ros::TIME_MAX, kEpoch), rail_planner::common::kInfiniteTime);
}

TEST(TimeConversionsTest, TimesWithoutARosTimeAreErrors) {
  EXPECT_NE(toRosTime(std::nan(""), kEpoch).error().find("has no ROS time"), std::string::npos);
  EXPECT_FALSE(toRosTime(-rail_planner::common::kInfiniteTime, kEpoch));
  EXPECT_NE(toRosTime(-kEpoch - 1.0, kEpoch).error().find("outside ROS's time range"), std::string::npos);
  EXPECT_FALSE(toRosTime(4294967296.0 - kEpoch, kEpoch));
  EXPECT_THROW(toPlanTime(ros::Time(1, 0), std::nan("")), std::invalid_argument);
  EXPECT_THROW(toRosTime(1.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner_ros
