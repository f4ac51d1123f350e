#include "rail_planner/track/raster_loader.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "track/loader_test_helpers.hpp"

namespace rail_planner::track {
namespace {

using test::configErrorOf;
using test::expectProblem;

TEST(RasterLoaderTest, NumbersCellsRowMajorFromOne) {
  const TrackMap map = parseRaster("@M..\n#.@W\n", 5.0, "r.txt");
  ASSERT_EQ(map.stationCount(), 5u);
  // Row 0: M at col 1 (id 2), track at 3 and 4; row 1: track at col 1 (id 6), W at col 3 (id 8).
  for (common::StationId id : {2, 3, 4, 6, 8}) EXPECT_TRUE(map.findStation(id)) << id;
  EXPECT_FALSE(map.findStation(1));
  EXPECT_FALSE(map.findStation(5));
  const Station& w = map.station(map.indexOf(8));
  EXPECT_EQ(w.kind, StationKind::Workstation);
  EXPECT_EQ(w.name, "W1");
  EXPECT_DOUBLE_EQ(w.position_m.x(), 15.0);
  EXPECT_DOUBLE_EQ(w.position_m.y(), 5.0);
  EXPECT_EQ(map.station(map.indexOf(2)).kind, StationKind::MaterialStation);
  EXPECT_EQ(map.station(map.indexOf(3)).kind, StationKind::Junction);
  // 2-3, 3-4 across; 2-6 and 4-8 down.
  EXPECT_EQ(map.segmentCount(), 4u);
  EXPECT_TRUE(map.findSegment(map.indexOf(2), map.indexOf(6)));
  EXPECT_TRUE(map.findSegment(map.indexOf(4), map.indexOf(8)));
  EXPECT_FALSE(map.findSegment(map.indexOf(6), map.indexOf(8)));
  for (const Segment& segment : map.segments()) EXPECT_DOUBLE_EQ(segment.length_m, 5.0);
}

TEST(RasterLoaderTest, NamesSpecialStationsInRowMajorOrder) {
  const TrackMap map = parseRaster("MW.\n.WM\n", 3.0, "r.txt");
  EXPECT_EQ(map.station(map.indexOf(1)).name, "M1");
  EXPECT_EQ(map.station(map.indexOf(2)).name, "W1");
  EXPECT_EQ(map.station(map.indexOf(5)).name, "W2");
  EXPECT_EQ(map.station(map.indexOf(6)).name, "M2");
  EXPECT_EQ(map.station(map.indexOf(3)).name, "");
}

TEST(RasterLoaderTest, AcceptsCrLfAndTrailingEmptyLines) {
  const TrackMap map = parseRaster("..\r\n..\r\n\r\n\n", 5.0, "r.txt");
  EXPECT_EQ(map.stationCount(), 4u);
  EXPECT_EQ(map.segmentCount(), 4u);
}

TEST(RasterLoaderTest, ReportsEveryBadCharacterWithLineAndColumn) {
  const common::ConfigError error =
      configErrorOf([] { parseRaster("@..@\n@.x@\n@ .@\n", 5.0, "plant.txt"); });
  ASSERT_EQ(error.problems().size(), 2u) << error.what();
  expectProblem(error, "plant.txt", "", 2, "unknown raster character 'x'");
  expectProblem(error, "plant.txt", "", 3, "unknown raster character byte 0x20");
  EXPECT_EQ(error.problems()[0].column, 3);
  EXPECT_EQ(error.problems()[1].column, 2);
  EXPECT_NE(std::string(error.what()).find("plant.txt:2:3: unknown raster character 'x'"),
            std::string::npos);
}

TEST(RasterLoaderTest, RejectsRaggedRows) {
  const common::ConfigError error = configErrorOf([] { parseRaster("...\n..\n...\n....\n", 5.0, "r.txt"); });
  expectProblem(error, "r.txt", "", 2, "raster row 2 has 2 cells, row 1 has 3");
  expectProblem(error, "r.txt", "", 4, "raster row 4 has 4 cells");
  EXPECT_EQ(error.problems().size(), 2u);
}

TEST(RasterLoaderTest, RejectsAnEmptyLineInside) {
  const common::ConfigError error = configErrorOf([] { parseRaster("..\n\n..\n", 5.0, "r.txt"); });
  expectProblem(error, "r.txt", "", 2, "raster row 2 has 0 cells");
}

TEST(RasterLoaderTest, RejectsEmptyAndTracklessRasters) {
  expectProblem(configErrorOf([] { parseRaster("\n\n", 5.0, "r.txt"); }), "r.txt", "", 1,
                "the raster has no rows");
  expectProblem(configErrorOf([] { parseRaster("@#\n#@\n", 5.0, "r.txt"); }), "r.txt", "", 1,
                "no track cell");
}

TEST(RasterLoaderTest, RejectsBadCellSize) {
  EXPECT_THROW(parseRaster("..", 0.0, "r.txt"), std::invalid_argument);
  EXPECT_THROW(parseRaster("..", -1.0, "r.txt"), std::invalid_argument);
  EXPECT_THROW(parseRaster("..", std::numeric_limits<double>::quiet_NaN(), "r.txt"),
               std::invalid_argument);
}

TEST(RasterLoaderTest, LoadsFileAndReportsUnreadableFile) {
  const test::TempFile file("grid.txt", "M.W\n.@.\n...\n");
  const TrackMap map = loadRasterFile(file.path(), 5.0);
  EXPECT_EQ(map.stationCount(), 8u);
  EXPECT_EQ(map.segmentCount(), 8u);
  const std::string missing = "/nonexistent/grid.txt";
  expectProblem(configErrorOf([&] { loadRasterFile(missing, 5.0); }), missing, "", 0,
                "cannot open file");
  const test::TempFile bad("bad.txt", "M.W\n.?.\n");
  expectProblem(configErrorOf([&] { loadRasterFile(bad.path(), 5.0); }), bad.path(), "", 2,
                "unknown raster character '?'");
}

}  // namespace
}  // namespace rail_planner::track
