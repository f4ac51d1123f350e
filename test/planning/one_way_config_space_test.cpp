// One-way segments in the config-space solver (PIBT and LaCAM): a robot steps
// only the way a segment allows (a direct check of every step, sharing nothing
// with the solver) and the timed plan passes the validator (no wrong_way), on
// a one-way ring, random one-way tracks and generated OHT fabs.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "config_space_test_support.hpp"
#include "fixtures/one_way_fixtures.hpp"
#include "fixtures/track_fixtures.hpp"
#include "planning/planning_test_support.hpp"
#include "rail_planner/planning/config_space_fleet.hpp"
#include "rail_planner/planning/config_space_solver.hpp"
#include "rail_planner/track/oht_layout.hpp"

namespace rail_planner::planning {
namespace {

using common::StationIndex;
using track::SegmentDirection;

ConfigSpaceOptions options(ConfigSpaceAlgorithm algorithm, std::uint64_t seed) {
  ConfigSpaceOptions o;
  o.algorithm = algorithm;
  o.seed = seed;
  o.time_limit_s = 60.0;
  return o;
}

/// Steps against a one-way segment, read from the segments themselves.
std::vector<std::string> wrongWaySteps(const track::TrackMap& map, const StepPlan& plan) {
  std::vector<std::string> problems;
  for (std::size_t t = 1; t < plan.configurations.size(); ++t) {
    for (std::size_t i = 0; i < plan.configurations[t].size(); ++i) {
      const StationIndex a = plan.configurations[t - 1][i];
      const StationIndex b = plan.configurations[t][i];
      if (a == b) continue;
      const auto segment = map.findSegment(a, b);
      if (segment && map.segment(*segment).direction == SegmentDirection::Forward &&
          map.segment(*segment).a != a) {
        problems.push_back("robot " + std::to_string(i) + " against the direction at step " +
                           std::to_string(t));
      }
    }
  }
  return problems;
}

/// The stations that reach `root` and that `root` reaches (its strong component).
std::vector<StationIndex> strongComponentOf(const track::TrackMap& map, StationIndex root) {
  std::vector<StationIndex> members;
  for (StationIndex s = 0; s < map.stationCount(); ++s) {
    if (s == root || (rail_planner::test::reachableOneWay(map, root, s) &&
                      rail_planner::test::reachableOneWay(map, s, root))) {
      members.push_back(s);
    }
  }
  return members;
}

std::vector<Request> requestsOn(std::mt19937& random, std::vector<StationIndex> cells, std::size_t count) {
  std::shuffle(cells.begin(), cells.end(), random);
  std::vector<StationIndex> starts(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(count));
  std::shuffle(cells.begin(), cells.end(), random);
  std::vector<Request> requests;
  for (std::size_t i = 0; i < count; ++i) {
    Request r;
    r.robot = static_cast<common::RobotId>(i + 1);
    r.start = starts[i];
    r.goal = cells[i];
    requests.push_back(r);
  }
  return requests;
}

/// Plans with the config-space solver; when solved, checks every step and the timed plan.
bool planAndCheck(const track::TrackMap& map, const std::vector<Request>& requests,
                  const ConfigSpaceOptions& o, const std::string& where) {
  const auto kinematics = test::railKinematics();
  ConfigSpaceResult search;
  const FleetPlan plan = planFleetInConfigSpace(map, kinematics, requests, o, &search);
  test::expectConflictFree(map, kinematics, plan.itineraries());  // includes wrong_way
  for (const auto& itinerary : plan.itineraries()) {
    const auto route = itinerary.route();
    EXPECT_EQ(rail_planner::test::firstWrongWayStep(map, route), route.size())
        << where << ": robot " << itinerary.robot << " drives against a one-way segment";
  }
  if (search.status != ConfigSpaceStatus::Solved) return false;
  const auto problems = wrongWaySteps(map, search.plan);
  EXPECT_TRUE(problems.empty()) << where << ": " << problems.front();
  std::vector<StationIndex> starts, goals;
  for (const Request& r : requests) {
    starts.push_back(r.start);
    goals.push_back(r.goal);
  }
  const auto rules = test::stepRuleViolations(map, search.plan, starts, goals);
  EXPECT_TRUE(rules.empty()) << where << ": " << rules.front();
  return true;
}

TEST(OneWayConfigSpaceTest, TheLongWayRoundOnAOneWayRing) {
  // 1 → 2 is one-way 2 → 1: robot 1 goes 1, 4, 3, 2; robot 2 the short way back.
  track::TrackMap map;
  const double xy[4][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  for (int i = 0; i < 4; ++i) test::addStation(map, i + 1, xy[i][0], xy[i][1]);
  map.addSegment(1, 0, std::nullopt, SegmentDirection::Forward);
  map.addSegment(2, 1, std::nullopt, SegmentDirection::Forward);
  map.addSegment(3, 2, std::nullopt, SegmentDirection::Forward);
  map.addSegment(3, 0);
  for (const auto algorithm : {ConfigSpaceAlgorithm::Lacam, ConfigSpaceAlgorithm::Pibt}) {
    Request r;
    r.robot = 1;
    r.start = 0;
    r.goal = 1;
    ConfigSpaceResult search;
    const FleetPlan plan = planFleetInConfigSpace(map, test::railKinematics(), {r}, options(algorithm, 1), &search);
    ASSERT_EQ(search.status, ConfigSpaceStatus::Solved) << search.message;
    EXPECT_EQ(plan.itineraries().front().route(), (std::vector<StationIndex>{0, 3, 2, 1}));
    test::expectConflictFree(map, test::railKinematics(), plan.itineraries());
  }
  // Against the direction with no way round: no solution, the robot named.
  track::TrackMap line;
  for (int i = 0; i < 3; ++i) test::addStation(line, i + 1, 5.0 * i, 0.0);
  line.addSegment(0, 1, std::nullopt, SegmentDirection::Forward);
  line.addSegment(1, 2);
  const ConfigSpaceResult cut = ConfigSpaceSolver(line).solve({2}, {0}, options(ConfigSpaceAlgorithm::Lacam, 1));
  EXPECT_EQ(cut.status, ConfigSpaceStatus::NoSolution);
  EXPECT_NE(cut.message.find("robot 0 cannot reach its goal"), std::string::npos) << cut.message;
}

TEST(OneWayConfigSpaceTest, RandomOneWayTracksNeverAgainstTheDirection) {
  std::size_t lacam_solved = 0, lacam_tried = 0, pibt_solved = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    std::mt19937 random(seed * 7 + 1);
    const auto base = rail_planner::test::randomLatticeTrack(seed, 7, 8, 0.6);
    const auto map = rail_planner::test::withRandomOneWays(base, random, seed % 2 == 0 ? 0.25 : 0.5);
    // Robots inside one strong component: every goal reachable from every start.
    std::vector<StationIndex> cells;
    for (StationIndex root = 0; root < map.stationCount() && cells.size() < map.stationCount() / 2; root += 7) {
      auto component = strongComponentOf(map, root);
      if (component.size() > cells.size()) cells = std::move(component);
    }
    if (cells.size() < 8) continue;
    const std::size_t count = std::min<std::size_t>(cells.size() / 3, 4 + seed % 6);
    const auto requests = requestsOn(random, cells, count);
    const std::string where = "seed " + std::to_string(seed);
    ++lacam_tried;
    lacam_solved += planAndCheck(map, requests, options(ConfigSpaceAlgorithm::Lacam, seed), where + " lacam") ? 1 : 0;
    pibt_solved += planAndCheck(map, requests, options(ConfigSpaceAlgorithm::Pibt, seed), where + " pibt") ? 1 : 0;
  }
  EXPECT_GE(lacam_tried, 8u);
  // LaCAM searches the configurations exhaustively: each of these is solvable
  // or its search says so; most are solved.
  EXPECT_GE(lacam_solved * 4, lacam_tried * 3);
  EXPECT_GE(lacam_solved, pibt_solved);
}

TEST(OneWayConfigSpaceTest, GeneratedOhtFabsAreSolvedWithTheDirection) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const track::WorkshopConfig fab = track::generateOhtLayout({4, 8, seed, 0});
    std::mt19937 random(static_cast<std::uint32_t>(seed));
    // Starts and goals on the sidings (tool ports, stockers), where a parked
    // robot leaves the loop free: a robot parked on a one-way loop cuts it.
    std::vector<StationIndex> cells;
    for (StationIndex s = 0; s < fab.track.stationCount(); ++s) {
      if (fab.track.station(s).kind != track::StationKind::Junction) cells.push_back(s);
    }
    const auto requests = requestsOn(random, cells, 30);
    EXPECT_TRUE(planAndCheck(fab.track, requests, options(ConfigSpaceAlgorithm::Lacam, seed),
                             "oht seed " + std::to_string(seed)));
  }
}

}  // namespace
}  // namespace rail_planner::planning
