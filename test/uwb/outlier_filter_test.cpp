#include <random>

#include <gtest/gtest.h>

#include "rail_planner/uwb/monte_carlo.hpp"
#include "rail_planner/uwb/noise_model.hpp"
#include "rail_planner/uwb/outlier_filter.hpp"
#include "test_helpers.hpp"

namespace rail_planner::uwb {
namespace {

Eigen::MatrixXd room() {
  Eigen::MatrixXd anchors(3, 8);
  anchors << -2.4, -2.8, 3.5, 3.5, -3.3, 3.3, 3.8, -2.7,
             -4.0, 3.5, 3.3, -3.7, -3.9, -3.7, 3.7, 3.2,
              0.2, 2.6, 0.2, 2.7, 2.7, 0.2, 2.6, 0.2;
  return anchors;
}

TdoaMeasurement chainMeasurement(const Eigen::MatrixXd& anchors, const Eigen::Vector3d& x, double sigma,
                                 std::mt19937_64& rng) {
  TdoaMeasurement m;
  for (int i = 0; i < 8; ++i) m.pairs.push_back({i, (i + 1) % 8});
  m.range_diff_m = predictRangeDifferences(anchors, m.pairs, x);
  std::normal_distribution<double> noise(0.0, sigma);
  for (Eigen::Index k = 0; k < m.range_diff_m.size(); ++k) m.range_diff_m[k] += noise(rng);
  m.covariance = independentPairCovariance(8, sigma);
  return m;
}

TEST(OutlierFilterTest, ChiSquareQuantiles) {
  EXPECT_NEAR(chiSquareQuantile(0.95, 1), 3.841, 2e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 2), 5.991, 2e-3);
  EXPECT_NEAR(chiSquareQuantile(0.999, 5), 20.515, 2e-3);
  EXPECT_NEAR(chiSquareQuantile(0.99, 10), 23.209, 2e-3);
  EXPECT_NEAR(chiSquareQuantile(0.5, 30), 29.336, 2e-3);
  EXPECT_THROW(chiSquareQuantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(chiSquareQuantile(0.5, 0), std::invalid_argument);
}

TEST(OutlierFilterTest, ImpossiblePairIsDroppedBeforeSolving) {
  const Eigen::MatrixXd anchors = room();
  std::mt19937_64 rng(3);
  const Eigen::Vector3d truth(0.5, -0.4, 1.5);
  TdoaMeasurement m = chainMeasurement(anchors, truth, 0.05, rng);
  const double separation = (anchors.col(m.pairs[4].a) - anchors.col(m.pairs[4].b)).norm();
  m.range_diff_m[4] = separation + 3.0;  // no position gives this
  const FilteredFix fix = OutlierFilter().solve(anchors, m);
  ASSERT_TRUE(fix.result) << fix.result.detail;
  ASSERT_FALSE(fix.rejected.empty());
  EXPECT_EQ(fix.rejected.front(), 4);
  EXPECT_LT((fix.result.position_m - truth).norm(), 0.3);
  EXPECT_TRUE(fix.consistent);
}

TEST(OutlierFilterTest, ResidualGatingRemovesAPlausibleButWrongPair) {
  const Eigen::MatrixXd anchors = room();
  std::mt19937_64 rng(4);
  int caught = 0;
  int false_alarms = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d truth(-1.0 + 0.05 * trial, 0.8 - 0.03 * trial, 1.4);
    TdoaMeasurement m = chainMeasurement(anchors, truth, 0.05, rng);
    const Eigen::Index bad = trial % 8;
    m.range_diff_m[bad] += (trial % 2 ? 1.2 : -1.2);  // a multipath-like 1.2 m error
    const FilteredFix fix = OutlierFilter().solve(anchors, m);
    ASSERT_TRUE(fix.result) << fix.result.detail;
    if (!fix.rejected.empty() && fix.rejected.front() == bad) ++caught;
    EXPECT_LT((fix.result.position_m - truth).norm(), 0.25) << "trial " << trial;
    // Clean cycles: the gate rarely fires (p = 0.999 per cycle).
    const FilteredFix clean = OutlierFilter().solve(anchors, chainMeasurement(anchors, truth, 0.05, rng));
    false_alarms += static_cast<int>(clean.rejected.size());
  }
  EXPECT_GE(caught, 38);
  EXPECT_LE(false_alarms, 2);
}

TEST(OutlierFilterTest, NoRedundancyMeansNoGating) {
  Eigen::MatrixXd anchors(2, 3);
  anchors << 0, 10, 0, 0, 0, 10;
  TdoaMeasurement m = makeReferenceMeasurement(3, Eigen::Vector2d(1.0, 2.0), perDifferenceCovariance(2, 0.1));
  const FilteredFix fix = OutlierFilter().solve(anchors, m);
  EXPECT_TRUE(fix.rejected.empty());
  EXPECT_TRUE(fix.consistent);
}

}  // namespace
}  // namespace rail_planner::uwb
