#include "rail_planner/track/oht_layout.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "rail_planner/track/workshop_loader.hpp"
#include "rail_planner/track/workshop_writer.hpp"

namespace rail_planner::track {
namespace {

/// Stations reached from `root` driving each segment only its allowed way
/// (`reverse`: against it, i.e. the stations that reach `root`). Read from the
/// segments themselves, not from the map's adjacency flags.
std::vector<char> directedReach(const TrackMap& map, common::StationIndex root, bool reverse) {
  std::vector<std::vector<common::StationIndex>> out(map.stationCount());
  for (const Segment& s : map.segments()) {
    const bool forward_only = s.direction == SegmentDirection::Forward;
    if (!reverse || !forward_only) out[s.a].push_back(s.b);
    if (reverse || !forward_only) out[s.b].push_back(s.a);
  }
  std::vector<char> seen(map.stationCount(), 0);
  std::vector<common::StationIndex> stack{root};
  seen[root] = 1;
  while (!stack.empty()) {
    const common::StationIndex s = stack.back();
    stack.pop_back();
    for (const common::StationIndex next : out[s]) {
      if (seen[next] == 0) {
        seen[next] = 1;
        stack.push_back(next);
      }
    }
  }
  return seen;
}

/// Every station reaches every other: all reach station 0 and station 0 reaches all.
std::size_t stationsNotStronglyConnected(const TrackMap& map) {
  const std::vector<char> from = directedReach(map, 0, false);
  const std::vector<char> to = directedReach(map, 0, true);
  std::size_t missing = 0;
  for (std::size_t i = 0; i < map.stationCount(); ++i) missing += (from[i] == 0 || to[i] == 0) ? 1 : 0;
  return missing;
}

TEST(OhtLayoutTest, StronglyConnectedForEverySeedTried) {
  for (const int bays : {1, 2, 3, 8, 13}) {
    for (const int tools : {1, 2, 7, 40}) {
      for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const WorkshopConfig config = generateOhtLayout({bays, tools, seed, 0});
        EXPECT_EQ(stationsNotStronglyConnected(config.track), 0u)
            << "bays " << bays << " tools " << tools << " seed " << seed;
      }
    }
  }
}

TEST(OhtLayoutTest, StronglyConnectedAtFabScale) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const WorkshopConfig config = generateOhtLayout({64, 102, seed, 0});
    EXPECT_GE(config.track.stationCount(), 20000u);
    EXPECT_EQ(stationsNotStronglyConnected(config.track), 0u) << "seed " << seed;
  }
}

TEST(OhtLayoutTest, SizesAsAskedAndEverySegmentOneWay) {
  for (const auto& [bays, tools] : {std::pair{8, 40}, std::pair{64, 102}, std::pair{5, 3}}) {
    const OhtLayoutOptions options{bays, tools, 7, 0};
    const WorkshopConfig config = generateOhtLayout(options);
    const TrackMap& map = config.track;
    EXPECT_EQ(map.stationCount(), ohtStationCount(options));
    std::size_t ports = 0, stockers = 0;
    for (const Station& s : map.stations()) {
      ports += s.kind == StationKind::Workstation ? 1 : 0;
      stockers += s.kind == StationKind::MaterialStation ? 1 : 0;
    }
    EXPECT_EQ(ports, static_cast<std::size_t>(bays * tools));
    EXPECT_EQ(stockers, static_cast<std::size_t>(bays));
    EXPECT_EQ(map.oneWayCount(), map.segmentCount());
    EXPECT_TRUE(map.check(config.kinematics).empty());
    // A tool port or stocker is a siding: one way in, one way out.
    for (common::StationIndex i = 0; i < map.stationCount(); ++i) {
      if (map.station(i).kind == StationKind::Junction) continue;
      ASSERT_EQ(map.neighbours(i).size(), 2u);
      int drivable = 0;
      for (const Adjacent& next : map.neighbours(i)) drivable += next.drivable ? 1 : 0;
      EXPECT_EQ(drivable, 1);
    }
  }
  // The benchmarks' sizes: about 1,000 and about 20,000 stations.
  EXPECT_EQ(ohtStationCount({8, 40, 1, 0}), 1064u);
  EXPECT_EQ(ohtStationCount({64, 102, 1, 0}), 20360u);
}

TEST(OhtLayoutTest, DeterministicForASeedAndSeedsDiffer) {
  const std::string a = workshopYaml(generateOhtLayout({8, 10, 42, 20}));
  const std::string b = workshopYaml(generateOhtLayout({8, 10, 42, 20}));
  const std::string c = workshopYaml(generateOhtLayout({8, 10, 43, 20}));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(OhtLayoutTest, FleetOnDistinctToolPorts) {
  const WorkshopConfig config = generateOhtLayout({6, 10, 3, 60});
  ASSERT_EQ(config.fleet.size(), 60u);
  std::set<common::StationId> homes;
  for (const RobotSpec& robot : config.fleet) {
    EXPECT_TRUE(homes.insert(robot.home).second) << "robot " << robot.id;
    EXPECT_EQ(config.track.station(config.track.indexOf(robot.home)).kind, StationKind::Workstation);
  }
}

TEST(OhtLayoutTest, WrittenYamlLoadsBackTheSameMap) {
  const WorkshopConfig config = generateOhtLayout({4, 6, 5, 10});
  const WorkshopConfig loaded = parseWorkshopConfig(workshopYaml(config, "a comment\n\nline 3"), "gen.yaml");
  ASSERT_EQ(loaded.track.stationCount(), config.track.stationCount());
  ASSERT_EQ(loaded.track.segmentCount(), config.track.segmentCount());
  for (std::size_t i = 0; i < config.track.segmentCount(); ++i) {
    const Segment& x = config.track.segments()[i];
    const Segment& y = loaded.track.segments()[i];
    EXPECT_EQ(loaded.track.station(y.a).id, config.track.station(x.a).id);
    EXPECT_EQ(loaded.track.station(y.b).id, config.track.station(x.b).id);
    EXPECT_DOUBLE_EQ(y.length_m, x.length_m);
    EXPECT_EQ(y.direction, x.direction);
  }
  for (std::size_t i = 0; i < config.track.stationCount(); ++i) {
    EXPECT_EQ(loaded.track.stations()[i].name, config.track.stations()[i].name);
    EXPECT_EQ(loaded.track.stations()[i].kind, config.track.stations()[i].kind);
  }
  ASSERT_EQ(loaded.fleet.size(), 10u);
  EXPECT_EQ(loaded.fleet[3].home, config.fleet[3].home);
  EXPECT_EQ(loaded.fleet[3].priority, config.fleet[3].priority);
  EXPECT_DOUBLE_EQ(loaded.kinematics.robot_length_m, config.kinematics.robot_length_m);
}

TEST(OhtLayoutTest, BadOptionsNameTheOption) {
  const auto first = [](const OhtLayoutOptions& o) {
    const auto problems = ohtLayoutProblems(o);
    return problems.empty() ? std::string() : problems.front();
  };
  EXPECT_NE(first({0, 5, 1, 0}).find("--bays"), std::string::npos);
  EXPECT_NE(first({4, 0, 1, 0}).find("--tools-per-bay"), std::string::npos);
  EXPECT_NE(first({4, 5, 1, 21}).find("--robots"), std::string::npos);
  EXPECT_NE(first({4, 5, 1, -1}).find("--robots"), std::string::npos);
  EXPECT_NE(first({1000, 10000, 1, 0}).find("stations"), std::string::npos);
  EXPECT_TRUE(ohtLayoutProblems({4, 5, 1, 20}).empty());
  EXPECT_THROW(generateOhtLayout({0, 5, 1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::track
