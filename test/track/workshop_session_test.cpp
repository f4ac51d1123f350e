// The workshop file's optional `session:` section: each key read, each bad
// value a problem naming the file, the key and its line.
#include <gtest/gtest.h>

#include <string>

#include "rail_planner/track/workshop_loader.hpp"
#include "track/loader_test_helpers.hpp"

namespace rail_planner::track {
namespace {

using test::configErrorOf;
using test::expectProblem;

const char* const kFile = "cfg/session.yaml";

// A usable workshop; a test's session section follows it from line 6 on.
const char* const kWorkshop = R"(kinematics: {v_s: 1.0, v_g: 0.5, L_n: 2.0, L_a: 1.0, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  raster:
    cell_m: 5.0
    rows: ["M.W"]
)";

WorkshopConfig load(const std::string& session) {
  return parseWorkshopConfig(kWorkshop + session, kFile);
}

common::ConfigError errorOf(const std::string& session) {
  return configErrorOf([&] { load(session); });
}

TEST(WorkshopSessionTest, WithoutTheSectionNothingIsSet) {
  const SessionSettings s = load("").session;
  EXPECT_FALSE(s.horizon_s || s.roll_period_s || s.late_tolerance_s || s.ahead_tolerance_s ||
               s.call_deadline_s || s.planner_time_limit_s);
  EXPECT_TRUE(s.line_of.empty());
}

TEST(WorkshopSessionTest, ReadsEveryKeyWithItsLine) {
  const SessionSettings s = load(R"(session:
  horizon_s: 60
  roll_period_s: 25.5
  late_tolerance_s: 3
  ahead_tolerance_s: 4.25
  call_deadline_s: 0.2
  planner_time_limit_s: 0.05
  initial_improve_s: 0
)").session;
  EXPECT_EQ(s.horizon_s, 60.0);
  EXPECT_EQ(s.roll_period_s, 25.5);
  EXPECT_EQ(s.late_tolerance_s, 3.0);
  EXPECT_EQ(s.ahead_tolerance_s, 4.25);
  EXPECT_EQ(s.call_deadline_s, 0.2);
  EXPECT_EQ(s.planner_time_limit_s, 0.05);
  EXPECT_EQ(s.initial_improve_s, 0.0);  // 0 is a budget (none), not an error
  EXPECT_EQ(s.line_of.at("horizon_s"), 7);
  EXPECT_EQ(s.line_of.at("planner_time_limit_s"), 12);
  EXPECT_EQ(s.line_of.at("initial_improve_s"), 13);
}

TEST(WorkshopSessionTest, SomeKeysLeaveTheOthersUnset) {
  const SessionSettings s = load("session: {late_tolerance_s: 1.5}\n").session;
  EXPECT_EQ(s.late_tolerance_s, 1.5);
  EXPECT_FALSE(s.horizon_s.has_value());
  EXPECT_FALSE(s.call_deadline_s.has_value());
  EXPECT_EQ(s.line_of.size(), 1u);
}

TEST(WorkshopSessionTest, EveryBadValueIsAProblemWithFileKeyAndLine) {
  const common::ConfigError error = errorOf(R"(session:
  horizon_s: -5
  roll_period_s: 0
  late_tolerance_s: fast
  ahead_tolerance_s: "2"
  call_deadline_s: .inf
  planner_time_limit_s: [1]
  initial_improve_s: -1
)");
  expectProblem(error, kFile, "session.horizon_s", 7, "must be > 0, got -5");
  expectProblem(error, kFile, "session.roll_period_s", 8, "must be > 0, got 0");
  expectProblem(error, kFile, "session.late_tolerance_s", 9, "expected a number, got \"fast\"");
  expectProblem(error, kFile, "session.ahead_tolerance_s", 10, "expected a number, got \"2\"");
  expectProblem(error, kFile, "session.call_deadline_s", 11, "expected a finite number");
  expectProblem(error, kFile, "session.planner_time_limit_s", 12, "expected a number, got a list");
  expectProblem(error, kFile, "session.initial_improve_s", 13, "must be >= 0, got -1");
  EXPECT_EQ(error.problems().size(), 7u);
}

TEST(WorkshopSessionTest, UnknownAndDuplicateKeysAreProblems) {
  const common::ConfigError error = errorOf(R"(session:
  horizon: 60
  late_tolerance_s: 1
  late_tolerance_s: 2
)");
  expectProblem(error, kFile, "session.horizon", 7,
                "unknown key (expected optional horizon_s, roll_period_s, late_tolerance_s, "
                "ahead_tolerance_s, call_deadline_s, planner_time_limit_s, initial_improve_s)");
  expectProblem(error, kFile, "session.late_tolerance_s", 9, "duplicate key (first on line 8)");
  EXPECT_EQ(error.problems().size(), 2u);
}

TEST(WorkshopSessionTest, TheSectionMustBeAMapping) {
  expectProblem(errorOf("session: 60\n"), kFile, "session", 6, "expected a mapping, got \"60\"");
  expectProblem(errorOf("session:\n"), kFile, "session", 6, "expected a mapping, got nothing");
}

TEST(WorkshopSessionTest, TheRollPeriodMustBeBelowTheHorizon) {
  const common::ConfigError error = errorOf("session:\n  horizon_s: 20\n  roll_period_s: 20\n");
  expectProblem(error, kFile, "session.roll_period_s", 8,
                "must be below horizon_s (20), or the window runs out between rolls; got 20");
  EXPECT_EQ(error.problems().size(), 1u);
  // Without a horizon in the file the command line may still give one.
  EXPECT_EQ(load("session: {roll_period_s: 20}\n").session.roll_period_s, 20.0);
}

}  // namespace
}  // namespace rail_planner::track
