// The three YAML loaders (workshop, requests, scenarios) share one reader:
// the same strict rules, the same messages, file, key and line in each.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/coordination/scenario.hpp"
#include "rail_planner/planning/request_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "test_helpers.hpp"

namespace rail_planner {
namespace {

const track::WorkshopConfig& demo() {
  static const track::WorkshopConfig config =
      track::loadWorkshopConfig(test::configFile("workshop_demo.yaml"));
  return config;
}

/// The problems `parse` throws (none when it loads).
std::vector<common::ConfigProblem> problemsOf(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const common::ConfigError& error) {
    return error.problems();
  }
  return {};
}

std::vector<common::ConfigProblem> requestProblems(const std::string& yaml) {
  return problemsOf([&] { planning::parseFleetRequests(yaml, "r.yaml", demo()); });
}

std::vector<common::ConfigProblem> scenarioProblems(const std::string& yaml) {
  return problemsOf([&] { coordination::parseScenario(yaml, "s.yaml"); });
}

::testing::AssertionResult hasProblem(const std::vector<common::ConfigProblem>& problems,
                                      const std::string& key, int line, const std::string& text) {
  std::string all;
  for (const auto& p : problems) {
    if (p.key_path == key && p.line == line && p.message.find(text) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    all += "\n  " + std::to_string(p.line) + ": " + p.key_path + ": " + p.message;
  }
  return ::testing::AssertionFailure() << "no '" << text << "' at " << key << " line " << line
                                       << "; problems:" << all;
}

TEST(ConfigReaderTest, IntegersMustBeWholeAndUnquoted) {
  const auto requests = requestProblems(
      "requests:\n  - {robot: 1.5, goal: 1065}\n  - {robot: \"2\", goal: 180}\n");
  EXPECT_TRUE(hasProblem(requests, "requests[0].robot", 2, "expected an integer, got \"1.5\""));
  EXPECT_TRUE(hasProblem(requests, "requests[1].robot", 3, "expected an integer, got \"2\""));
  const auto scenario = scenarioProblems(
      "robots:\n  - {id: 1, priority: 1.5, start: \"10\", target: 0x14}\n");
  EXPECT_TRUE(hasProblem(scenario, "robots[0].priority", 2, "expected an integer, got \"1.5\""));
  EXPECT_TRUE(hasProblem(scenario, "robots[0].start", 2, "expected an integer, got \"10\""));
  EXPECT_EQ(scenario.size(), 2u);  // 0x14 is a YAML integer
}

TEST(ConfigReaderTest, NumbersMustBeFiniteAndUnquoted) {
  const auto scenario = scenarioProblems(
      "robots:\n  - {id: 1, priority: 1, start: 10, target: 20, release: \"3\"}\n"
      "events:\n  - {type: late, robot: 1, station: 10, delay: .nan}\n");
  EXPECT_TRUE(hasProblem(scenario, "robots[0].release", 2, "expected a number, got \"3\""));
  EXPECT_TRUE(hasProblem(scenario, "events[0].delay", 4, "expected a finite number"));
}

TEST(ConfigReaderTest, DuplicateKeysAreProblemsInEveryFile) {
  EXPECT_TRUE(hasProblem(requestProblems("requests:\n  - {robot: 1, goal: 1065, goal: 180}\n"),
                         "requests[0].goal", 2, "duplicate key (first on line 2)"));
  EXPECT_TRUE(hasProblem(scenarioProblems("robots: []\nrobots:\n  - {id: 1}\n"), "robots", 2,
                         "duplicate key (first on line 1)"));
}

TEST(ConfigReaderTest, UnknownKeysNameTheExpectedOnes) {
  EXPECT_TRUE(hasProblem(requestProblems("requests:\n  - {robot: 1, goal: 1065, colour: red}\n"),
                         "requests[0].colour", 2,
                         "unknown key (expected robot, goal; optional priority, start, release_s, "
                         "deadline_s)"));
  EXPECT_TRUE(hasProblem(
      scenarioProblems("robots:\n  - {id: 1, priority: 1, start: 10, target: 20}\n"
                       "events:\n  - {type: fault, robot: 1, at: 3, station: 9}\n"),
      "events[0].station", 4, "unknown key (expected type, robot, at)"));
}

// yaml-cpp 0.7.0 never returns from Load() on a stray ',' (jbeder/yaml-cpp#1040):
// each loader reads the document through the reader's guard.
TEST(ConfigReaderTest, AStrayCommaIsASyntaxErrorInEveryFile) {
  for (const auto& problems : {requestProblems("{requests: []}\n,"), scenarioProblems("{robots: []}\n,")}) {
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].line, 2);
    EXPECT_NE(problems[0].message.find("YAML error: unexpected ','"), std::string::npos)
        << problems[0].message;
  }
}

TEST(ConfigReaderTest, OneDocumentAndAMappingAtTheTop) {
  EXPECT_TRUE(hasProblem(requestProblems("requests: []\n---\nrequests: []\n"), "", 2,
                         "a second YAML document starts here"));
  EXPECT_TRUE(hasProblem(scenarioProblems("- 1\n"), "", 1, "expected a mapping, got a list"));
  EXPECT_TRUE(hasProblem(scenarioProblems(""), "", 1, "expected a mapping, got nothing"));
  EXPECT_TRUE(hasProblem(requestProblems("requests: [\n"), "", 2, "YAML error:"));
}

TEST(ConfigReaderTest, UnreadableFilesNameTheFile) {
  const auto requests = problemsOf(
      [] { planning::loadFleetRequests("/nonexistent/requests.yaml", demo()); });
  ASSERT_EQ(requests.size(), 1u);
  EXPECT_NE(requests[0].message.find("cannot open file"), std::string::npos);
  const auto scenario = problemsOf([] { coordination::loadScenario("/nonexistent/s.yaml"); });
  ASSERT_EQ(scenario.size(), 1u);
  EXPECT_NE(scenario[0].message.find("cannot open file"), std::string::npos);
}

}  // namespace
}  // namespace rail_planner
