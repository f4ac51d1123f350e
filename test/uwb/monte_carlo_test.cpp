#include <random>

#include <gtest/gtest.h>

#include "rail_planner/uwb/monte_carlo.hpp"
#include "test_helpers.hpp"

namespace rail_planner::uwb {
namespace {

TEST(MonteCarloTest, SimulatedNoiseHasTheStatedCovariance) {
  const Eigen::MatrixXd anchors = experimentAnchors(5, 200.0);
  const Eigen::Vector2d x(20, 70);
  std::mt19937_64 rng(11);
  const int n = 20000;
  const auto pairs = referencePairs(5);
  const Eigen::VectorXd clean = predictRangeDifferences(anchors, pairs, x);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(4, 4);
  Eigen::MatrixXd q;
  for (int i = 0; i < n; ++i) {
    const TdoaMeasurement m = simulateTdoa(anchors, x, 0.3, rng);
    const Eigen::VectorXd e = m.range_diff_m - clean;
    sum += e * e.transpose();
    q = m.covariance;
  }
  test::expectNear(sum / n, q, 0.004);
  EXPECT_NEAR(q(0, 0), 0.09, 1e-12);
  EXPECT_NEAR(q(0, 1), 0.045, 1e-12);
}

TEST(MonteCarloTest, ExperimentAnchorsFollowThePapersSquare) {
  const Eigen::MatrixXd four = experimentAnchors(4, 200.0);
  Eigen::MatrixXd expected(2, 4);
  expected << 0, 0, 200, 200, 0, 200, 0, 200;
  test::expectNear(four, expected, 0.0);
  EXPECT_EQ(experimentAnchors(3).cols(), 3);
  test::expectNear(experimentAnchors(5).col(4), Eigen::Vector2d(100, 100), 0.0);
  EXPECT_THROW(experimentAnchors(8), std::invalid_argument);
}

TEST(MonteCarloTest, ExperimentRowsAndTheirOrdering) {
  TdoaExperimentConfig config;
  config.anchor_counts = {4, 5};
  config.sigmas_m = {0.1, 0.4};
  config.trials = 150;
  std::size_t last_done = 0;
  const auto rows = runTdoaExperiment(config, [&](std::size_t done, std::size_t total) {
    EXPECT_GT(done, last_done);
    EXPECT_EQ(total, 600u);
    last_done = done;
  });
  EXPECT_EQ(last_done, 600u);
  ASSERT_EQ(rows.size(), 16u);  // 2 counts × 2 σ × {chan, taylor, robust, crlb}
  for (std::size_t i = 0; i < rows.size(); i += 4) {
    EXPECT_EQ(rows[i].method, "chan");
    EXPECT_EQ(rows[i + 3].method, "crlb");
    const TdoaExperimentRow& robust = rows[i + 2];
    const TdoaExperimentRow& bound = rows[i + 3];
    EXPECT_EQ(robust.failures, 0);
    // Averaged over the square the robust solver sits on the bound.
    EXPECT_LT(robust.rmse_m, 1.15 * bound.rmse_m);
    EXPECT_GT(robust.rmse_m, 0.85 * bound.rmse_m);
    EXPECT_LE(robust.mean_error_m, robust.rmse_m);
  }
  // Error grows with σ.
  EXPECT_GT(rows[6].rmse_m, 3.0 * rows[2].rmse_m);
  // Same seed, same numbers.
  const auto again = runTdoaExperiment(config);
  EXPECT_DOUBLE_EQ(again[5].rmse_m, rows[5].rmse_m);
}

}  // namespace
}  // namespace rail_planner::uwb
