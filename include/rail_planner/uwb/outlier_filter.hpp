#pragma once

#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"
#include "rail_planner/uwb/tdoa_solver.hpp"

namespace rail_planner::uwb {

/// Options of OutlierFilter.
struct OutlierFilterOptions {
  /// A pair is impossible when |d_b − d_a| exceeds the anchors' separation
  /// |s_a − s_b| by more than this many of its standard deviations.
  double separation_sigmas = 3.0;
  /// Gate: the weighted residual must stay below the χ² quantile with m − D
  /// degrees of freedom at this probability.
  double gate_probability = 0.999;
  /// Measurements removed by residual gating, at most.
  int max_rejections = 2;
  /// Gating never removes a measurement when it would leave fewer than this
  /// many redundant ones (m − D), so the remaining fix can still be checked.
  int min_redundancy = 1;
};

/// The fix after rejection, and what was rejected.
struct FilteredFix {
  SolverResult result;
  /// Indices into the input measurement, in the order they were removed.
  std::vector<Eigen::Index> rejected;
  /// The final residual passed the gate (always true with no redundancy).
  bool consistent = true;
};

/**
 * Per-cycle outlier rejection: first drop pairs that no position can explain
 * (range difference larger than the anchors' separation), then solve and, while
 * the weighted residual fails the χ² gate, remove the one measurement whose
 * removal lowers the residual most (leave-one-out, re-solving each time).
 * With correlated reference-form noise, removing a difference removes that
 * anchor's information, as it should.
 */
class OutlierFilter {
 public:
  /// @throw std::invalid_argument on a probability outside (0, 1) or negative counts
  explicit OutlierFilter(OutlierFilterOptions options = {}, SolveOptions solve = {});

  /// Filters and solves one cycle. Never throws for bad input (see the status).
  FilteredFix solve(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement) const;

  const OutlierFilterOptions& options() const { return options_; }
  const SolveOptions& solveOptions() const { return solve_; }
  /// Replaces the solve options (e.g. a new last-fix prior per cycle).
  void setSolveOptions(const SolveOptions& solve) { solve_ = solve; }

 private:
  OutlierFilterOptions options_;
  SolveOptions solve_;
};

/// The χ² quantile: P(X ≤ q) = probability for X ~ χ²(dof) (closed forms for
/// dof 1 and 2; otherwise Newton on the regularised incomplete gamma function
/// from the Wilson–Hilferty approximation, to ~1e-10 relative).
/// @throw std::invalid_argument on dof < 1 or a probability outside (0, 1)
double chiSquareQuantile(double probability, int dof);

}  // namespace rail_planner::uwb
