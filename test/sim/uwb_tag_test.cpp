// The simulated UWB tag: its cycles are the true range differences plus
// noise with exactly the covariance it reports.
#include "rail_planner/sim/uwb_tag.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "coordination/fixtures.hpp"
#include "rail_planner/uwb/anchor_geometry.hpp"

namespace rail_planner::sim {
namespace {

using coordination::test::gridMap;

TEST(AnchorsAroundTrack, CornersAndMidpointsOutsideTheStations) {
  const auto map = gridMap(4, 3);  // x 0..15, y 0..10
  const auto table = anchorsAroundTrack(map, 5.0, 3.0, 6.0);
  ASSERT_EQ(table.positions_m.cols(), 8);
  EXPECT_EQ(table.ids, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(table.positions_m.col(0), Eigen::Vector3d(-5.0, -5.0, 3.0));
  EXPECT_EQ(table.positions_m.col(2), Eigen::Vector3d(20.0, 15.0, 3.0));
  EXPECT_EQ(table.positions_m.col(5), Eigen::Vector3d(20.0, 5.0, 6.0));
  std::vector<int> all{0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(uwb::checkAnchorGeometry(table.positions_m, all, 3).status, uwb::SolverStatus::Success);
  EXPECT_THROW(anchorsAroundTrack(map, -1.0), std::invalid_argument);
  EXPECT_THROW(anchorsAroundTrack(map, 1.0, 2.0, 2.0), std::invalid_argument);
  EXPECT_THROW(anchorsAroundTrack(track::TrackMap{}), std::invalid_argument);
}

TEST(UwbTag, CyclesHaveTheTrueMeanAndTheStatedCovariance) {
  const auto map = gridMap(4, 3);
  UwbTag tag(anchorsAroundTrack(map), 0.1, 0.5, 42);
  const Eigen::Vector2d p(7.0, 3.0);
  Eigen::VectorXd x(3);
  x << 7.0, 3.0, 0.5;
  const auto truth = uwb::predictRangeDifferences(tag.anchors().positions_m, uwb::referencePairs(8), x);
  const int n = 20000;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(7);
  Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(7, 7);
  Eigen::MatrixXd q;
  for (int i = 0; i < n; ++i) {
    const auto m = tag.measure(p);
    ASSERT_EQ(m.size(), 7);
    q = m.covariance;
    const Eigen::VectorXd e = m.range_diff_m - truth;
    mean += e;
    scatter += e * e.transpose();
  }
  mean /= n;
  scatter /= n;
  // Q = σ²(I + 11ᵀ) for the reference form: 0.02 on the diagonal, 0.01 off it.
  EXPECT_NEAR(q(0, 0), 0.02, 1e-15);
  EXPECT_NEAR(q(0, 1), 0.01, 1e-15);
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.005);  // 4.5 standard errors of a 0.14 m sd
  EXPECT_LT((scatter - q).cwiseAbs().maxCoeff(), 0.0015);
}

TEST(UwbTag, SameSeedSameCycles) {
  const auto map = gridMap(4, 3);
  UwbTag a(anchorsAroundTrack(map), 0.1, 0.5, 3);
  UwbTag b(anchorsAroundTrack(map), 0.1, 0.5, 3);
  EXPECT_EQ(a.measure({1.0, 2.0}).range_diff_m, b.measure({1.0, 2.0}).range_diff_m);
  EXPECT_THROW(UwbTag(anchorsAroundTrack(map), 0.0, 0.5, 1), std::invalid_argument);
  uwb::AnchorTable one;
  one.ids = {0};
  one.positions_m = Eigen::MatrixXd::Zero(3, 1);
  EXPECT_THROW(UwbTag(one, 0.1, 0.5, 1), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::sim
