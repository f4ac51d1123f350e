#include "rail_planner/tasks/task_loader.hpp"

#include <gtest/gtest.h>

#include <string>

#include "rail_planner/track/workshop_loader.hpp"
#include "track/loader_test_helpers.hpp"

namespace rail_planner::tasks {
namespace {

using test::configErrorOf;
using test::expectProblem;

const track::WorkshopConfig& demo() {
  static const track::WorkshopConfig config =
      track::loadWorkshopConfig(std::string(TEST_DATA_DIR) + "/workshop_demo.yaml");
  return config;
}

const char* kGood = R"(materials:
  - {name: wafer_lot, unit_kg: 6}
  - {name: reticle, unit_kg: 2.5}
depots:
  - {station: 339, stocks: [wafer_lot]}
  - {station: 579, stocks: [wafer_lot, reticle]}
robots:
  - {robot: 1, payload_kg: 30}
  - {robot: 4, payload_kg: 20, home: 579}
dwell: {load_s: 10, unload_s: 5}
notifications:
  - {id: 7, workstation: 57, material: reticle, quantity: 3, release_s: 12.5, due_s: 100}
  - {id: 8, workstation: 1065, material: wafer_lot, quantity: 1, release_s: 0}
)";

TEST(TaskLoaderTest, ReadsEverySection) {
  const TaskConfig config = parseTaskConfig(kGood, "good.yaml", demo());
  const auto& map = demo().track;
  ASSERT_EQ(config.setup.materials.size(), 2u);
  EXPECT_EQ(config.setup.materials[1].name, "reticle");
  EXPECT_DOUBLE_EQ(config.setup.materials[1].unit_kg, 2.5);
  ASSERT_EQ(config.setup.depots.size(), 2u);
  EXPECT_EQ(map.station(config.setup.depots[1].station).id, 579);
  EXPECT_EQ(config.setup.depots[1].stocks, (std::vector<std::string>{"wafer_lot", "reticle"}));
  ASSERT_EQ(config.setup.robots.size(), 2u);
  const DeliveryRobot& r4 = config.setup.robots[1];
  EXPECT_EQ(r4.id, 4);
  EXPECT_EQ(r4.priority, 4);        // from the workshop
  EXPECT_EQ(r4.name, "r4");
  EXPECT_EQ(map.station(r4.start).id, 435);  // its workshop home
  EXPECT_EQ(map.station(r4.home).id, 579);   // the home depot given here
  EXPECT_EQ(map.station(config.setup.robots[0].home).id, 339);  // default: the workshop home
  EXPECT_DOUBLE_EQ(r4.payload_kg, 20.0);
  EXPECT_DOUBLE_EQ(config.setup.dwell.load_s, 10.0);
  EXPECT_DOUBLE_EQ(config.setup.dwell.unload_s, 5.0);
  ASSERT_EQ(config.notifications.size(), 2u);
  const Notification& n = config.notifications[0];
  EXPECT_EQ(n.id, 7);
  EXPECT_EQ(map.station(n.workstation).id, 57);
  EXPECT_EQ(n.material, "reticle");
  EXPECT_EQ(n.quantity, 3);
  EXPECT_DOUBLE_EQ(n.release_s, 12.5);
  ASSERT_TRUE(n.due_s.has_value());
  EXPECT_DOUBLE_EQ(*n.due_s, 100.0);
  EXPECT_FALSE(config.notifications[1].due_s.has_value());
}

TEST(TaskLoaderTest, LoadsTheShippedDemoTasks) {
  const std::string path = std::string(TEST_DATA_DIR) + "/tasks/demo_tasks.yaml";
  const TaskConfig config = loadTaskConfig(path, demo());
  EXPECT_EQ(config.source_file, path);
  EXPECT_EQ(config.setup.robots.size(), demo().fleet.size());
  EXPECT_EQ(config.setup.depots.size(), 3u);
  EXPECT_GE(config.notifications.size(), 10u);
}

TEST(TaskLoaderTest, ReportsEveryProblemWithKeyAndLine) {
  const std::string text = R"(materials:
  - {name: wafer_lot, unit_kg: 0}
  - {name: wafer_lot, unit_kg: 1, colour: red}
depots:
  - {station: 57, stocks: [wafer_lot]}
  - {station: 339, stocks: [wafer_lot, gold]}
  - {station: 99999, stocks: []}
robots:
  - {robot: 1}
  - {robot: 42, payload_kg: 10}
  - {robot: 2, payload_kg: -3, home: 339}
  - {robot: 3, payload_kg: 5, home: 339}
dwell: {load_s: -1, unload_s: fast}
notifications:
  - {id: 1, workstation: 339, material: wafer_lot, quantity: 0, release_s: 5, due_s: 2}
  - {id: 1, workstation: 57, material: silver, quantity: 1.5, release_s: -1}
  - {id: 3, workstation: 57, material: wafer_lot, quantity: "2", release_s: 0}
)";
  const auto error = configErrorOf([&] { parseTaskConfig(text, "bad.yaml", demo()); });
  expectProblem(error, "bad.yaml", "materials[0].unit_kg", 2, "unit_kg must be > 0");
  expectProblem(error, "bad.yaml", "materials[1].colour", 3, "unknown key");
  expectProblem(error, "bad.yaml", "materials[1].name", 3, "duplicate material");
  expectProblem(error, "bad.yaml", "depots[0].station", 5, "is a workstation, not a material_station");
  expectProblem(error, "bad.yaml", "depots[1].stocks[1]", 6, "unknown material \"gold\"");
  expectProblem(error, "bad.yaml", "depots[2].station", 7, "no station 99999");
  expectProblem(error, "bad.yaml", "depots[2].stocks", 7, "at least one material");
  expectProblem(error, "bad.yaml", "robots[0].payload_kg", 9, "no payload_kg");
  expectProblem(error, "bad.yaml", "robots[1].robot", 10, "has no robot 42");
  expectProblem(error, "bad.yaml", "robots[2].payload_kg", 11, "must be > 0");
  expectProblem(error, "bad.yaml", "robots[3].home", 12, "already the home of robot");
  expectProblem(error, "bad.yaml", "dwell.load_s", 13, "must be >= 0");
  expectProblem(error, "bad.yaml", "dwell.unload_s", 13, "expected a number");
  expectProblem(error, "bad.yaml", "notifications[0].workstation", 15, "not a workstation");
  expectProblem(error, "bad.yaml", "notifications[0].quantity", 15, "quantity must be in");
  expectProblem(error, "bad.yaml", "notifications[0].due_s", 15, "before release_s");
  expectProblem(error, "bad.yaml", "notifications[1].id", 16, "duplicate notification id 1");
  expectProblem(error, "bad.yaml", "notifications[1].material", 16, "unknown material");
  expectProblem(error, "bad.yaml", "notifications[1].quantity", 16, "expected an integer");
  expectProblem(error, "bad.yaml", "notifications[1].release_s", 16, "must be >= 0");
  expectProblem(error, "bad.yaml", "notifications[2].quantity", 17, "expected an integer");
}

TEST(TaskLoaderTest, RejectsUnknownAndMissingTopLevelKeys) {
  const auto error = configErrorOf([&] {
    parseTaskConfig("materials: [{name: a, unit_kg: 1}]\nrobots: []\nextra: 1\n", "top.yaml", demo());
  });
  expectProblem(error, "top.yaml", "extra", 3, "unknown key");
  expectProblem(error, "top.yaml", "depots", 1, "missing required key");
  expectProblem(error, "top.yaml", "dwell", 1, "missing required key");
  expectProblem(error, "top.yaml", "robots", 2, "no robots given");
}

TEST(TaskLoaderTest, AMaterialNoDepotStocksCannotBeOrdered) {
  std::string text = kGood;
  text.replace(text.find("{name: reticle"), 0, "{name: glue, unit_kg: 1}\n  - ");
  text += "  - {id: 9, workstation: 57, material: glue, quantity: 1, release_s: 0}\n";
  const auto error = configErrorOf([&] { parseTaskConfig(text, "glue.yaml", demo()); });
  expectProblem(error, "glue.yaml", "notifications[2].material", 15, "no depot stocks \"glue\"");
}

TEST(TaskLoaderTest, SyntaxErrorsEmptyFilesAndMissingFiles) {
  expectProblem(configErrorOf([&] { parseTaskConfig("materials: [a, b\n", "syntax.yaml", demo()); }),
                "syntax.yaml", "", 2, "YAML error");
  expectProblem(configErrorOf([&] { parseTaskConfig("", "empty.yaml", demo()); }), "empty.yaml", "",
                0, "the file is empty");
  expectProblem(configErrorOf([&] { parseTaskConfig("- 1\n", "list.yaml", demo()); }), "list.yaml",
                "", 1, "expected a mapping");
  const auto error = configErrorOf([&] { loadTaskConfig("/nonexistent/tasks.yaml", demo()); });
  EXPECT_EQ(error.file(), "/nonexistent/tasks.yaml");
}

}  // namespace
}  // namespace rail_planner::tasks
