#pragma once

#include <optional>

#include <Eigen/Core>

#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb {

/// Options of TaylorSolver.
struct TaylorOptions {
  /// Outer iterations before NoConvergence.
  int max_iterations = 20;
  /// Converged when a step is shorter than this.
  double step_tolerance_m = 1e-6;
  /// Initial Levenberg–Marquardt damping λ (relative to diag(JᵀWJ)); it shrinks
  /// ×10 on every accepted step and grows ×10 on a rejected one. 0: plain
  /// Gauss–Newton steps until one fails to lower the cost.
  double initial_damping = 1e-3;
  /// The tag's known height: solve x, y only. Needs 3-D anchors.
  std::optional<double> known_z_m;
};

/**
 * Taylor-series (Foy) TDOA solver: damped Gauss–Newton on the weighted
 * residual (r − f(x))ᵀ Q⁻¹ (r − f(x)), Jacobian rows
 * (x − s_b)ᵀ/|x − s_b| − (x − s_a)ᵀ/|x − s_a|. Takes any anchor pairs
 * (reference form, chains, TDOA3). It needs a start: given, or the centroid of
 * the anchors used. From a poor start it can settle in a wrong local minimum;
 * RobustSolver seeds it with Chan.
 */
class TaylorSolver {
 public:
  /// @throw std::invalid_argument on max_iterations < 1, a negative tolerance or damping
  explicit TaylorSolver(TaylorOptions options = {});

  /// Solves from `initial_m` (size D, or 2 / 3 with a known height).
  /// @return *this; read result(). Never throws for bad input: see the status.
  TaylorSolver& compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement,
                        const Eigen::VectorXd& initial_m);
  /// Solves from the centroid of the anchors the pairs use.
  TaylorSolver& compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement);

  SolverStatus info() const { return result_.status; }
  const SolverResult& result() const { return result_; }
  const TaylorOptions& options() const { return options_; }
  explicit operator bool() const { return static_cast<bool>(result_); }

 private:
  TaylorOptions options_;
  SolverResult result_;
};

}  // namespace rail_planner::uwb
