// Loads every workshop file shipped in config/ (the top level only: the
// folders below it, e.g. config/scenarios/, hold other formats with their own
// tests) and checks that the track is drivable under its kinematics.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/track/workshop_loader.hpp"
#include "test_helpers.hpp"

namespace rail_planner::track {
namespace {

std::vector<std::string> shippedWorkshopFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(TEST_DATA_DIR)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShippedConfigsTest, EveryTopLevelFileLoadsAndChecksClean) {
  const std::vector<std::string> files = shippedWorkshopFiles();
  ASSERT_FALSE(files.empty()) << "no config/*.yaml found in " << TEST_DATA_DIR;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    try {
      const WorkshopConfig config = loadWorkshopConfig(file);
      EXPECT_GT(config.track.stationCount(), 0u);
      for (const TrackIssue& issue : config.track.check(config.kinematics)) {
        EXPECT_NE(issue.severity, TrackIssue::Severity::Error) << issue.message;
      }
    } catch (const common::ConfigError& error) {
      ADD_FAILURE() << error.what();
    }
  }
}

TEST(ShippedConfigsTest, DemoWorkshopHasThePaperScenarioIngredients) {
  const WorkshopConfig config = loadWorkshopConfig(test::configFile("workshop_demo.yaml"));
  const TrackMap& track = config.track;
  EXPECT_EQ(config.name, "workshop_demo");
  EXPECT_GE(track.stationCount(), 250u);
  EXPECT_LE(track.stationCount(), 400u);
  EXPECT_EQ(track.componentCount(), 1u);
  EXPECT_TRUE(track.check(config.kinematics).empty());

  std::size_t material = 0;
  std::size_t workstations = 0;
  for (const Station& station : track.stations()) {
    material += station.kind == StationKind::MaterialStation ? 1 : 0;
    workstations += station.kind == StationKind::Workstation ? 1 : 0;
  }
  EXPECT_GE(material, 2u);
  EXPECT_GE(workstations, 10u);

  // Six robots, priorities 1..6, on distinct stations at or beside the depot line.
  ASSERT_EQ(config.fleet.size(), 6u);
  std::set<common::StationId> homes;
  std::set<int> priorities;
  for (const RobotSpec& robot : config.fleet) {
    homes.insert(robot.home);
    priorities.insert(robot.priority);
    EXPECT_TRUE(track.findStation(robot.home)) << robot.home;
  }
  EXPECT_EQ(homes.size(), 6u);
  EXPECT_EQ(priorities, (std::set<int>{1, 2, 3, 4, 5, 6}));

  // The head-on corridor the header describes: stations 1072..1087 in a row,
  // every inner one of degree 2 except where the siding leaves (1076, 1083)
  // and where workstation 1127 hangs off it (1079).
  for (common::StationId id = 1072; id < 1087; ++id) {
    ASSERT_TRUE(track.findSegment(track.indexOf(id), track.indexOf(id + 1))) << id;
  }
  for (common::StationId id = 1073; id < 1087; ++id) {
    const std::size_t degree = track.neighbours(track.indexOf(id)).size();
    EXPECT_EQ(degree, (id == 1076 || id == 1079 || id == 1083) ? 3u : 2u) << id;
  }
  for (const Segment& segment : track.segments()) EXPECT_DOUBLE_EQ(segment.length_m, 5.0);
}

}  // namespace
}  // namespace rail_planner::track
