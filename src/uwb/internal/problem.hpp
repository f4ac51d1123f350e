#pragma once

// The solvers' common core: a TDOA problem in D unknowns (2 or 3), with the
// measurement noise whitened once by the Cholesky factor of Q. A known height
// turns 3-D anchors into a 2-D problem whose ranges carry a constant offset:
// R_i(p) = sqrt(|p − s_i|² + h_i), h_i = (z − z_i)². With h = 0 it is the plain
// problem, so Chan, Taylor and the CRLB need one implementation for all cases.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "rail_planner/uwb/anchor_geometry.hpp"
#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb::internal {

/// Ranges below this (metres) are clamped when dividing by them.
inline constexpr double kMinRange = 1e-12;

template <int D>
struct Problem {
  using Vec = Eigen::Matrix<double, D, 1>;
  using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, D>;

  Eigen::Matrix<double, D, Eigen::Dynamic> anchors;  ///< solve-space coordinates
  Eigen::VectorXd offset_sq;                          ///< h_i per anchor (0 without known height)
  std::vector<AnchorPair> pairs;
  Eigen::VectorXd r;
  Eigen::MatrixXd q_lower;  ///< L with Q = L Lᵀ
  Eigen::VectorXd sigma;    ///< sqrt(diag Q)
  std::vector<int> used;    ///< anchors named by the pairs, increasing
  double scale = 1.0;       ///< extent of the used anchors (≥ 1e-9)
  std::optional<double> known_z;
  int output_dim = D;

  Eigen::Index size() const { return r.size(); }

  double range(int i, const Vec& p) const {
    return std::sqrt((p - anchors.col(i)).squaredNorm() + offset_sq[i]);
  }

  /// L⁻¹ (r − f(p)).
  Eigen::VectorXd whitenedResidual(const Vec& p) const {
    Eigen::VectorXd e(r.size());
    for (Eigen::Index k = 0; k < r.size(); ++k) {
      e[k] = r[k] - (range(pairs[k].b, p) - range(pairs[k].a, p));
    }
    q_lower.triangularView<Eigen::Lower>().solveInPlace(e);
    return e;
  }

  /// (r − f(p))ᵀ Q⁻¹ (r − f(p)).
  double cost(const Vec& p) const { return whitenedResidual(p).squaredNorm(); }

  /// L⁻¹ J(p).
  Jacobian whitenedJacobian(const Vec& p) const {
    Jacobian jacobian(r.size(), D);
    for (Eigen::Index k = 0; k < r.size(); ++k) {
      const int a = pairs[k].a;
      const int b = pairs[k].b;
      const double range_a = std::max(range(a, p), kMinRange);
      const double range_b = std::max(range(b, p), kMinRange);
      jacobian.row(k) =
          ((p - anchors.col(b)) / range_b - (p - anchors.col(a)) / range_a).transpose();
    }
    q_lower.triangularView<Eigen::Lower>().solveInPlace(jacobian);
    return jacobian;
  }

  /// The centroid of the anchors used.
  Vec centroid() const {
    Vec sum = Vec::Zero();
    for (int i : used) sum += anchors.col(i);
    return sum / static_cast<double>(used.size());
  }

  /// Solve space → the caller's position (appends the known height).
  Eigen::VectorXd toOutput(const Vec& p) const {
    Eigen::VectorXd x(output_dim);
    x.template head<D>() = p;
    if (output_dim > D) x[D] = *known_z;
    return x;
  }

  /// Caller's position (size D or output_dim) → solve space; nullopt on a bad size / NaN.
  std::optional<Vec> fromOutput(const Eigen::VectorXd& x) const {
    if ((x.size() != D && x.size() != output_dim) || !x.allFinite()) return std::nullopt;
    return Vec(x.template head<D>());
  }

  Eigen::MatrixXd covarianceToOutput(const Eigen::Matrix<double, D, D>& covariance) const {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(output_dim, output_dim);
    out.template topLeftCorner<D, D>() = covariance;
    return out;
  }
};

/// Whether an LDLT factorisation is numerically regular. Eigen's LDLT succeeds
/// on semi-definite matrices and solves them as a pseudo-inverse, and its
/// rcond() estimate then stays finite, so the pivots are checked directly.
template <typename Ldlt>
bool isRegular(const Ldlt& ldlt, double ratio = 1e-14) {
  if (ldlt.info() != Eigen::Success) return false;
  const auto pivots = ldlt.vectorD().cwiseAbs();
  const double largest = pivots.maxCoeff();
  return largest > 0.0 && std::isfinite(largest) && pivots.minCoeff() > ratio * largest &&
         ldlt.vectorD().minCoeff() > 0.0;
}

/// The number of unknowns for these anchors and height option: 2 or 3, or 0
/// when the anchors have neither 2 nor 3 rows or a height is given for 2-D anchors.
inline int solveDimension(const Eigen::MatrixXd& anchors, const std::optional<double>& known_z) {
  if (anchors.rows() == 2) return known_z ? 0 : 2;
  if (anchors.rows() == 3) return known_z ? 2 : 3;
  return 0;
}

struct BuildOutcome {
  SolverStatus status = SolverStatus::Success;
  std::string detail;
};

/// Validates the input and fills the problem. Never throws.
template <int D>
BuildOutcome buildProblem(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                          const std::optional<double>& known_z, Problem<D>& problem) {
  const auto invalid = [](std::string detail) {
    return BuildOutcome{SolverStatus::InvalidInput, std::move(detail)};
  };
  if (solveDimension(anchors, known_z) != D) return invalid("anchors must be 2×N or 3×N");
  if (known_z && !std::isfinite(*known_z)) return invalid("known height is not finite");
  if (!anchors.allFinite()) return invalid("non-finite anchor coordinate");
  const Eigen::Index m = measurement.range_diff_m.size();
  if (static_cast<Eigen::Index>(measurement.pairs.size()) != m) {
    return invalid("pair count differs from value count");
  }
  if (measurement.covariance.rows() != m || measurement.covariance.cols() != m) {
    return invalid("covariance is not m×m");
  }
  if (m < D) return invalid("too few measurements: need at least " + std::to_string(D));
  if (!measurement.range_diff_m.allFinite() || !measurement.covariance.allFinite()) {
    return invalid("non-finite measurement or covariance");
  }
  const int n = static_cast<int>(anchors.cols());
  std::vector<char> is_used(static_cast<std::size_t>(n), 0);
  for (const AnchorPair& pair : measurement.pairs) {
    if (pair.a < 0 || pair.b < 0 || pair.a >= n || pair.b >= n) {
      return invalid("pair index out of range");
    }
    if (pair.a == pair.b) return invalid("pair of an anchor with itself");
    is_used[static_cast<std::size_t>(pair.a)] = 1;
    is_used[static_cast<std::size_t>(pair.b)] = 1;
  }
  const Eigen::MatrixXd& q = measurement.covariance;
  const double q_scale = q.diagonal().cwiseAbs().maxCoeff();
  if (!(q_scale > 0.0) || (q - q.transpose()).cwiseAbs().maxCoeff() > 1e-9 * q_scale) {
    return invalid("covariance is not symmetric positive definite");
  }
  Eigen::LLT<Eigen::MatrixXd> llt(q);
  if (llt.info() != Eigen::Success) return invalid("covariance is not positive definite");

  problem.used.clear();
  for (int i = 0; i < n; ++i) {
    if (is_used[static_cast<std::size_t>(i)]) problem.used.push_back(i);
  }
  const AnchorGeometryCheck geometry = checkAnchorGeometry(anchors, problem.used, D);
  if (geometry.status != SolverStatus::Success) return {geometry.status, geometry.detail};

  problem.anchors = anchors.topRows<D>();
  problem.offset_sq = Eigen::VectorXd::Zero(n);
  problem.known_z = known_z;
  problem.output_dim = static_cast<int>(anchors.rows());
  if (known_z) {
    problem.offset_sq = (anchors.row(2).transpose().array() - *known_z).square().matrix();
  }
  problem.pairs = measurement.pairs;
  problem.r = measurement.range_diff_m;
  problem.q_lower = llt.matrixL();
  problem.sigma = q.diagonal().cwiseSqrt();
  Eigen::Matrix<double, D, 1> low = problem.anchors.col(problem.used.front());
  Eigen::Matrix<double, D, 1> high = low;
  for (int i : problem.used) {
    low = low.cwiseMin(problem.anchors.col(i));
    high = high.cwiseMax(problem.anchors.col(i));
  }
  problem.scale = std::max((high - low).norm(), 1e-9);
  return {};
}

/// Puts position, covariance (JᵀQ⁻¹J)⁻¹ and residual into `result` (status
/// Success), or DegenerateGeometry when the information matrix is singular at p.
template <int D>
void finishResult(const Problem<D>& problem, const typename Problem<D>::Vec& p,
                  SolverResult& result) {
  const auto jacobian = problem.whitenedJacobian(p);
  const Eigen::Matrix<double, D, D> information = jacobian.transpose() * jacobian;
  Eigen::LLT<Eigen::Matrix<double, D, D>> llt(information);
  const double trace = information.trace();
  // A singular Fisher information: the fix is not determined in some direction.
  if (llt.info() != Eigen::Success || !(trace > 0.0) ||
      llt.matrixL().toDenseMatrix().diagonal().minCoeff() <= 1e-7 * std::sqrt(trace)) {
    result.status = SolverStatus::DegenerateGeometry;
    result.detail = "information matrix singular at the estimate";
    result.position_m.resize(0);
    result.covariance.resize(0, 0);
    return;
  }
  const Eigen::Matrix<double, D, D> covariance =
      llt.solve(Eigen::Matrix<double, D, D>::Identity());
  result.status = SolverStatus::Success;
  result.detail.clear();
  result.position_m = problem.toOutput(p);
  result.covariance = problem.covarianceToOutput(covariance);
  result.residual = problem.cost(p);
}

/// A failed result with no position.
inline SolverResult failure(SolverStatus status, std::string detail) {
  SolverResult result;
  result.status = status;
  result.detail = std::move(detail);
  return result;
}

}  // namespace rail_planner::uwb::internal
