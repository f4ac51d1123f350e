// The UTIL line-of-sight slice (../shared/data/uwb/): real Loco Positioning
// TDOA2 data with Vicon ground truth.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "rail_planner/common/config_error.hpp"
#include "rail_planner/uwb/cycle_locator.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "test_helpers.hpp"

namespace rail_planner::uwb {
namespace {

constexpr const char* kAnchors = "uwb/util_anchors_const1.csv";
constexpr const char* kTdoa = "uwb/util_const1-trial1-tdoa2_t30-60_tdoa.csv";

TEST(RealDataTest, LoadsTheUtilSlice) {
  RAIL_PLANNER_REQUIRE_SHARED(anchors_path, kAnchors);
  RAIL_PLANNER_REQUIRE_SHARED(tdoa_path, kTdoa);
  const AnchorTable anchors = loadAnchorsCsv(anchors_path);
  ASSERT_EQ(anchors.ids.size(), 8u);
  EXPECT_EQ(anchors.positions_m.rows(), 3);
  EXPECT_NEAR(anchors.positions_m(0, 0), -2.417472, 1e-12);
  const std::vector<TdoaRecord> records = loadTdoaCsv(tdoa_path);
  EXPECT_EQ(records.size(), 14334u);
  EXPECT_TRUE(records.front().truth_m.has_value());
  EXPECT_EQ(records.front().id_a, 1);
  EXPECT_EQ(records.front().id_b, 2);
  EXPECT_NEAR(records.front().range_diff_m, -1.309002, 1e-12);
}

TEST(RealDataTest, RobustFixesMeetTheAccuracyTargets) {
  RAIL_PLANNER_REQUIRE_SHARED(anchors_path, kAnchors);
  RAIL_PLANNER_REQUIRE_SHARED(tdoa_path, kTdoa);
  const AnchorTable anchors = loadAnchorsCsv(anchors_path);
  const std::vector<TdoaRecord> records = loadTdoaCsv(tdoa_path);
  const std::vector<CycleFix> fixes = locateCycles(anchors, records);
  const LocateSummary summary = summarizeFixes(fixes);
  std::printf("UTIL slice, robust: %d cycles, %d fixes, xy RMSE %.4f m, 3-D RMSE %.4f m, %.3f rejected/cycle\n",
              summary.cycles, summary.successes, summary.rmse_xy_m, summary.rmse_3d_m, summary.mean_rejected);
  EXPECT_GT(summary.cycles, 1200);
  EXPECT_GE(summary.successes, summary.cycles * 99 / 100);
  EXPECT_EQ(summary.with_truth, summary.successes);
  EXPECT_LE(summary.rmse_xy_m, 0.07);
  EXPECT_LE(summary.rmse_3d_m, 0.15);
}

TEST(RealDataTest, KnownHeightImprovesXy) {
  RAIL_PLANNER_REQUIRE_SHARED(anchors_path, kAnchors);
  RAIL_PLANNER_REQUIRE_SHARED(tdoa_path, kTdoa);
  const AnchorTable anchors = loadAnchorsCsv(anchors_path);
  const std::vector<TdoaRecord> records = loadTdoaCsv(tdoa_path);
  LocateOptions options;
  options.solve.known_z_m = 1.59;  // the tag's height on this slice (1.587–1.596 m)
  const LocateSummary summary = summarizeFixes(locateCycles(anchors, records, options));
  const LocateSummary free3d = summarizeFixes(locateCycles(anchors, records));
  std::printf("UTIL slice, known z: xy RMSE %.4f m (free 3-D: %.4f m)\n", summary.rmse_xy_m, free3d.rmse_xy_m);
  EXPECT_LE(summary.rmse_xy_m, free3d.rmse_xy_m);
}

TEST(RealDataTest, ChanAndTaylorAlsoWorkOnRealData) {
  RAIL_PLANNER_REQUIRE_SHARED(anchors_path, kAnchors);
  RAIL_PLANNER_REQUIRE_SHARED(tdoa_path, kTdoa);
  const AnchorTable anchors = loadAnchorsCsv(anchors_path);
  std::vector<TdoaRecord> records = loadTdoaCsv(tdoa_path);
  records.resize(3000);  // the first ~6 s are enough here
  for (SolverMethod method : {SolverMethod::Chan, SolverMethod::Taylor}) {
    LocateOptions options;
    options.solve.method = method;
    const LocateSummary summary = summarizeFixes(locateCycles(anchors, records, options));
    std::printf("UTIL slice (first 3000 rows), %s: xy RMSE %.4f m, 3-D %.4f m\n", toString(method),
                summary.rmse_xy_m, summary.rmse_3d_m);
    EXPECT_LE(summary.rmse_xy_m, 0.10) << toString(method);
    EXPECT_LE(summary.rmse_3d_m, 0.20) << toString(method);
  }
}

class TdoaCsvTest : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() / ("rail_planner_uwb_" + name);
    std::ofstream(path) << text;
    paths_.push_back(path);
    return path.string();
  }
  void TearDown() override {
    for (const auto& path : paths_) std::filesystem::remove(path);
  }
  std::vector<std::filesystem::path> paths_;
};

TEST_F(TdoaCsvTest, AcceptsBothHeaderStylesAndIgnoresExtraColumns) {
  const auto plain = loadTdoaCsv(write("plain.csv", "t,idA,idB,range_diff\n0.2,1,2,0.5\n0.1,2,3,-0.25\n"));
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_DOUBLE_EQ(plain[0].t_s, 0.1);  // sorted by time
  EXPECT_FALSE(plain[0].truth_m.has_value());
  const auto util = loadTdoaCsv(write("util.csv", "extra,tdoa_meas,idB,idA,t_tdoa,gt_x,gt_y,gt_z\n"
                                                  "x,0.75,4,5,1.5,1,2,3\n"));
  ASSERT_EQ(util.size(), 1u);
  EXPECT_EQ(util[0].id_a, 5);
  EXPECT_EQ(util[0].id_b, 4);
  EXPECT_DOUBLE_EQ(util[0].range_diff_m, 0.75);
  ASSERT_TRUE(util[0].truth_m.has_value());
  EXPECT_DOUBLE_EQ((*util[0].truth_m)[2], 3.0);
}

TEST_F(TdoaCsvTest, ReportsFileAndLineOnBadInput) {
  EXPECT_THROW(loadTdoaCsv(write("missing.csv", "t,idA,range_diff\n1,2,3\n")), common::ConfigError);
  try {
    loadTdoaCsv(write("bad.csv", "t,idA,idB,range_diff\n1,2,3,0.5\n2,2,3,abc\n"));
    FAIL() << "no error";
  } catch (const common::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.csv:3"), std::string::npos) << error.what();
  }
  EXPECT_THROW(loadAnchorsCsv(write("dup.csv", "id,x,y,z\n1,0,0,0\n1,1,1,1\n")), common::ConfigError);
  EXPECT_THROW(loadAnchorsCsv("/nonexistent/anchors.csv"), common::ConfigError);
  const AnchorTable planar = loadAnchorsCsv(write("planar.csv", "id,x,y\n7,0,0\n9,1,0\n"));
  EXPECT_EQ(planar.positions_m.rows(), 2);
  EXPECT_EQ(planar.indexOf(9), 1);
  EXPECT_FALSE(planar.indexOf(8).has_value());
}

}  // namespace
}  // namespace rail_planner::uwb
