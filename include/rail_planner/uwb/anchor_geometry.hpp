#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/solver_result.hpp"

namespace rail_planner::uwb {

/// The verdict of checkAnchorGeometry().
struct AnchorGeometryCheck {
  SolverStatus status = SolverStatus::Success;  ///< Success, DegenerateGeometry or InvalidInput
  std::string detail;                           ///< why, when not Success
};

/**
 * Whether a set of anchors can fix a position in `dimension` unknowns: all
 * finite, no two closer than `coincidence_m`, and spanning `dimension`
 * directions (not collinear in 2-D, not coplanar in 3-D).
 * @param anchors K×N anchor coordinates (K ≥ dimension; only the first
 *        `dimension` rows are used, e.g. x-y for a known height)
 * @param used the anchor columns to check
 * @param dimension 2 or 3
 * @param coincidence_m anchors closer than this coincide
 * @return the verdict; never throws
 */
AnchorGeometryCheck checkAnchorGeometry(const Eigen::MatrixXd& anchors, const std::vector<int>& used,
                                        int dimension, double coincidence_m = 1e-6);

}  // namespace rail_planner::uwb
