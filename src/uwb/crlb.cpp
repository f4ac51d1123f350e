#include "rail_planner/uwb/crlb.hpp"

#include <Eigen/Cholesky>

#include "internal/problem.hpp"

namespace rail_planner::uwb {
namespace {

template <int D>
std::optional<Eigen::MatrixXd> crlbImpl(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                                        const Eigen::VectorXd& x, const std::optional<double>& known_z) {
  internal::Problem<D> problem;
  if (internal::buildProblem<D>(anchors, measurement, known_z, problem).status != SolverStatus::Success) {
    return std::nullopt;
  }
  const auto p = problem.fromOutput(x);
  if (!p) return std::nullopt;
  const auto jacobian = problem.whitenedJacobian(*p);
  const Eigen::Matrix<double, D, D> information = jacobian.transpose() * jacobian;
  const Eigen::LDLT<Eigen::Matrix<double, D, D>> ldlt(information);
  if (!internal::isRegular(ldlt)) return std::nullopt;
  return problem.covarianceToOutput(ldlt.solve(Eigen::Matrix<double, D, D>::Identity()));
}

}  // namespace

std::optional<Eigen::MatrixXd> tdoaCrlb(const Eigen::MatrixXd& anchors, const std::vector<AnchorPair>& pairs,
                                        const Eigen::MatrixXd& covariance, const Eigen::VectorXd& x,
                                        std::optional<double> known_z_m) {
  TdoaMeasurement measurement;
  measurement.pairs = pairs;
  measurement.range_diff_m = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(pairs.size()));
  measurement.covariance = covariance;
  return tdoaCrlb(anchors, measurement, x, known_z_m);
}

std::optional<Eigen::MatrixXd> tdoaCrlb(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                                        const Eigen::VectorXd& x, std::optional<double> known_z_m) {
  switch (internal::solveDimension(anchors, known_z_m)) {
    case 2: return crlbImpl<2>(anchors, measurement, x, known_z_m);
    case 3: return crlbImpl<3>(anchors, measurement, x, known_z_m);
    default: return std::nullopt;
  }
}

}  // namespace rail_planner::uwb
