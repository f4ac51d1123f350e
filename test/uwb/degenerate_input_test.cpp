// Bad geometry and bad input are statuses: never an exception, never a NaN.
#include <gtest/gtest.h>

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/noise_model.hpp"
#include "rail_planner/uwb/robust_solver.hpp"
#include "rail_planner/uwb/taylor_solver.hpp"
#include "rail_planner/uwb/tdoa_solver.hpp"

namespace rail_planner::uwb {
namespace {

/// Runs all three solvers; each must give `expected` with no NaN anywhere.
void expectStatus(const Eigen::MatrixXd& anchors, const TdoaMeasurement& m, SolverStatus expected,
                  std::optional<double> known_z = std::nullopt) {
  for (SolverMethod method : {SolverMethod::Chan, SolverMethod::Taylor, SolverMethod::Robust}) {
    SCOPED_TRACE(toString(method));
    SolveOptions options;
    options.method = method;
    options.known_z_m = known_z;
    SolverResult result;
    EXPECT_NO_THROW(result = solveTdoa(anchors, m, options));
    EXPECT_EQ(result.status, expected) << toString(result.status) << ": " << result.detail;
    EXPECT_FALSE(static_cast<bool>(result));
    EXPECT_TRUE(result.position_m.allFinite());
    EXPECT_TRUE(result.covariance.allFinite());
    EXPECT_FALSE(result.detail.empty());
  }
}

Eigen::MatrixXd square() {
  Eigen::MatrixXd anchors(2, 4);
  anchors << 0, 0, 10, 10, 0, 10, 0, 10;
  return anchors;
}

TdoaMeasurement referenceMeasurement(const Eigen::MatrixXd& anchors, const Eigen::VectorXd& x) {
  const int n = static_cast<int>(anchors.cols());
  const auto pairs = referencePairs(n);
  return makeReferenceMeasurement(n, predictRangeDifferences(anchors, pairs, x),
                                  perDifferenceCovariance(n - 1, 0.1));
}

TEST(DegenerateInputTest, CollinearAnchors) {
  Eigen::MatrixXd anchors(2, 4);
  anchors << 0, 5, 10, 15, 0, 0, 0, 0;
  expectStatus(anchors, referenceMeasurement(anchors, Eigen::Vector2d(3, 4)),
               SolverStatus::DegenerateGeometry);
}

TEST(DegenerateInputTest, CoplanarAnchorsIn3D) {
  Eigen::MatrixXd anchors(3, 5);
  anchors << 0, 10, 0, 10, 5, 0, 0, 10, 10, 5, 2, 2, 2, 2, 2;
  expectStatus(anchors, referenceMeasurement(anchors, Eigen::Vector3d(3, 4, 1)),
               SolverStatus::DegenerateGeometry);
}

TEST(DegenerateInputTest, CoplanarCeilingAnchorsAreFineWithAKnownHeight) {
  Eigen::MatrixXd anchors(3, 4);
  anchors << 0, 10, 0, 10, 0, 0, 10, 10, 3, 3, 3, 3;
  const TdoaMeasurement m = referenceMeasurement(anchors, Eigen::Vector3d(3, 4, 1));
  SolveOptions options;
  options.known_z_m = 1.0;
  const SolverResult result = solveTdoa(anchors, m, options);
  ASSERT_TRUE(result) << result.detail;
  EXPECT_NEAR((result.position_m - Eigen::Vector3d(3, 4, 1)).norm(), 0.0, 1e-6);
}

TEST(DegenerateInputTest, CoincidentAnchors) {
  Eigen::MatrixXd anchors = square();
  anchors.col(2) = anchors.col(1);
  expectStatus(anchors, referenceMeasurement(anchors, Eigen::Vector2d(3, 4)),
               SolverStatus::DegenerateGeometry);
}

TEST(DegenerateInputTest, NaNMeasurementAnchorAndCovariance) {
  TdoaMeasurement m = referenceMeasurement(square(), Eigen::Vector2d(3, 4));
  TdoaMeasurement bad_value = m;
  bad_value.range_diff_m[1] = NAN;
  expectStatus(square(), bad_value, SolverStatus::InvalidInput);
  TdoaMeasurement bad_q = m;
  bad_q.covariance(0, 0) = INFINITY;
  expectStatus(square(), bad_q, SolverStatus::InvalidInput);
  Eigen::MatrixXd anchors = square();
  anchors(0, 3) = NAN;
  expectStatus(anchors, m, SolverStatus::InvalidInput);
}

TEST(DegenerateInputTest, TooFewMeasurements) {
  const Eigen::MatrixXd anchors = square();
  TdoaMeasurement m;
  m.pairs = {{0, 1}};
  m.range_diff_m = Eigen::VectorXd::Constant(1, 0.5);
  m.covariance = Eigen::MatrixXd::Identity(1, 1) * 0.01;
  expectStatus(anchors, m, SolverStatus::InvalidInput);
  expectStatus(anchors, TdoaMeasurement{}, SolverStatus::InvalidInput);
}

TEST(DegenerateInputTest, BadShapesIndicesAndCovariance) {
  const Eigen::MatrixXd anchors = square();
  const TdoaMeasurement good = referenceMeasurement(anchors, Eigen::Vector2d(3, 4));
  TdoaMeasurement bad_index = good;
  bad_index.pairs[2].b = 9;
  expectStatus(anchors, bad_index, SolverStatus::InvalidInput);
  TdoaMeasurement self_pair = good;
  self_pair.pairs[2] = {1, 1};
  expectStatus(anchors, self_pair, SolverStatus::InvalidInput);
  TdoaMeasurement not_spd = good;
  not_spd.covariance = -not_spd.covariance;
  expectStatus(anchors, not_spd, SolverStatus::InvalidInput);
  TdoaMeasurement asymmetric = good;
  asymmetric.covariance(0, 1) += 1.0;
  expectStatus(anchors, asymmetric, SolverStatus::InvalidInput);
  TdoaMeasurement wrong_size = good;
  wrong_size.covariance = Eigen::MatrixXd::Identity(2, 2);
  expectStatus(anchors, wrong_size, SolverStatus::InvalidInput);
  expectStatus(Eigen::MatrixXd::Zero(4, 4), good, SolverStatus::InvalidInput);
  // A known height needs 3-D anchors.
  expectStatus(anchors, good, SolverStatus::InvalidInput, 1.0);
}

TEST(DegenerateInputTest, TaylorIterationCapIsNoConvergenceWithAFinitePosition) {
  const Eigen::MatrixXd anchors = square();
  const TdoaMeasurement m = referenceMeasurement(anchors, Eigen::Vector2d(3, 4));
  TaylorOptions options;
  options.max_iterations = 1;
  options.step_tolerance_m = 0.0;
  TaylorSolver taylor(options);
  taylor.compute(anchors, m, Eigen::Vector2d(40, -30));
  EXPECT_EQ(taylor.info(), SolverStatus::NoConvergence);
  EXPECT_EQ(taylor.result().iterations, 1);
  ASSERT_EQ(taylor.result().position_m.size(), 2);
  EXPECT_TRUE(taylor.result().position_m.allFinite());
  // A bad start is invalid input.
  taylor.compute(anchors, m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(taylor.info(), SolverStatus::InvalidInput);
}

TEST(DegenerateInputTest, ContractViolationsInOptionsThrow) {
  TaylorOptions taylor;
  taylor.max_iterations = 0;
  EXPECT_THROW(TaylorSolver{taylor}, std::invalid_argument);
  ChanOptions chan;
  chan.stage1_reweights = -1;
  EXPECT_THROW(ChanSolver{chan}, std::invalid_argument);
  RobustOptions robust;
  robust.refine_iterations = -1;
  EXPECT_THROW(RobustSolver{robust}, std::invalid_argument);
}

}  // namespace
}  // namespace rail_planner::uwb
