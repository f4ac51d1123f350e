// Solver behaviour beyond the shared vectors: arbitrary pairs, priors, known
// height, prior disambiguation, robust agreement with Taylor.
#include <random>

#include <gtest/gtest.h>

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/monte_carlo.hpp"
#include "rail_planner/uwb/noise_model.hpp"
#include "rail_planner/uwb/robust_solver.hpp"
#include "rail_planner/uwb/taylor_solver.hpp"
#include "test_helpers.hpp"

namespace rail_planner::uwb {
namespace {

Eigen::MatrixXd room() {
  Eigen::MatrixXd anchors(3, 6);
  anchors << 0, 8, 0, 8, 4, 4,
             0, 0, 6, 6, 0, 6,
             0.2, 2.5, 2.4, 0.3, 2.8, 0.1;
  return anchors;
}

TdoaMeasurement noiseFree(const Eigen::MatrixXd& anchors, const std::vector<AnchorPair>& pairs,
                          const Eigen::VectorXd& x, const Eigen::MatrixXd& q) {
  TdoaMeasurement m;
  m.pairs = pairs;
  m.range_diff_m = predictRangeDifferences(anchors, pairs, x);
  m.covariance = q;
  return m;
}

TEST(TaylorSolverTest, TakesArbitraryPairsAsInTdoa3) {
  const Eigen::MatrixXd anchors = room();
  const std::vector<AnchorPair> pairs{{0, 3}, {2, 1}, {4, 5}, {5, 0}, {1, 4}, {3, 2}, {0, 2}};
  const Eigen::Vector3d truth(2.0, 4.0, 1.3);
  const TdoaMeasurement m = noiseFree(anchors, pairs, truth, independentPairCovariance(7, 0.05));
  TaylorSolver taylor;
  ASSERT_TRUE(taylor.compute(anchors, m, Eigen::Vector3d(4, 3, 1.5))) << taylor.result().detail;
  test::expectNear(taylor.result().position_m, truth, 1e-7);
  EXPECT_LT(taylor.result().residual, 1e-12);
  EXPECT_EQ(taylor.result().branch, SolverBranch::Taylor);
  // The robust solver takes them too (its candidates via the reference form).
  RobustSolver robust;
  ASSERT_TRUE(robust.compute(anchors, m)) << robust.result().detail;
  test::expectNear(robust.result().position_m, truth, 1e-7);
  // And Chan through toReferenceForm.
  ChanSolver chan;
  ASSERT_TRUE(chan.compute(anchors, m)) << chan.result().detail;
  test::expectNear(chan.result().position_m, truth, 1e-6);
}

TEST(TaylorSolverTest, DampingRecoversFromAFarStart) {
  const Eigen::MatrixXd anchors = experimentAnchors(5, 200.0);
  const Eigen::Vector2d truth(37, 160);
  const auto pairs = referencePairs(5);
  const TdoaMeasurement m = noiseFree(anchors, pairs, truth, perDifferenceCovariance(4, 0.1));
  TaylorSolver taylor;
  ASSERT_TRUE(taylor.compute(anchors, m, Eigen::Vector2d(900, -700))) << taylor.result().detail;
  test::expectNear(taylor.result().position_m, truth, 1e-6);
  EXPECT_GT(taylor.result().iterations, 3);
}

TEST(ChanSolverTest, PriorPicksTheRootNearestTheLastFixOrTheRail) {
  // Triangle with a point outside it: both roots are valid (the shared vectors'
  // (1, 1) case). The work area decides by default; a prior can decide otherwise.
  Eigen::MatrixXd anchors(2, 3);
  anchors << 0, 0, 200, 0, 200, 0;
  const TdoaMeasurement m = noiseFree(anchors, referencePairs(3), Eigen::Vector2d(1, 1),
                                      perDifferenceCovariance(2, 0.1));
  ChanSolver by_area;
  ASSERT_TRUE(by_area.compute(anchors, m));
  ASSERT_EQ(by_area.candidates().size(), 2u);
  test::expectNear(by_area.result().position_m, Eigen::Vector2d(1, 1), 1e-6);
  const Eigen::Vector2d other = (by_area.candidates()[0].position_m - Eigen::Vector2d(1, 1)).norm() > 1
                                    ? Eigen::Vector2d(by_area.candidates()[0].position_m)
                                    : Eigen::Vector2d(by_area.candidates()[1].position_m);
  ChanOptions wide;
  wide.prior.work_area_min_m = Eigen::Vector2d(-50, -50);
  wide.prior.work_area_max_m = Eigen::Vector2d(250, 250);
  wide.prior.last_fix_m = other + Eigen::Vector2d(0.2, 0.0);
  ChanSolver by_last(wide);
  ASSERT_TRUE(by_last.compute(anchors, m));
  test::expectNear(by_last.result().position_m, other, 1e-6);
  ChanOptions rail = wide;
  rail.prior.last_fix_m.resize(0);
  rail.prior.rail_distance_m = [](const Eigen::VectorXd& x) { return std::abs(x[1] - 1.0); };  // rail y = 1
  ChanSolver by_rail(rail);
  ASSERT_TRUE(by_rail.compute(anchors, m));
  test::expectNear(by_rail.result().position_m, Eigen::Vector2d(1, 1), 1e-6);
}

TEST(ChanSolverTest, KnownHeightMinimalNeedsOnlyThreeAnchors) {
  Eigen::MatrixXd anchors(3, 3);
  anchors << 0, 10, 0, 0, 0, 10, 3.0, 2.5, 2.8;
  const Eigen::Vector3d truth(4, 3, 0.6);
  const TdoaMeasurement m = noiseFree(anchors, referencePairs(3), truth, perDifferenceCovariance(2, 0.05));
  ChanOptions options;
  options.known_z_m = 0.6;
  ChanSolver chan(options);
  ASSERT_TRUE(chan.compute(anchors, m)) << chan.result().detail;
  EXPECT_EQ(chan.result().branch, SolverBranch::ChanMinimal);
  test::expectNear(chan.result().position_m, truth, 1e-6);
  EXPECT_EQ(chan.result().covariance.rows(), 3);
  EXPECT_EQ(chan.result().covariance(2, 2), 0.0);
}

TEST(ChanSolverTest, StageTwoFallsBackToStageOneOnTheReferenceLine) {
  // Exactly on x = x_ref the stage-2 weight 1/u_x is undefined.
  const Eigen::MatrixXd anchors = experimentAnchors(4, 200.0);
  const TdoaMeasurement m = noiseFree(anchors, referencePairs(4), Eigen::Vector2d(0.0, 120.0),
                                      perDifferenceCovariance(3, 0.1));
  ChanSolver chan;
  ASSERT_TRUE(chan.compute(anchors, m)) << chan.result().detail;
  EXPECT_EQ(chan.result().branch, SolverBranch::ChanStage1);
  test::expectNear(chan.result().position_m, Eigen::Vector2d(0.0, 120.0), 1e-6);
}

TEST(RobustSolverTest, AgreesWithConvergedTaylorOnNoisyData) {
  const Eigen::MatrixXd anchors = room();
  std::mt19937_64 rng(7);
  RobustSolver robust;
  TaylorOptions tight;
  tight.step_tolerance_m = 1e-10;
  TaylorSolver taylor(tight);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d truth(1 + 6 * (trial % 5) / 5.0, 1 + (trial % 7) * 0.6, 0.5 + 0.04 * trial);
    const TdoaMeasurement m = simulateTdoa(anchors, truth, 0.1, rng);
    ASSERT_TRUE(robust.compute(anchors, m)) << robust.result().detail;
    ASSERT_TRUE(taylor.compute(anchors, m, truth));
    test::expectNear(robust.result().position_m, taylor.result().position_m, 1e-5);
    EXPECT_LE(robust.result().iterations, robust.options().refine_iterations);
    EXPECT_FALSE(robust.candidates().empty());
    // The covariance is the linearised one at the fix.
    EXPECT_TRUE(robust.result().covariance.isApprox(robust.result().covariance.transpose()));
  }
}

}  // namespace
}  // namespace rail_planner::uwb
