#pragma once

#include <string>

#include <Eigen/Core>

namespace rail_planner::uwb {

/// How a TDOA solve ended. Bad geometry and bad input are outcomes, not exceptions.
enum class SolverStatus {
  Success,             ///< a finite position and covariance
  DegenerateGeometry,  ///< coincident / collinear / coplanar anchors, or a singular system
  NoConvergence,       ///< the iteration cap was reached (position = last iterate)
  InvalidInput         ///< NaN/Inf, bad indices, wrong sizes, too few measurements, Q not SPD
};

/// "success", "degenerate_geometry", "no_convergence", "invalid_input".
const char* toString(SolverStatus status);

/// Which computation produced the reported position (for the robust solver:
/// which Chan candidate seeded the Taylor refinement).
enum class SolverBranch {
  None,         ///< nothing was produced
  ChanMinimal,  ///< closed form with D+1 anchors (quadratic in R1)
  ChanHo,       ///< Chan–Ho two-step WLS, stage 2
  ChanStage1,   ///< Chan–Ho stage 1 (stage 2 was invalid)
  Taylor        ///< Gauss–Newton from a given or default start
};

/// "none", "minimal", "chan_ho", "stage1", "taylor" (the spelling of the test vectors).
const char* toString(SolverBranch branch);

/**
 * The outcome of one TDOA fix.
 *
 * `position_m` has the dimension of the anchors (2 or 3; with a known height
 * it is 3-D with z = the known height). It never holds a NaN: it is empty when
 * no finite estimate exists (InvalidInput, DegenerateGeometry) and holds the
 * last finite iterate on NoConvergence.
 */
struct SolverResult {
  SolverStatus status = SolverStatus::InvalidInput;
  Eigen::VectorXd position_m;
  /// (Jᵀ Q⁻¹ J)⁻¹ at the position, metres²; empty with an empty position.
  /// With a known height its z row and column are zero.
  Eigen::MatrixXd covariance;
  /// Gauss–Newton iterations (0 for the closed forms).
  int iterations = 0;
  /// Weighted squared residual (r − f(x))ᵀ Q⁻¹ (r − f(x)) at the position (a χ² value
  /// with m − D degrees of freedom when Q is right).
  double residual = 0.0;
  SolverBranch branch = SolverBranch::None;
  /// A short reason when status != Success (empty otherwise).
  std::string detail;

  explicit operator bool() const { return status == SolverStatus::Success; }
};

}  // namespace rail_planner::uwb
