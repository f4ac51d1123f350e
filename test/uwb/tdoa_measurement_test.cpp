#include <random>

#include <gtest/gtest.h>

#include "rail_planner/uwb/noise_model.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"
#include "test_helpers.hpp"

namespace rail_planner::uwb {
namespace {

Eigen::MatrixXd anchors3d() {
  Eigen::MatrixXd anchors(3, 5);
  anchors << 0, 8, 0, 8, 4,
             0, 0, 6, 6, 3,
             0.2, 2.5, 2.4, 0.3, 3.0;
  return anchors;
}

TEST(TdoaMeasurementTest, ReferencePairsSkipTheReference) {
  const auto pairs = referencePairs(4, 2);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].a, 2);
  EXPECT_EQ(pairs[0].b, 0);
  EXPECT_EQ(pairs[2].b, 3);
  EXPECT_EQ(referenceAnchorOf(pairs), 2);
  EXPECT_FALSE(referenceAnchorOf({{0, 1}, {1, 2}}).has_value());
  EXPECT_FALSE(referenceAnchorOf({{0, 1}, {0, 1}}).has_value());
  EXPECT_THROW(referencePairs(3, 3), std::invalid_argument);
}

TEST(TdoaMeasurementTest, PredictionFollowsTheSignConvention) {
  // d_B − d_A: farther from B than from A is positive.
  Eigen::MatrixXd anchors(2, 2);
  anchors << 0, 10, 0, 0;
  const Eigen::VectorXd f = predictRangeDifferences(anchors, {{0, 1}}, Eigen::Vector2d(2, 0));
  EXPECT_DOUBLE_EQ(f[0], 8.0 - 2.0);
}

TEST(TdoaMeasurementTest, JacobianMatchesFiniteDifferences) {
  const Eigen::MatrixXd anchors = anchors3d();
  const std::vector<AnchorPair> pairs{{0, 1}, {1, 2}, {4, 0}, {3, 2}};
  const Eigen::Vector3d x(2.5, 1.5, 1.2);
  const Eigen::MatrixXd jacobian = rangeDifferenceJacobian(anchors, pairs, x);
  for (int d = 0; d < 3; ++d) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step[d] = 1e-6;
    const Eigen::VectorXd numeric = (predictRangeDifferences(anchors, pairs, x + step) -
                                     predictRangeDifferences(anchors, pairs, x - step)) / 2e-6;
    test::expectNear(jacobian.col(d), numeric, 1e-7);
  }
  EXPECT_THROW(predictRangeDifferences(anchors, {{0, 7}}, x), std::invalid_argument);
  EXPECT_THROW(predictRangeDifferences(anchors, pairs, Eigen::Vector2d(1, 1)), std::invalid_argument);
}

TEST(TdoaMeasurementTest, ChainConvertsToChainedSumsWithGrowingCovariance) {
  // README of the UTIL slice: with independent pair noise, Cov(r_k, r_l) = σ² min(k, l).
  TdoaMeasurement chain;
  chain.pairs = {{0, 1}, {1, 2}, {2, 3}, {3, 4}};
  chain.range_diff_m = Eigen::Vector4d(0.5, -0.25, 1.0, 0.125);
  chain.covariance = independentPairCovariance(4, 0.1);
  const auto reference = toReferenceForm(chain, 5, 0);
  ASSERT_TRUE(reference.has_value());
  ASSERT_EQ(reference->pairs.size(), 4u);
  EXPECT_EQ(referenceAnchorOf(reference->pairs), 0);
  test::expectNear(reference->range_diff_m, Eigen::Vector4d(0.5, 0.25, 1.25, 1.375), 1e-12);
  for (int k = 0; k < 4; ++k) {
    for (int l = 0; l < 4; ++l) EXPECT_NEAR(reference->covariance(k, l), 0.01 * (std::min(k, l) + 1), 1e-12);
  }
}

TEST(TdoaMeasurementTest, ClosedLoopIsAveraged) {
  // A triangle loop whose closure error is 0.3: the BLUE spreads it evenly.
  TdoaMeasurement loop;
  loop.pairs = {{0, 1}, {1, 2}, {2, 0}};
  loop.range_diff_m = Eigen::Vector3d(1.0, 1.0, -1.7);
  loop.covariance = independentPairCovariance(3, 0.1);
  const auto reference = toReferenceForm(loop, 3, 0);
  ASSERT_TRUE(reference.has_value());
  test::expectNear(reference->range_diff_m, Eigen::Vector2d(0.9, 1.8), 1e-12);
}

TEST(TdoaMeasurementTest, DisconnectedAnchorsAreDroppedAndBadInputRefused) {
  TdoaMeasurement m;
  m.pairs = {{0, 1}, {1, 2}, {3, 4}};
  m.range_diff_m = Eigen::Vector3d(1, 2, 3);
  m.covariance = independentPairCovariance(3, 0.1);
  const auto reference = toReferenceForm(m, 5);
  ASSERT_TRUE(reference.has_value());
  EXPECT_EQ(reference->pairs.size(), 2u);  // the larger component {0, 1, 2}
  EXPECT_EQ(referenceAnchorOf(reference->pairs), 1);  // its best-connected anchor
  TdoaMeasurement bad = m;
  bad.range_diff_m[0] = NAN;
  EXPECT_FALSE(toReferenceForm(bad, 5).has_value());
  EXPECT_FALSE(toReferenceForm(m, 4).has_value());
  EXPECT_FALSE(toReferenceForm(m, 5, 3).value().pairs.size() != 1u);
}

TEST(TdoaMeasurementTest, WithoutMeasurementRemovesRowAndColumn) {
  const TdoaMeasurement m =
      makeReferenceMeasurement(4, Eigen::Vector3d(1, 2, 3), perAnchorCovariance(3, 1.0) + Eigen::Matrix3d::Identity());
  const TdoaMeasurement smaller = withoutMeasurement(m, 1);
  ASSERT_EQ(smaller.size(), 2);
  EXPECT_EQ(smaller.pairs[1].b, 3);
  EXPECT_DOUBLE_EQ(smaller.range_diff_m[1], 3.0);
  EXPECT_DOUBLE_EQ(smaller.covariance(1, 1), 3.0);
  EXPECT_DOUBLE_EQ(smaller.covariance(0, 1), 1.0);
  EXPECT_THROW(withoutMeasurement(m, 3), std::out_of_range);
}

TEST(NoiseModelTest, ConventionsAgree) {
  const Eigen::MatrixXd per_anchor = perAnchorCovariance(3, 0.2);
  EXPECT_DOUBLE_EQ(per_anchor(0, 0), 0.08);
  EXPECT_DOUBLE_EQ(per_anchor(0, 2), 0.04);
  const Eigen::MatrixXd per_difference = perDifferenceCovariance(3, 0.2);
  EXPECT_NEAR(per_difference(1, 1), 0.04, 1e-15);
  EXPECT_NEAR(per_difference(1, 2), 0.02, 1e-15);
  test::expectNear(pairCovarianceFromAnchorNoise(referencePairs(4, 0), 0.2), per_anchor, 1e-15);
  // A chain shares one anchor between neighbours: correlation −1/2.
  const Eigen::MatrixXd chain = pairCovarianceFromAnchorNoise({{0, 1}, {1, 2}, {2, 3}}, 1.0);
  EXPECT_DOUBLE_EQ(chain(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(chain(0, 2), 0.0);
  EXPECT_DOUBLE_EQ(chain(1, 1), 2.0);
  EXPECT_THROW(perAnchorCovariance(0, 1.0), std::invalid_argument);
  EXPECT_THROW(independentPairCovariance(2, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::uwb
