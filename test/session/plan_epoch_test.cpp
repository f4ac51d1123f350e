// The plan epoch: wall clocks (ROS sec/nsec, LCM microseconds, Unix seconds)
// to plan seconds and back.
#include "rail_planner/session/plan_epoch.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <random>

namespace rail_planner::session {
namespace {

// 2023-11-14T22:13:20.123456789Z: a realistic ROS time, with nanoseconds.
constexpr std::int64_t kOrigin = 1700000000123456789LL;

TEST(PlanEpochTest, NanosecondsRoundTripExactlyWithinWeeksOfTheOrigin) {
  const PlanEpoch epoch(kOrigin);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> offset(-2000000000000000LL, 2000000000000000LL);  // ±23 days
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t ns = kOrigin + offset(rng);
    const double t = epoch.fromUnixNanoseconds(ns);
    ASSERT_EQ(epoch.toUnixNanoseconds(t), ns) << "offset " << ns - kOrigin;
  }
  EXPECT_EQ(epoch.fromUnixNanoseconds(kOrigin), 0.0);
  EXPECT_EQ(epoch.fromUnixNanoseconds(kOrigin + 1500000000LL), 1.5);
  EXPECT_EQ(epoch.toUnixNanoseconds(0.0), kOrigin);
}

TEST(PlanEpochTest, PlanTimesRoundTripToTheNanosecond) {
  const PlanEpoch epoch(kOrigin);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> t(-1e6, 1e6);
  for (int i = 0; i < 100000; ++i) {
    const double plan_t = t(rng);
    ASSERT_NEAR(epoch.fromUnixNanoseconds(epoch.toUnixNanoseconds(plan_t)), plan_t, 0.5e-9 + 1e-15 * std::abs(plan_t))
        << plan_t;
  }
}

TEST(PlanEpochTest, RosStampsRoundTripExactly) {
  const PlanEpoch epoch(kOrigin);
  std::mt19937_64 rng(13);
  std::uniform_int_distribution<std::int64_t> seconds(1699000000LL, 1701000000LL);
  std::uniform_int_distribution<std::uint32_t> nanoseconds(0, 999999999u);
  for (int i = 0; i < 100000; ++i) {
    const UnixStamp stamp{seconds(rng), nanoseconds(rng)};
    const UnixStamp back = epoch.toStamp(epoch.fromStamp(stamp));
    ASSERT_EQ(back.seconds, stamp.seconds);
    ASSERT_EQ(back.nanoseconds, stamp.nanoseconds);
  }
  const UnixStamp origin = epoch.toStamp(0.0);
  EXPECT_EQ(origin.seconds, 1700000000);
  EXPECT_EQ(origin.nanoseconds, 123456789u);
  EXPECT_DOUBLE_EQ(epoch.fromStamp({1700000010, 623456789u}), 10.5);
}

TEST(PlanEpochTest, LcmMicrosecondsRoundTripExactly) {
  const PlanEpoch epoch = PlanEpoch::atUnixSeconds(1700000000.25);
  EXPECT_EQ(epoch.originUnixNanoseconds(), 1700000000250000000LL);
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<std::int64_t> utime(1699000000000000LL, 1701000000000000LL);
  for (int i = 0; i < 100000; ++i) {
    const std::int64_t us = utime(rng);
    ASSERT_EQ(epoch.toUnixMicroseconds(epoch.fromUnixMicroseconds(us)), us);
  }
  EXPECT_EQ(epoch.fromUnixMicroseconds(1700000001250000LL), 1.0);
}

TEST(PlanEpochTest, UnixSecondsAndStampsBeforeTheUnixEpoch) {
  const PlanEpoch epoch(0);
  EXPECT_EQ(epoch.toUnixSeconds(12.5), 12.5);
  EXPECT_EQ(epoch.fromUnixSeconds(12.5), 12.5);
  const UnixStamp before = epoch.toStamp(-0.25);  // nanoseconds stay in [0, 1e9)
  EXPECT_EQ(before.seconds, -1);
  EXPECT_EQ(before.nanoseconds, 750000000u);
  EXPECT_EQ(epoch.fromStamp(before), -0.25);
  EXPECT_EQ(epoch.toUnixMicroseconds(-0.0000015), -2);  // half away from zero
}

TEST(PlanEpochTest, NowIsTheSystemClock) {
  const auto before = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch())
                          .count();
  const PlanEpoch epoch = PlanEpoch::now();
  EXPECT_GE(epoch.originUnixNanoseconds(), before);
  EXPECT_LT(epoch.originUnixNanoseconds() - before, 10000000000LL);
}

TEST(PlanEpochTest, UnusableTimesAreContractViolations) {
  const PlanEpoch epoch(kOrigin);
  EXPECT_THROW(epoch.fromStamp({1700000000, 1000000000u}), std::invalid_argument);
  EXPECT_THROW(epoch.toUnixNanoseconds(std::nan("")), std::invalid_argument);
  EXPECT_THROW(epoch.toUnixNanoseconds(common::kInfiniteTime), std::invalid_argument);
  EXPECT_THROW(epoch.toUnixNanoseconds(1e10), std::invalid_argument);  // past 2262
  EXPECT_THROW(PlanEpoch::atUnixSeconds(std::nan("")), std::invalid_argument);
  EXPECT_TRUE(std::isnan(epoch.fromUnixSeconds(std::nan(""))));
}

}  // namespace
}  // namespace rail_planner::session
