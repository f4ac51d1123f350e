// The shipped scenarios as regression tests: the paper's effects on our map.
#include "rail_planner/coordination/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "rail_planner/validation/validator.hpp"
#include "test_helpers.hpp"

namespace rail_planner::coordination {
namespace {

using rail_planner::test::configFile;

struct Played {
  track::WorkshopConfig config;
  Scenario scenario;
  std::unique_ptr<Coordinator> coordinator;
  CoordinationReport report;
  std::vector<EventResult> events;
};

Played play(const std::string& name) {
  Played p;
  p.config = track::loadWorkshopConfig(configFile("workshop_demo.yaml"));
  p.scenario = loadScenario(configFile("scenarios/" + name + ".yaml"));
  p.coordinator = std::make_unique<Coordinator>(p.config.track, p.config.kinematics);
  p.report = p.coordinator->coordinate(scenarioRequests(p.scenario, p.config.track));
  return p;
}

void expectConflictFree(const Played& p) {
  const auto plans = p.coordinator->itineraries();
  const auto report = validation::validate(p.config.track, p.config.kinematics, plans,
                                           p.coordinator->closures());
  EXPECT_TRUE(report.ok()) << report.summary() << "\n"
                           << (report.ok() ? "" : report.violations[0].describe(p.config.track));
  EXPECT_TRUE(ConflictDetector(p.config.track, p.config.kinematics)
                  .detect(plans, p.coordinator->closures())
                  .empty());
}

/// The rule: the chosen strategy is the one that arrives earlier (ties: shorter distance).
void expectEarlierChosen(const Decision& d) {
  if (d.delay_waiting.feasible && d.replanning.feasible) {
    const double dw = d.delay_waiting.arrival;
    const double rp = d.replanning.arrival;
    if (std::abs(dw - rp) <= 1e-6) {
      EXPECT_EQ(d.chosen, d.replanning.distance_m < d.delay_waiting.distance_m - 1e-9
                              ? Strategy::Replanning
                              : Strategy::DelayWaiting);
    } else {
      EXPECT_EQ(d.chosen, rp < dw ? Strategy::Replanning : Strategy::DelayWaiting)
          << "robot " << d.robot << ": delay " << dw << " s, replan " << rp << " s";
    }
    // The percentages the report prints follow from the times and distances.
    const auto c = compareStrategies(d);
    EXPECT_NEAR(c.delay_time_pct, 100.0 * (d.delay_waiting.travel_time / d.initial.travel_time - 1.0), 1e-9);
    EXPECT_NEAR(c.replan_time_pct, 100.0 * (d.replanning.travel_time / d.initial.travel_time - 1.0), 1e-9);
    EXPECT_NEAR(c.replan_distance_pct, 100.0 * (d.replanning.distance_m / d.initial.distance_m - 1.0), 1e-9);
    const double chosen = d.chosen == Strategy::Replanning ? d.replanning.travel_time : d.delay_waiting.travel_time;
    const double other = d.chosen == Strategy::Replanning ? d.delay_waiting.travel_time : d.replanning.travel_time;
    EXPECT_NEAR(c.saving_pct, 100.0 * (other - chosen) / other, 1e-9);
    EXPECT_GE(c.saving_pct, -1e-9);
  } else if (d.delay_waiting.feasible) {
    EXPECT_EQ(d.chosen, Strategy::DelayWaiting);
  } else if (d.replanning.feasible) {
    EXPECT_EQ(d.chosen, Strategy::Replanning);
  } else {
    EXPECT_EQ(d.chosen, Strategy::Hold);
  }
  // Delay waiting keeps the route and only adds waiting.
  if (d.delay_waiting.feasible) {
    EXPECT_EQ(d.delay_waiting.route, d.initial.route);
    EXPECT_NEAR(d.delay_waiting.travel_time - d.initial.travel_time,
                d.delay_waiting.waiting - d.initial.waiting, 1e-6);
  }
}

/// The highest-priority robot keeps its classic route and times.
void expectTopUnchanged(const Played& p) {
  const auto& before = p.report.before.front();
  const auto& after = p.report.after.front();
  ASSERT_EQ(p.coordinator->request(before.robot).priority, 1);
  EXPECT_EQ(after.route(), before.route());
  ASSERT_EQ(after.visits.size(), before.visits.size());
  for (std::size_t i = 0; i < before.visits.size(); ++i) {
    EXPECT_EQ(after.visits[i].t_in, before.visits[i].t_in);
    EXPECT_EQ(after.visits[i].t_out, before.visits[i].t_out);
  }
  EXPECT_EQ(p.report.strategy.at(before.robot), Strategy::Initial);
}

TEST(ScenarioTest, PaperThreeRobots) {
  const Played p = play("paper_three_robots");
  ASSERT_EQ(p.report.before.size(), 3u);
  EXPECT_GT(p.report.conflicts_before.size(), 0u);
  EXPECT_TRUE(p.report.conflicts_after.empty());
  expectConflictFree(p);
  expectTopUnchanged(p);
  // Both lower robots had to adjust, and pay extra time (Table 5 / Fig. 9).
  ASSERT_EQ(p.report.decisions.size(), 2u);
  for (const Decision& d : p.report.decisions) {
    EXPECT_NE(d.robot, 1);
    expectEarlierChosen(d);
    EXPECT_GT(p.coordinator->itinerary(d.robot).travel_time, d.initial.travel_time);
  }
  // Each lower robot pays the least extra time of its two options.
  for (const Decision& d : p.report.decisions) {
    const double best = std::min(d.delay_waiting.feasible ? d.delay_waiting.arrival : 1e18,
                                 d.replanning.feasible ? d.replanning.arrival : 1e18);
    EXPECT_DOUBLE_EQ(p.coordinator->itinerary(d.robot).arrival, best);
  }
}

TEST(ScenarioTest, HeadOnCorridorComparesBothStrategies) {
  const Played p = play("head_on_corridor");
  ASSERT_EQ(p.report.before.size(), 2u);
  EXPECT_GT(p.report.conflicts_before.size(), 0u);
  const auto kinds = countByKind(p.report.conflicts_before);
  EXPECT_GT(kinds[static_cast<std::size_t>(ConflictKind::OppositeDirection)], 0u);
  expectConflictFree(p);
  expectTopUnchanged(p);
  ASSERT_EQ(p.report.decisions.size(), 1u);
  const Decision& d = p.report.decisions[0];
  EXPECT_EQ(d.robot, 6);
  // Table 7: both strategies feasible and meaningfully different.
  ASSERT_TRUE(d.delay_waiting.feasible) << d.delay_waiting.reason;
  ASSERT_TRUE(d.replanning.feasible) << d.replanning.reason;
  EXPECT_NE(d.replanning.route, d.delay_waiting.route);
  EXPECT_GT(std::abs(d.replanning.arrival - d.delay_waiting.arrival), 10.0);
  EXPECT_GT(d.delay_waiting.waiting, 10.0);
  expectEarlierChosen(d);
  const auto& chosen = d.chosen == Strategy::Replanning ? d.replanning : d.delay_waiting;
  EXPECT_EQ(p.coordinator->itinerary(6).route(), chosen.route);
  EXPECT_DOUBLE_EQ(p.coordinator->itinerary(6).arrival, chosen.arrival);
}

TEST(ScenarioTest, FaultOnASegmentOthersNeed) {
  Played p = play("fault");
  EXPECT_GT(p.report.conflicts_before.size(), 0u);
  expectConflictFree(p);
  expectTopUnchanged(p);
  for (const Decision& d : p.report.decisions) expectEarlierChosen(d);
  ASSERT_EQ(p.scenario.events.size(), 2u);
  // The fault.
  const auto before = p.coordinator->itineraries();
  const EventResult fault = applyScenarioEvent(*p.coordinator, p.scenario, p.scenario.events[0]);
  EXPECT_GT(fault.conflicts_before.size(), 0u);
  EXPECT_TRUE(fault.conflicts_after.empty());
  EXPECT_EQ(p.coordinator->status(3), RobotStatus::Faulted);
  EXPECT_EQ(p.coordinator->priority(3), 0);
  ASSERT_FALSE(p.coordinator->closures().empty());
  EXPECT_EQ(p.coordinator->closures().front().resource, timing::Closure::Resource::Segment);
  expectConflictFree(p);
  const auto replanned = fault.replanned();
  EXPECT_GE(replanned.size(), 1u);
  for (const auto& change : fault.changes) {
    if (change.decision) {
      expectEarlierChosen(*change.decision);
      // The closure has no end: waiting cannot resolve it.
      EXPECT_FALSE(change.decision->delay_waiting.feasible);
    }
  }
  // Robots the fault does not touch keep their itineraries bit for bit.
  for (const auto& it : before) {
    const bool changed = std::any_of(fault.changes.begin(), fault.changes.end(),
                                     [&](const RobotChange& c) { return c.robot == it.robot; });
    if (changed) continue;
    const auto& now = p.coordinator->itinerary(it.robot);
    ASSERT_EQ(now.visits.size(), it.visits.size());
    for (std::size_t i = 0; i < it.visits.size(); ++i) {
      EXPECT_EQ(now.visits[i].t_in, it.visits[i].t_in);
      EXPECT_EQ(now.visits[i].t_out, it.visits[i].t_out);
      EXPECT_EQ(now.visits[i].station, it.visits[i].station);
    }
  }
  // The fault cleared: it drives on to its target.
  const EventResult cleared = applyScenarioEvent(*p.coordinator, p.scenario, p.scenario.events[1]);
  EXPECT_TRUE(cleared.conflicts_after.empty());
  EXPECT_EQ(p.coordinator->status(3), RobotStatus::Planned);
  EXPECT_EQ(p.coordinator->itinerary(3).goal(), p.coordinator->request(3).goal);
  expectConflictFree(p);
}

TEST(ScenarioLoaderTest, ReadsRobotsAndEvents) {
  const auto s = parseScenario(R"(
name: demo
robots:
  - {id: 1, priority: 1, start: 10, target: 20}
  - {id: 2, priority: 2, start: 11, target: 21, release: 3.5, name: second}
events:
  - {type: late, robot: 1, station: 15, delay: 7.5}
  - {type: fault, robot: 2, at: 20}
  - {type: clear, robot: 2, at: 30}
  - {type: request, robot: 3, priority: 3, start: 12, target: 22, at: 31}
  - {type: remove, robot: 1, at: 40}
)",
                               "demo.yaml");
  EXPECT_EQ(s.name, "demo");
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[1].name, "second");
  EXPECT_DOUBLE_EQ(s.robots[1].release, 3.5);
  EXPECT_EQ(s.robots[0].name, "r1");
  ASSERT_EQ(s.events.size(), 5u);
  EXPECT_EQ(s.events[0].type, ScenarioEvent::Type::Late);
  EXPECT_FALSE(s.events[0].at.has_value());
  EXPECT_DOUBLE_EQ(s.events[0].delay, 7.5);
  EXPECT_EQ(s.events[3].request.start, 12);
  EXPECT_EQ(s.events[4].type, ScenarioEvent::Type::Remove);
}

TEST(ScenarioLoaderTest, ReportsEveryProblemWithItsLine) {
  try {
    parseScenario(R"(robots:
  - {id: 1, priority: 0, start: 10, target: 20}
  - {id: 1, priority: 2, start: 10, target: 21, colour: red}
  - {id: 3, priority: 2, target: 21}
events:
  - {type: fault, robot: 9, at: 5}
  - {type: clear, robot: 1, at: 4}
  - {type: explode, robot: 1}
)",
                  "bad.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const common::ConfigError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("bad.yaml:2"), std::string::npos) << text;
    EXPECT_NE(text.find("robots[0].priority: must be >= 1"), std::string::npos) << text;
    EXPECT_NE(text.find("robots[1].colour: unknown key"), std::string::npos) << text;
    EXPECT_NE(text.find("robots[2].start: missing required key"), std::string::npos) << text;
    EXPECT_NE(text.find("events[0].robot: robot 9 is not in the scenario"), std::string::npos) << text;
    EXPECT_NE(text.find("events[1].at: events must not go back in time"), std::string::npos) << text;
    EXPECT_NE(text.find("events[1].robot: robot 1 has no fault to clear"), std::string::npos) << text;
    EXPECT_NE(text.find("events[2].type: unknown event type 'explode'"), std::string::npos) << text;
  }
}

TEST(ScenarioLoaderTest, UnknownStationsAreConfigErrors) {
  const auto config = track::loadWorkshopConfig(configFile("workshop_demo.yaml"));
  const auto s = parseScenario("robots:\n  - {id: 1, priority: 1, start: 1, target: 579}\n", "s.yaml");
  try {
    scenarioRequests(s, config.track);
    FAIL() << "expected a ConfigError";
  } catch (const common::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("robots[0].start: station 1 is not on the map"),
              std::string::npos)
        << error.what();
  }
}

TEST(ScenarioLoaderTest, EveryShippedScenarioLoadsOnTheDemoMap) {
  const auto config = track::loadWorkshopConfig(configFile("workshop_demo.yaml"));
  for (const char* name : {"paper_three_robots", "head_on_corridor", "fault"}) {
    const auto s = loadScenario(configFile(std::string("scenarios/") + name + ".yaml"));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(scenarioRequests(s, config.track).empty());
  }
}

}  // namespace
}  // namespace rail_planner::coordination
