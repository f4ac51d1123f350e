// The plan pipeline in the session: the shipped scenarios played through a
// session, whole plans and on a rolling horizon, and their files.
#include "rail_planner/session/scenario_run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <unistd.h>

#include "rail_planner/coordination/scenario.hpp"
#include "rail_planner/io/plan_json.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "test_helpers.hpp"

namespace rail_planner::session {
namespace {

class ScenarioRunTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ScenarioRunTest, PlaysCleanWholeAndWindowed) {
  const auto config = track::loadWorkshopConfig(rail_planner::test::configFile("workshop_demo.yaml"));
  const auto scenario =
      coordination::loadScenario(rail_planner::test::configFile(std::string("scenarios/") + GetParam() + ".yaml"));
  for (const double horizon : {common::kInfiniteTime, 30.0}) {
    SessionOptions options;
    options.bound_replanning_by_delay_waiting = false;
    options.horizon_s = horizon;
    FleetSession session(config, options);
    const ScenarioRun run = runScenario(session, scenario);
    const std::string where = std::string(GetParam()) + " horizon " + std::to_string(horizon);
    EXPECT_TRUE(run.ok()) << where << ": " << run.validation.summary();
    EXPECT_EQ(run.refused(), nullptr) << where;
    EXPECT_EQ(run.played.size(), scenario.events.size()) << where;
    EXPECT_FALSE(run.report.conflicts_before.empty()) << where;
    EXPECT_EQ(run.rolls > 0, std::isfinite(horizon)) << where;
    for (const auto& p : run.played) EXPECT_EQ(p.result.status, SessionStatus::Ok) << where;

    const auto dir = std::filesystem::temp_directory_path() /
                     ("rail_planner_scenario_run_" + std::to_string(::getpid()) + "_" + GetParam());
    const auto files = writeScenarioFiles(session, scenario, run, dir.string());
    EXPECT_EQ(files.size(), 5 + scenario.events.size()) << where;
    for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
    const auto plan = io::readPlanJson((dir / "plan.json").string(), session.map());
    std::vector<timing::Itinerary> itineraries;
    for (const auto& robot : plan.robots) itineraries.push_back(robot.itinerary);
    EXPECT_EQ(plan.robots.size(), session.coordinator().robots().size());
    std::filesystem::remove_all(dir);
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, ScenarioRunTest,
                         ::testing::Values("paper_three_robots", "head_on_corridor", "fault"));

TEST(ScenarioRunRefusalTest, AnEventTheSessionRefusesIsRecordedAndTheRestPlayed) {
  const auto config = track::loadWorkshopConfig(rail_planner::test::configFile("workshop_demo.yaml"));
  auto scenario = coordination::loadScenario(rail_planner::test::configFile("scenarios/fault.yaml"));
  // The fault's clear before the fault: there is nothing to clear yet.
  ASSERT_EQ(scenario.events.size(), 2u);
  auto clear = scenario.events[1];
  clear.at = 10.0;
  scenario.events.insert(scenario.events.begin(), clear);
  FleetSession session(config);
  const ScenarioRun run = runScenario(session, scenario);
  ASSERT_NE(run.refused(), nullptr);
  EXPECT_EQ(run.refused()->index, 0u);
  EXPECT_EQ(run.refused()->result.status, SessionStatus::Rejected);
  EXPECT_NE(run.refused()->result.message.find("not faulted"), std::string::npos);
  EXPECT_EQ(run.played[1].result.status, SessionStatus::Ok);
  EXPECT_EQ(run.played[2].result.status, SessionStatus::Ok);
  EXPECT_FALSE(run.ok());
  EXPECT_TRUE(run.validation.ok());
}

}  // namespace
}  // namespace rail_planner::session
