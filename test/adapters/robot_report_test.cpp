// RobotReport: what a robot says about itself, checked once for ROS and LCM.
#include <cmath>

#include <gtest/gtest.h>

#include "adapter_fixtures.hpp"
#include "rail_planner_adapters/robot_report.hpp"

namespace rail_planner_adapters {
namespace {

using test::smallWorkshop;

RobotReportFields lateOnSegment() {
  RobotReportFields fields;
  fields.robot = 7;
  fields.condition = wire::kConditionLate;
  fields.position.location = wire::kLocationOnSegment;
  fields.position.segment_from = 10;
  fields.position.segment_to = 20;
  fields.position.offset_m = 4.0;
  fields.speed_mps = 0.8;
  fields.delay_s = 6.5;
  fields.time = 42.25;
  return fields;
}

TEST(RobotReportTest, EveryConditionRoundTrips) {
  const auto map = smallWorkshop().track;
  const std::vector<std::pair<int, RobotCondition>> conditions = {{wire::kConditionOk, RobotCondition::Ok},
                                                                   {wire::kConditionFault, RobotCondition::Fault},
                                                                   {wire::kConditionCleared, RobotCondition::Cleared},
                                                                   {wire::kConditionLate, RobotCondition::Late}};
  for (const auto& [code, condition] : conditions) {
    RobotReportFields fields = lateOnSegment();
    fields.condition = code;
    if (condition != RobotCondition::Late) fields.delay_s = 0.0;
    const auto report = toRobotReport(fields, map);
    ASSERT_TRUE(report) << report.error();
    EXPECT_EQ(report->condition, condition);
    EXPECT_EQ(report->robot, 7);
    EXPECT_EQ(report->position.segment, map.findSegment(0, 1).value());
    EXPECT_DOUBLE_EQ(report->speed_mps, 0.8);
    EXPECT_DOUBLE_EQ(report->time, 42.25);
    const auto back = toFields(*report, map);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->condition, code);
    EXPECT_EQ(toRobotReport(*back, map).value(), report.value());
  }
  EXPECT_STREQ(toString(RobotCondition::Cleared), "cleared");
}

TEST(RobotReportTest, RejectsBadNumbersNamingTheRobot) {
  const auto map = smallWorkshop().track;
  const auto with = [](auto change) {
    RobotReportFields fields = lateOnSegment();
    change(fields);
    return fields;
  };
  const std::vector<std::pair<RobotReportFields, std::string>> cases = {
      {with([](auto& f) { f.condition = 9; }), "status 9 is not a status code"},
      {with([](auto& f) { f.speed_mps = -1.0; }), "speed_mps -1"},
      {with([](auto& f) { f.speed_mps = std::nan(""); }), "speed_mps nan"},
      {with([](auto& f) { f.delay_s = INFINITY; }), "delay_s inf"},
      {with([](auto& f) { f.condition = wire::kConditionOk; }), "delay_s 6.5 on a report that is not LATE (it is ok)"},
      {with([](auto& f) { f.time = -3.0; }), "stamp is 3 s before the plan epoch"},
      {with([](auto& f) { f.time = std::nan(""); }), "stamp is not finite"},
      {with([](auto& f) { f.position.segment_to = 30; }), "no segment joins stations 10 and 30"},
  };
  for (const auto& [fields, expected] : cases) {
    const auto report = toRobotReport(fields, map);
    ASSERT_FALSE(report) << expected;
    EXPECT_EQ(report.error().rfind("robot 7: ", 0), 0u) << report.error();
    EXPECT_NE(report.error().find(expected), std::string::npos) << report.error();
  }
  RobotReport bad;
  bad.robot = 3;
  bad.speed_mps = -2.0;
  EXPECT_NE(toFields(bad, map).error().find("robot 3: speed_mps -2"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner_adapters
