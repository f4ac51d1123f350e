#include <gtest/gtest.h>

#include "rail_planner/uwb/crlb.hpp"
#include "rail_planner/uwb/monte_carlo.hpp"
#include "rail_planner/uwb/noise_model.hpp"
#include "test_helpers.hpp"

namespace rail_planner::uwb {
namespace {

Eigen::MatrixXd fiveAnchors3d() {
  Eigen::MatrixXd anchors(3, 5);
  anchors << 0, 10, 0, 10, 5,
             0, 0, 10, 10, 5,
             0, 1, 2, 0.5, 3;
  return anchors;
}

TEST(CrlbTest, InvariantToTheReferenceAnchor) {
  const Eigen::MatrixXd anchors = experimentAnchors(5, 200.0);
  const Eigen::Vector2d x(63, 141);
  const double sigma = 0.2;
  const auto reference0 = tdoaCrlb(anchors, referencePairs(5, 0), perAnchorCovariance(4, sigma), x);
  ASSERT_TRUE(reference0.has_value());
  for (int reference = 1; reference < 5; ++reference) {
    const auto other = tdoaCrlb(anchors, referencePairs(5, reference), perAnchorCovariance(4, sigma), x);
    ASSERT_TRUE(other.has_value());
    test::expectNear(*other, *reference0, 1e-12);
  }
  // A chain of pairs carrying the same per-anchor noise gives the same bound.
  const std::vector<AnchorPair> chain{{0, 1}, {1, 2}, {2, 3}, {3, 4}};
  const auto chained = tdoaCrlb(anchors, chain, pairCovarianceFromAnchorNoise(chain, sigma), x);
  ASSERT_TRUE(chained.has_value());
  test::expectNear(*chained, *reference0, 1e-12);
}

TEST(CrlbTest, InvariantToTheReferenceIn3D) {
  const Eigen::MatrixXd anchors = fiveAnchors3d();
  const Eigen::Vector3d x(3, 4, 1.5);
  const auto a = tdoaCrlb(anchors, referencePairs(5, 0), perDifferenceCovariance(4, 0.1), x);
  const auto b = tdoaCrlb(anchors, referencePairs(5, 3), perDifferenceCovariance(4, 0.1), x);
  ASSERT_TRUE(a && b);
  test::expectNear(*a, *b, 1e-12);
}

TEST(CrlbTest, ScalesWithTheNoiseVariance) {
  const Eigen::MatrixXd anchors = experimentAnchors(4, 200.0);
  const Eigen::Vector2d x(40, 90);
  const auto small = tdoaCrlb(anchors, referencePairs(4), perDifferenceCovariance(3, 0.1), x);
  const auto large = tdoaCrlb(anchors, referencePairs(4), perDifferenceCovariance(3, 0.3), x);
  ASSERT_TRUE(small && large);
  test::expectNear(*large, 9.0 * *small, 1e-12);
}

TEST(CrlbTest, AveragesOverThePapersSquareAsErrataFifteenSays) {
  // ERRATA 15: with σ in metres the bound averages 0.08–0.39 m over the square.
  const Eigen::MatrixXd anchors = experimentAnchors(4, 200.0);
  for (const auto& [sigma, low, high] : std::vector<std::tuple<double, double, double>>{
           {0.1, 0.07, 0.09}, {0.5, 0.35, 0.43}}) {
    double sum = 0.0;
    int count = 0;
    for (double x = 5; x < 200; x += 10) {
      for (double y = 5; y < 200; y += 10) {
        const auto bound = tdoaCrlb(anchors, referencePairs(4), perDifferenceCovariance(3, sigma),
                                    Eigen::Vector2d(x, y));
        ASSERT_TRUE(bound.has_value());
        sum += std::sqrt(bound->trace());
        ++count;
      }
    }
    const double mean = sum / count;
    EXPECT_GT(mean, low);
    EXPECT_LT(mean, high);
  }
}

TEST(CrlbTest, InvalidInputGivesNoBound) {
  const Eigen::MatrixXd anchors = experimentAnchors(4, 200.0);
  EXPECT_FALSE(tdoaCrlb(anchors, referencePairs(4), perDifferenceCovariance(3, 0.1),
                        Eigen::Vector2d(NAN, 1)).has_value());
  EXPECT_FALSE(tdoaCrlb(anchors, referencePairs(4), perDifferenceCovariance(2, 0.1),
                        Eigen::Vector2d(1, 1)).has_value());
  Eigen::MatrixXd collinear(2, 3);
  collinear << 0, 1, 2, 0, 0, 0;
  EXPECT_FALSE(tdoaCrlb(collinear, referencePairs(3), perDifferenceCovariance(2, 0.1),
                        Eigen::Vector2d(1, 1)).has_value());
}

}  // namespace
}  // namespace rail_planner::uwb
