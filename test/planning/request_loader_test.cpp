#include "rail_planner/planning/request_loader.hpp"

#include <gtest/gtest.h>

#include <string>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "test_helpers.hpp"

namespace rail_planner::planning {
namespace {

const track::WorkshopConfig& demo() {
  static const track::WorkshopConfig config =
      track::loadWorkshopConfig(rail_planner::test::configFile("workshop_demo.yaml"));
  return config;
}

/// The problems of a requests text, or an empty list when it loads.
std::vector<common::ConfigProblem> problemsOf(const std::string& text,
                                              const track::WorkshopConfig& config = demo()) {
  try {
    parseFleetRequests(text, "requests.yaml", config);
  } catch (const common::ConfigError& error) {
    return error.problems();
  }
  return {};
}

TEST(RequestLoaderTest, LoadsTheShippedExample) {
  const auto requests =
      loadFleetRequests(rail_planner::test::configFile("requests/demo_requests.yaml"), demo());
  ASSERT_EQ(requests.size(), 6u);
  const auto& map = demo().track;
  // Robot 1 takes its home (339) and priority (1) from the fleet.
  EXPECT_EQ(requests[0].robot, 1);
  EXPECT_EQ(requests[0].priority, 1);
  EXPECT_EQ(map.station(requests[0].start).id, 339);
  EXPECT_EQ(map.station(requests[0].goal).id, 1065);
  EXPECT_DOUBLE_EQ(requests[0].release_time, 0.0);
  EXPECT_EQ(requests[0].deadline, common::kInfiniteTime);
  EXPECT_EQ(requests[3].priority, 4);
  EXPECT_DOUBLE_EQ(requests[3].release_time, 5.0);
  EXPECT_DOUBLE_EQ(requests[5].deadline, 300.0);
}

TEST(RequestLoaderTest, ReportsEveryProblemWithItsKeyAndLine) {
  const std::string text =
      "requests:\n"
      "  - {robot: 1, goal: 1065, colour: red}\n"        // 2: unknown key
      "  - {robot: 2, goal: 99999}\n"                     // 3: unknown station
      "  - {robot: 2, goal: 180}\n"                       // 4: duplicate robot
      "  - {robot: 3, priority: 0, goal: 599}\n"          // 5: priority 0
      "  - {robot: 4, goal: 57, release_s: -1}\n"         // 6: negative release
      "  - {robot: 5, goal: 57, release_s: 10, deadline_s: 5}\n"  // 7: deadline before release
      "  - {robot: 6, start: 339, goal: 64}\n"            // 8: 339 is robot 1's home
      "  - {robot: 77, goal: 57}\n"                       // 9: not in the fleet
      "  - {goal: \"x\"}\n";                              // 10: no robot, goal not a number
  const auto problems = problemsOf(text);
  const auto has = [&](const std::string& key, int line, const std::string& part) {
    for (const auto& p : problems) {
      if (p.key_path == key && p.line == line && p.message.find(part) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("requests[0].colour", 2, "unknown key"));
  EXPECT_TRUE(has("requests[1].goal", 3, "no station 99999"));
  EXPECT_TRUE(has("requests[2].robot", 4, "duplicate robot 2"));
  EXPECT_TRUE(has("requests[3].priority", 5, "priority must be >= 1"));
  EXPECT_TRUE(has("requests[4].release_s", 6, ">= 0"));
  EXPECT_TRUE(has("requests[5].deadline_s", 7, "after release_s"));
  EXPECT_TRUE(has("requests[6].start", 8, "both start at station 339"));
  EXPECT_TRUE(has("requests[7].robot", 9, "not in the fleet"));
  EXPECT_TRUE(has("requests[8].robot", 10, "missing required key"));
  EXPECT_TRUE(has("requests[8].goal", 10, "expected a station id"));
  for (const auto& p : problems) {
    EXPECT_GT(p.line, 0) << p.key_path << ": " << p.message;
  }
  EXPECT_EQ(problems.size(), 10u);
}

TEST(RequestLoaderTest, StructuralProblems) {
  EXPECT_FALSE(problemsOf("{}\n").empty());                     // no requests key
  EXPECT_FALSE(problemsOf("requests: {robot: 1}\n").empty());   // not a list
  EXPECT_FALSE(problemsOf("requests: []\nextra: 1\n").empty()); // unknown top-level key
  EXPECT_FALSE(problemsOf("requests:\n  - [1, 2]\n").empty());  // item not a mapping
  EXPECT_TRUE(problemsOf("requests: []\n").empty());
  EXPECT_THROW(parseFleetRequests("requests: [\n", "bad.yaml", demo()), common::ConfigError);
  EXPECT_THROW(loadFleetRequests("/nonexistent/requests.yaml", demo()), common::ConfigError);
}

TEST(RequestLoaderTest, RobotsOutsideAFleetNeedPriorityAndStart) {
  track::WorkshopConfig no_fleet = demo();
  no_fleet.fleet.clear();
  const auto problems = problemsOf("requests:\n  - {robot: 9, goal: 57}\n", no_fleet);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].key_path, "requests[0].priority");
  EXPECT_EQ(problems[1].key_path, "requests[0].start");
  const auto requests = parseFleetRequests(
      "requests:\n  - {robot: 9, priority: 2, start: 339, goal: 57, release_s: 1.5}\n", "r.yaml",
      no_fleet);
  ASSERT_EQ(requests.size(), 1u);
  EXPECT_EQ(requests[0].priority, 2);
  EXPECT_DOUBLE_EQ(requests[0].release_time, 1.5);
}

}  // namespace
}  // namespace rail_planner::planning
