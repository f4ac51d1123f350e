#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/position_prior.hpp"
#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb {

/// Options of RobustSolver.
struct RobustOptions {
  PositionPrior prior;
  std::optional<double> known_z_m;
  /// Stage-1 re-solves, as ChanOptions.
  int stage1_reweights = 2;
  double validity_sigmas = 3.0;
  /// Taylor iterations after the best candidate (they stop earlier at a step
  /// below step_tolerance_m).
  int refine_iterations = 4;
  double step_tolerance_m = 1e-6;
  /// When the refinement is cut off by refine_iterations, the result still
  /// counts as converged if the last step was shorter than this.
  double accept_step_m = 1e-3;
};

/**
 * The default TDOA solver: every Chan candidate (Chan–Ho stage 2, stage 1,
 * the closed-form roots on a well-conditioned minimal subset) → the one with
 * the lowest weighted residual (r − f(x))ᵀ Q⁻¹ (r − f(x)), the prior breaking
 * ties and deciding when there is no redundancy → a few Gauss–Newton steps.
 *
 * The closed forms are singular in different places (Chan–Ho at the anchors'
 * circumcentre and on lines through the reference anchor; the minimal form
 * where its quadratic degenerates), so one of them is always near the truth
 * and the Taylor steps take it to the maximum-likelihood fix, which attains
 * the CRLB at moderate noise. Takes any anchor pairs (the candidates come from
 * the reference form, the residual and refinement use the pairs as given).
 */
class RobustSolver {
 public:
  /// @throw std::invalid_argument on a negative option
  explicit RobustSolver(RobustOptions options = {});

  /// @return *this; read result(). Never throws for bad input: see the status.
  RobustSolver& compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement);

  SolverStatus info() const { return result_.status; }
  /// `branch` names the candidate that won; `iterations` the Taylor steps.
  const SolverResult& result() const { return result_; }
  /// The candidates that were compared (before refinement).
  const std::vector<ChanCandidate>& candidates() const { return candidates_; }
  const RobustOptions& options() const { return options_; }
  explicit operator bool() const { return static_cast<bool>(result_); }

 private:
  RobustOptions options_;
  SolverResult result_;
  std::vector<ChanCandidate> candidates_;
};

}  // namespace rail_planner::uwb
