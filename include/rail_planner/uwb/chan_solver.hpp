#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/position_prior.hpp"
#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb {

/// Options of ChanSolver.
struct ChanOptions {
  /// Stage-1 re-solves with B = diag(R_i) after the first solve with B = I.
  int stage1_reweights = 2;
  /// Chooses between valid roots of the closed form.
  PositionPrior prior;
  /// The tag's known height (a rail robot): solve x, y only. Needs 3-D anchors.
  std::optional<double> known_z_m;
  /// Root validity R1 ≥ 0 and R1 + r_i ≥ 0 is tested with this many standard
  /// deviations of slack (noise can push a true range slightly negative).
  double validity_sigmas = 3.0;
};

/// A position Chan's method produced, with its weighted residual.
struct ChanCandidate {
  Eigen::VectorXd position_m;
  SolverBranch branch = SolverBranch::None;
  double residual = 0.0;  ///< (r − f(x))ᵀ Q⁻¹ (r − f(x))
};

/**
 * Chan's TDOA method in 2-D or 3-D, any number of anchors.
 *
 * With the minimal number of measurements (D, i.e. 3 anchors in 2-D, 4 in
 * 3-D) it is the closed form of the paper's eqs. (17)–(21): x = p + q R1, a
 * quadratic in R1, both roots kept when valid (ERRATA 17) and the prior
 * deciding. With more it is the two-step WLS of Chan & Ho (1994): stage 1 on
 * [x; R1] weighted by (BQB)⁻¹, stage 2 on the squared offsets from the
 * reference anchor, falling back to stage 1 when stage 2 is invalid (a
 * negative square, or a coordinate at the reference's). Where the stage-1
 * system is singular (all range differences zero: the tag at the anchors'
 * circumcentre, e.g. the centre of the paper's square) it reports
 * DegenerateGeometry: use RobustSolver there.
 *
 * Arbitrary pairs are first converted with toReferenceForm(). Usage, as Eigen's
 * decompositions: `ChanSolver chan; if (chan.compute(anchors, m)) use(chan.result());`.
 */
class ChanSolver {
 public:
  /// @throw std::invalid_argument on negative reweights or validity slack
  explicit ChanSolver(ChanOptions options = {});

  /// Solves one cycle.
  /// @param anchors D×N (D = 2 or 3), one anchor per column
  /// @param measurement range differences and Q
  /// @return *this; read result(). Never throws for bad input: see the status.
  ChanSolver& compute(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement);

  /// The status of the last compute().
  SolverStatus info() const { return result_.status; }
  const SolverResult& result() const { return result_; }
  /// Every valid position the last compute() produced (both roots, stage 2, stage 1).
  const std::vector<ChanCandidate>& candidates() const { return candidates_; }
  const ChanOptions& options() const { return options_; }

  explicit operator bool() const { return static_cast<bool>(result_); }

 private:
  ChanOptions options_;
  SolverResult result_;
  std::vector<ChanCandidate> candidates_;
};

}  // namespace rail_planner::uwb
