// SessionOptions: the workshop's session: section mapped onto them, ranges,
// and what the coordinator gets.
#include "rail_planner/session/session_options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "coordination/fixtures.hpp"
#include "rail_planner/common/config_error.hpp"
#include "rail_planner/session/fleet_session.hpp"

namespace rail_planner::session {
namespace {

track::WorkshopConfig lineWorkshop() {
  track::WorkshopConfig config;
  config.name = "line";
  config.source_file = "workshops/line.yaml";
  config.track = coordination::test::gridMap(4, 1);
  config.kinematics = coordination::test::demoKinematics();
  return config;
}

TEST(SessionOptionsTest, DefaultsAreWholePlansAndUsable) {
  const SessionOptions o;
  EXPECT_TRUE(o.problems().empty());
  EXPECT_EQ(o.horizon_s, common::kInfiniteTime);
  EXPECT_EQ(o.rollPeriod(), common::kInfiniteTime);
  const auto c = o.coordinatorOptions();
  EXPECT_EQ(c.horizon_s, common::kInfiniteTime);
  EXPECT_EQ(c.interrupt_flag, nullptr);
}

TEST(SessionOptionsTest, TheRollPeriodDefaultsToHalfTheHorizon) {
  SessionOptions o;
  o.horizon_s = 60.0;
  EXPECT_EQ(o.rollPeriod(), 30.0);
  o.roll_period_s = 20.0;
  EXPECT_EQ(o.rollPeriod(), 20.0);
  EXPECT_TRUE(o.problems().empty());
}

TEST(SessionOptionsTest, EverySettingOfTheFileIsMapped) {
  track::SessionSettings settings;
  settings.horizon_s = 60.0;
  settings.roll_period_s = 25.0;
  settings.late_tolerance_s = 3.0;
  settings.ahead_tolerance_s = 4.0;
  settings.call_deadline_s = 0.2;
  settings.planner_time_limit_s = 0.05;
  settings.initial_improve_s = 0.5;
  SessionOptions defaults;
  defaults.bound_replanning_by_delay_waiting = false;
  defaults.planner_max_expansions = 5000;
  const SessionOptions o = applySettings(settings, defaults);
  EXPECT_EQ(o.horizon_s, 60.0);
  EXPECT_EQ(o.roll_period_s, 25.0);
  EXPECT_EQ(o.late_tolerance_s, 3.0);
  EXPECT_EQ(o.ahead_tolerance_s, 4.0);
  EXPECT_EQ(o.call_deadline_s, 0.2);
  EXPECT_EQ(o.planner_time_limit_s, 0.05);
  EXPECT_EQ(o.initial_improve_s, 0.5);
  EXPECT_FALSE(o.bound_replanning_by_delay_waiting);  // not in the file: the default stays
  EXPECT_EQ(o.planner_max_expansions, 5000u);
  const auto c = o.coordinatorOptions();
  EXPECT_EQ(c.horizon_s, 60.0);
  EXPECT_EQ(c.planner_time_limit_s, 0.05);
  EXPECT_EQ(c.planner_max_expansions, 5000u);
  EXPECT_FALSE(c.bound_replanning_by_delay_waiting);
  // Absent settings keep the defaults.
  const SessionOptions none = applySettings(track::SessionSettings{}, defaults);
  EXPECT_EQ(none.horizon_s, common::kInfiniteTime);
  EXPECT_EQ(none.late_tolerance_s, 2.0);
}

TEST(SessionOptionsTest, ValuesOutOfRangeAreAllReported) {
  SessionOptions o;
  o.horizon_s = -5.0;
  o.late_tolerance_s = 0.0;
  o.ahead_tolerance_s = std::nan("");
  o.call_deadline_s = 0.0;
  o.planner_time_limit_s = -1.0;
  const auto problems = o.problems();
  ASSERT_EQ(problems.size(), 5u);
  EXPECT_EQ(problems[0], "horizon_s: must be > 0, got -5");
  EXPECT_EQ(problems[1], "late_tolerance_s: must be finite and > 0, got 0");
  EXPECT_EQ(problems[2], "ahead_tolerance_s: must be finite and > 0, got nan");
  EXPECT_EQ(problems[3], "call_deadline_s: must be > 0, got 0");
  EXPECT_EQ(problems[4], "planner_time_limit_s: must be > 0, got -1");

  SessionOptions roll;
  roll.roll_period_s = 10.0;  // without a horizon nothing rolls
  EXPECT_EQ(roll.problems(), std::vector<std::string>{"roll_period_s: needs a horizon_s (without one nothing rolls)"});
  roll.horizon_s = 10.0;  // a window that runs out when it is rolled
  ASSERT_EQ(roll.problems().size(), 1u);
  EXPECT_NE(roll.problems()[0].find("must be below horizon_s"), std::string::npos);
}

TEST(SessionOptionsTest, AWorkshopsBadSectionNamesTheFileAndKeys) {
  track::WorkshopConfig config = lineWorkshop();
  config.session.horizon_s = -5.0;
  config.session.late_tolerance_s = 0.0;
  try {
    sessionOptions(config);
    FAIL() << "no ConfigError";
  } catch (const common::ConfigError& error) {
    EXPECT_EQ(error.file(), "workshops/line.yaml");
    ASSERT_EQ(error.problems().size(), 2u);
    EXPECT_EQ(error.problems()[0].key_path, "session.horizon_s");
    EXPECT_EQ(error.problems()[1].key_path, "session.late_tolerance_s");
    EXPECT_NE(std::string(error.what()).find("workshops/line.yaml"), std::string::npos);
  }
  config.session.horizon_s = 40.0;
  config.session.late_tolerance_s = 1.0;
  const SessionOptions o = sessionOptions(config);
  EXPECT_EQ(o.horizon_s, 40.0);
  EXPECT_EQ(o.rollPeriod(), 20.0);
}

TEST(SessionOptionsTest, TheCommandLineOverridesTheFile) {
  track::WorkshopConfig config = lineWorkshop();
  config.session.horizon_s = 60.0;
  config.session.late_tolerance_s = 3.0;
  config.session.call_deadline_s = 0.5;
  track::SessionSettings command_line;
  command_line.horizon_s = 40.0;
  command_line.late_tolerance_s = 1.0;
  command_line.ahead_tolerance_s = 5.0;
  const SessionOptions o = sessionOptions(config, {}, command_line);
  EXPECT_EQ(o.horizon_s, 40.0);          // both: the command line wins
  EXPECT_EQ(o.late_tolerance_s, 1.0);
  EXPECT_EQ(o.ahead_tolerance_s, 5.0);   // only on the command line
  EXPECT_EQ(o.call_deadline_s, 0.5);     // only in the file
  EXPECT_EQ(o.planner_time_limit_s, common::kInfiniteTime);  // neither: the default
}

TEST(SessionOptionsTest, AProblemPointsAtTheFileLineOrTheCommandLine) {
  track::WorkshopConfig config = lineWorkshop();
  config.session.roll_period_s = 30.0;  // fine with the file's horizon, not with the command line's
  config.session.horizon_s = 60.0;
  config.session.line_of = {{"roll_period_s", 14}, {"horizon_s", 13}};
  track::SessionSettings command_line;
  command_line.horizon_s = 20.0;
  command_line.late_tolerance_s = std::nan("");
  try {
    sessionOptions(config, {}, command_line);
    FAIL() << "no ConfigError";
  } catch (const common::ConfigError& error) {
    ASSERT_EQ(error.problems().size(), 2u) << error.what();
    EXPECT_EQ(error.problems()[0].key_path, "session.roll_period_s");
    EXPECT_EQ(error.problems()[0].line, 14);
    EXPECT_NE(error.problems()[0].message.find("must be below horizon_s (20)"), std::string::npos);
    EXPECT_EQ(error.problems()[1].key_path, "session.late_tolerance_s");
    EXPECT_EQ(error.problems()[1].line, 0);
    EXPECT_EQ(error.problems()[1].message, "must be finite and > 0, got nan (set on the command line)");
    EXPECT_NE(std::string(error.what()).find("workshops/line.yaml:14: session.roll_period_s: "),
              std::string::npos)
        << error.what();
  }
}

TEST(SessionOptionsTest, ASessionRefusesUnusableOptions) {
  SessionOptions o;
  o.horizon_s = 0.0;
  try {
    FleetSession session(lineWorkshop(), o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("[FleetSession] invalid options: horizon_s: must be > 0"),
              std::string::npos)
        << error.what();
  }
  o.horizon_s = 30.0;
  FleetSession session(lineWorkshop(), o);
  EXPECT_EQ(session.horizonEnd(), 30.0);  // an empty fleet's first window opens at 0
  EXPECT_EQ(session.nextRoll(), 15.0);
}

}  // namespace
}  // namespace rail_planner::session
