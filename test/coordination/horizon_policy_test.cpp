// The rolling horizon in one place (internal::HorizonPolicy): whole plans
// pass through untouched; windowed, a plan is cut after the visits it comes
// into by the window's end, and a held robot's open-ended stand ends there.
#include <gtest/gtest.h>

#include <vector>

#include "coordination/internal/horizon_policy.hpp"

namespace rail_planner::coordination {
namespace {

using common::kInfiniteTime;
using internal::HorizonPolicy;

/// Robot 1 at stations 0..3, in at 0, 20, 40, 60 s, parked at the last.
timing::Itinerary plan(common::RobotId robot = 1) {
  timing::Itinerary it;
  it.robot = robot;
  it.visits = {{0, 0.0, 10.0}, {1, 20.0, 30.0}, {2, 40.0, 50.0}, {3, 60.0, kInfiniteTime}};
  return it;
}

const auto kNobodyHeld = [](common::RobotId) { return false; };
const auto kEveryoneHeld = [](common::RobotId) { return true; };

TEST(HorizonPolicyTest, WholePlansAreNeverCutAndNeverRoll) {
  HorizonPolicy whole(kInfiniteTime);
  EXPECT_FALSE(whole.windowed());
  EXPECT_FALSE(whole.cutsHeldStands());
  whole.restartAt(5.0);
  EXPECT_EQ(whole.end(), kInfiniteTime);
  EXPECT_FALSE(whole.rollTo(100.0));
  EXPECT_EQ(whole.end(), kInfiniteTime);
  const timing::Itinerary it = plan();
  const auto cut = whole.cut(it, kEveryoneHeld);
  ASSERT_EQ(cut.visits.size(), it.visits.size());
  EXPECT_EQ(cut.visits.back().t_out, kInfiniteTime);  // even a held robot's stand
  // apply() hands over the plan itself, not a copy.
  const timing::Itinerary* seen = nullptr;
  whole.apply(it, kEveryoneHeld, [&](const timing::Itinerary& part) { seen = &part; });
  EXPECT_EQ(seen, &it);
  std::vector<timing::Itinerary> all{it, plan(2)};
  whole.cutAll(all, kEveryoneHeld);
  EXPECT_EQ(all[0].visits.size(), 4u);
  EXPECT_EQ(all[1].visits.size(), 4u);
}

TEST(HorizonPolicyTest, AWindowKeepsTheVisitsComeIntoByItsEnd) {
  HorizonPolicy window(30.0);
  EXPECT_TRUE(window.windowed());
  EXPECT_TRUE(window.cutsHeldStands());
  window.restartAt(10.0);
  EXPECT_EQ(window.end(), 40.0);
  const auto part = window.cut(plan(), kNobodyHeld);
  ASSERT_EQ(part.visits.size(), 3u);  // in at 0, 20 and 40 (<= 40): kept; in at 60: not
  EXPECT_EQ(part.visits.back().station, 2u);
  EXPECT_EQ(part.visits.back().t_out, 50.0);  // a visit is kept whole
  std::size_t size = 0;
  window.apply(plan(), kNobodyHeld, [&](const timing::Itinerary& p) { size = p.visits.size(); });
  EXPECT_EQ(size, 3u);
  std::vector<timing::Itinerary> all{plan(1), plan(2)};
  window.cutAll(all, kNobodyHeld);
  EXPECT_EQ(all[0].visits.size(), 3u);
  EXPECT_EQ(all[1].visits.size(), 3u);
}

TEST(HorizonPolicyTest, AHeldRobotStandsOnlyUntilTheWindowsEnd) {
  HorizonPolicy window(30.0);
  window.restartAt(50.0);  // end 80: the whole plan is in it
  const auto parked = window.cut(plan(), kNobodyHeld);
  ASSERT_EQ(parked.visits.size(), 4u);
  EXPECT_EQ(parked.visits.back().t_out, kInfiniteTime);  // parked at its goal: for good
  const auto held = window.cut(plan(7), [](common::RobotId id) { return id == 7; });
  ASSERT_EQ(held.visits.size(), 4u);
  EXPECT_EQ(held.visits.back().t_out, 80.0);  // held: until the window's end
  // Not before it came in.
  timing::Itinerary late = plan(7);
  late.visits.back().t_in = 80.0;
  EXPECT_EQ(window.cut(late, kEveryoneHeld).visits.back().t_out, 80.0);
}

TEST(HorizonPolicyTest, TheWindowMovesOnNeverBack) {
  HorizonPolicy window(60.0);
  window.restartAt(0.0);
  EXPECT_EQ(window.end(), 60.0);
  EXPECT_TRUE(window.rollTo(30.0));
  EXPECT_EQ(window.end(), 90.0);
  EXPECT_FALSE(window.rollTo(30.0));  // no further
  EXPECT_FALSE(window.rollTo(10.0));  // never back
  EXPECT_EQ(window.end(), 90.0);
  window.restartAt(5.0);  // a new fleet: a new window
  EXPECT_EQ(window.end(), 65.0);
}

}  // namespace
}  // namespace rail_planner::coordination
