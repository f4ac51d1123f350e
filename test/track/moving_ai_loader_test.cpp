#include "rail_planner/track/moving_ai_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "test_helpers.hpp"
#include "track/loader_test_helpers.hpp"

namespace rail_planner::track {
namespace {

using test::configErrorOf;
using test::expectProblem;

// 4 x 3:   x=0123
//   y=0    .@..
//   y=1    G.T.
//   y=2    @S..
const char* const kTinyMap = "type octile\nheight 3\nwidth 4\nmap\n.@..\nG.T.\n@S..\n";

TEST(MovingAiLoaderTest, LoadsTinyMapFromFile) {
  const test::TempFile file("tiny.map", kTinyMap);
  const MovingAiMap map = loadMovingAiMap(file.path(), 2.0);
  EXPECT_EQ(map.width, 4);
  EXPECT_EQ(map.height, 3);
  ASSERT_EQ(map.track.stationCount(), 9u);
  // Segments: row 0: (2,0)-(3,0); row 1: (0,1)-(1,1); row 2: (1,2)-(2,2), (2,2)-(3,2);
  // columns: (0,0)-(0,1), (3,0)-(3,1), (1,1)-(1,2), (3,1)-(3,2).
  EXPECT_EQ(map.track.segmentCount(), 8u);
  for (const Segment& segment : map.track.segments()) EXPECT_DOUBLE_EQ(segment.length_m, 2.0);

  const auto s = map.stationAt(1, 2);  // 'S' is passable
  ASSERT_TRUE(s);
  const Station& station = map.track.station(*s);
  EXPECT_EQ(station.id, 2 * 4 + 1 + 1);
  EXPECT_EQ(station.kind, StationKind::Junction);
  EXPECT_DOUBLE_EQ(station.position_m.x(), 2.0);
  EXPECT_DOUBLE_EQ(station.position_m.y(), 4.0);
  EXPECT_EQ(map.cellOf(*s), (GridCell{1, 2}));
  EXPECT_FALSE(map.stationAt(1, 0));   // '@'
  EXPECT_FALSE(map.stationAt(2, 1));   // 'T'
  EXPECT_FALSE(map.stationAt(-1, 0));  // off the grid
  EXPECT_FALSE(map.stationAt(4, 0));
  EXPECT_FALSE(map.stationAt(0, 3));
  EXPECT_THROW(map.cellOf(9), std::out_of_range);
  // cellOf and stationAt are inverse on every station.
  for (common::StationIndex i = 0; i < map.track.stationCount(); ++i) {
    const GridCell cell = map.cellOf(i);
    EXPECT_EQ(map.stationAt(cell.x, cell.y), std::optional<common::StationIndex>(i));
    EXPECT_EQ(map.track.station(i).id, cell.y * map.width + cell.x + 1);
  }
}

TEST(MovingAiLoaderTest, AcceptsWidthBeforeHeightAndCrLf) {
  const MovingAiMap map =
      parseMovingAiMap("type octile\r\nwidth 2\r\nheight 1\r\nmap\r\n..\r\n", "crlf.map");
  EXPECT_EQ(map.width, 2);
  EXPECT_EQ(map.height, 1);
  EXPECT_EQ(map.track.segmentCount(), 1u);
}

TEST(MovingAiLoaderTest, HeaderProblems) {
  const common::ConfigError error = configErrorOf(
      [] { parseMovingAiMap("type hex\nheight -3\nwidth\ncolour blue\nmap\n", "bad.map"); });
  expectProblem(error, "bad.map", "type", 1, "unsupported map type \"hex\"");
  expectProblem(error, "bad.map", "height", 2, "expected an integer in [1, 1000000], got \"-3\"");
  expectProblem(error, "bad.map", "width", 3, "expected 'width <value>'");
  expectProblem(error, "bad.map", "", 4, "expected a header line");
  expectProblem(error, "bad.map", "width", 5, "missing header line 'width W'");
}

TEST(MovingAiLoaderTest, MissingMapLine) {
  const common::ConfigError error =
      configErrorOf([] { parseMovingAiMap("type octile\nheight 1\nwidth 2\n", "m.map"); });
  expectProblem(error, "m.map", "map", 3, "missing line 'map'");
}

TEST(MovingAiLoaderTest, GridProblems) {
  const common::ConfigError error = configErrorOf([] {
    parseMovingAiMap("type octile\nheight 3\nwidth 3\nmap\n...\n.x..\n", "grid.map");
  });
  expectProblem(error, "grid.map", "map", 6, "grid row 1 has 4 cells, the header says width 3");
  expectProblem(error, "grid.map", "map", 6, "unknown map character 'x'");
  expectProblem(error, "grid.map", "map", 6, "says height 3 but only 2 grid rows follow");
  const common::ConfigError extra = configErrorOf([] {
    parseMovingAiMap("type octile\nheight 1\nwidth 3\nmap\n...\n\n@@@\n", "extra.map");
  });
  expectProblem(extra, "extra.map", "map", 7, "unexpected text after the 1 grid rows");
}

TEST(MovingAiLoaderTest, HugeDeclaredSizeWithoutRowsIsAnErrorNotAnAllocation) {
  const common::ConfigError error = configErrorOf([] {
    parseMovingAiMap("type octile\nheight 1000000\nwidth 1000000\nmap\n..\n", "huge.map");
  });
  expectProblem(error, "huge.map", "map", 5, "only 1 grid rows follow");
}

TEST(MovingAiLoaderTest, UnreadableFile) {
  const std::string missing = "/nonexistent/none.map";
  expectProblem(configErrorOf([&] { loadMovingAiMap(missing); }), missing, "", 0,
                "cannot open file");
  expectProblem(configErrorOf([&] { loadMovingAiScenario(missing, 3); }), missing, "", 0,
                "cannot open file");
}

TEST(MovingAiLoaderTest, RejectsBadCellSize) {
  EXPECT_THROW(parseMovingAiMap(kTinyMap, "tiny.map", 0.0), std::invalid_argument);
}

// Counts passable cells straight from the file text, independently of the loader.
std::size_t countPassable(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int i = 0; i < 4; ++i) std::getline(in, line);
  std::size_t passable = 0;
  while (std::getline(in, line)) {
    for (char c : line) passable += (c == '.' || c == 'G' || c == 'S') ? 1 : 0;
  }
  return passable;
}

TEST(MovingAiLoaderTest, LoadsDen520d) {
  RAIL_PLANNER_REQUIRE_SHARED(path, "mapf/dev/den520d.map");
  const MovingAiMap map = loadMovingAiMap(path);
  EXPECT_EQ(map.width, 256);
  EXPECT_EQ(map.height, 257);
  EXPECT_EQ(map.track.stationCount(), 28178u);  // the free cells listed in the data README
  EXPECT_EQ(map.track.stationCount(), countPassable(path));
  // Every segment joins 4-neighbours, and every station's cell maps back to it.
  for (const Segment& segment : map.track.segments()) {
    const GridCell a = map.cellOf(segment.a);
    const GridCell b = map.cellOf(segment.b);
    EXPECT_EQ(std::abs(a.x - b.x) + std::abs(a.y - b.y), 1);
  }
  for (common::StationIndex i = 0; i < map.track.stationCount(); i += 97) {
    const GridCell cell = map.cellOf(i);
    EXPECT_EQ(map.stationAt(cell.x, cell.y), std::optional<common::StationIndex>(i));
  }
}

TEST(MovingAiLoaderTest, LoadsFab20k) {
  RAIL_PLANNER_REQUIRE_SHARED(path, "fab/fab20k.map");
  const MovingAiMap map = loadMovingAiMap(path);
  EXPECT_EQ(map.width, 230);
  EXPECT_EQ(map.height, 215);
  EXPECT_EQ(map.track.stationCount(), 20424u);  // the track cells listed in the fab README
  EXPECT_EQ(map.track.componentCount(), 1u);
}

const char* const kTinyScen =
    "version 1\n"
    "0\ttiny.map\t4\t3\t0\t0\t3\t2\t5.82842712\n"
    "1\ttiny.map\t4\t3\t1\t2\t3\t0\t3.41421356\n"
    "\n"
    "2\ttiny.map\t4\t3\t3\t0\t0\t1\t4.41421356\n";

TEST(MovingAiLoaderTest, ParsesScenarioLines) {
  const std::vector<ScenarioAgent> agents = parseMovingAiScenario(kTinyScen, "tiny.scen", 10);
  ASSERT_EQ(agents.size(), 3u);
  EXPECT_EQ(agents[1].bucket, 1);
  EXPECT_EQ(agents[1].map_name, "tiny.map");
  EXPECT_EQ(agents[1].map_width, 4);
  EXPECT_EQ(agents[1].map_height, 3);
  EXPECT_EQ(agents[1].start, (GridCell{1, 2}));
  EXPECT_EQ(agents[1].goal, (GridCell{3, 0}));
  EXPECT_DOUBLE_EQ(agents[1].optimal_length, 3.41421356);
  EXPECT_EQ(agents[1].line, 3);
  EXPECT_EQ(agents[2].line, 5);  // the empty line is skipped

  const MovingAiMap map = parseMovingAiMap(kTinyMap, "tiny.map");
  EXPECT_NO_THROW(checkScenarioAgainstMap(agents, map, "tiny.scen"));
}

TEST(MovingAiLoaderTest, ReadsOnlyTheFirstKAgents) {
  const std::string text = std::string(kTinyScen) + "garbage line\n";
  EXPECT_EQ(parseMovingAiScenario(text, "s.scen", 2).size(), 2u);
  EXPECT_EQ(parseMovingAiScenario(text, "s.scen", 3).size(), 3u);  // line 6 never read
  EXPECT_EQ(parseMovingAiScenario(text, "s.scen", 0).size(), 0u);
  expectProblem(configErrorOf([&] { parseMovingAiScenario(text, "s.scen", 4); }), "s.scen", "", 6,
                "expected 9 tab-separated fields");
}

TEST(MovingAiLoaderTest, FirstAgentsOfDen520dScenario) {
  RAIL_PLANNER_REQUIRE_SHARED(path, "mapf/dev/den520d-random-1.scen");
  const std::vector<ScenarioAgent> agents = loadMovingAiScenario(path, 5);
  ASSERT_EQ(agents.size(), 5u);
  // The file's second line: 41 den520d.map 256 257 228 115 123 167 166.96551208
  EXPECT_EQ(agents[0].bucket, 41);
  EXPECT_EQ(agents[0].map_name, "den520d.map");
  EXPECT_EQ(agents[0].start, (GridCell{228, 115}));
  EXPECT_EQ(agents[0].goal, (GridCell{123, 167}));
  EXPECT_DOUBLE_EQ(agents[0].optimal_length, 166.96551208);
  EXPECT_EQ(agents[4].line, 6);
  EXPECT_EQ(loadMovingAiScenario(path, 1000000).size(), 1000u);

  RAIL_PLANNER_REQUIRE_SHARED(map_path, "mapf/dev/den520d.map");
  const MovingAiMap map = loadMovingAiMap(map_path);
  EXPECT_NO_THROW(checkScenarioAgainstMap(loadMovingAiScenario(path, 1000), map, path));
}

TEST(MovingAiLoaderTest, ScenarioLineProblems) {
  const std::string text =
      "version 1\n"
      "0\tm.map\t4\t3\t0\t0\t3\n"                    // 7 fields
      "0\tm.map\t4\t3\tx\t0\t3\t2\t1.0\n"            // start x not a number
      "0\tm.map\t4\t3\t0\t0\t3\t2\tfar\n"            // optimal length not a number
      "0\tm.map\t4\t3\t4\t0\t3\t2\t1.0\n"            // start outside 4 x 3
      "0\t\t4\t3\t0\t0\t3\t2\t1.0\n";                // no map name
  const common::ConfigError error = configErrorOf([&] { parseMovingAiScenario(text, "p.scen", 10); });
  EXPECT_EQ(error.problems().size(), 5u) << error.what();
  expectProblem(error, "p.scen", "", 2, "found 7");
  expectProblem(error, "p.scen", "start_x", 3, "expected a non-negative integer, got \"x\"");
  expectProblem(error, "p.scen", "optimal_length", 4, "expected a finite number >= 0");
  expectProblem(error, "p.scen", "start", 5, "start (4, 0) lies outside the 4 x 3 map");
  expectProblem(error, "p.scen", "map", 6, "empty map name");
}

TEST(MovingAiLoaderTest, ScenarioVersionLine) {
  expectProblem(configErrorOf([] { parseMovingAiScenario("versio 1\n", "v.scen", 3); }), "v.scen",
                "version", 1, "expected the first line 'version 1'");
  expectProblem(configErrorOf([] { parseMovingAiScenario("", "v.scen", 3); }), "v.scen",
                "version", 1, "empty scenario file");
  EXPECT_TRUE(parseMovingAiScenario("version 1.0\n", "v.scen", 3).empty());
}

TEST(MovingAiLoaderTest, ScenarioAgainstMapProblems) {
  const MovingAiMap map = parseMovingAiMap(kTinyMap, "tiny.map");
  const std::string text =
      "version 1\n"
      "0\ttiny.map\t4\t3\t1\t0\t3\t2\t1\n"   // start on '@'
      "0\ttiny.map\t4\t3\t0\t0\t2\t1\t1\n"   // goal on 'T'
      "0\ttiny.map\t4\t3\t0\t0\t3\t2\t1\n"   // same start as the line above
      "0\tother.map\t5\t3\t3\t0\t3\t1\t1\n"; // another map size
  const std::vector<ScenarioAgent> agents = parseMovingAiScenario(text, "c.scen", 10);
  const common::ConfigError error =
      configErrorOf([&] { checkScenarioAgainstMap(agents, map, "c.scen"); });
  expectProblem(error, "c.scen", "start", 2, "start (1, 0) is not a passable cell");
  expectProblem(error, "c.scen", "goal", 3, "goal (2, 1) is not a passable cell");
  expectProblem(error, "c.scen", "start", 4, "is also the start of the agent on line 3");
  expectProblem(error, "c.scen", "map_width", 5, "the line is for a 5 x 3 map, the map is 4 x 3");
}

}  // namespace
}  // namespace rail_planner::track
