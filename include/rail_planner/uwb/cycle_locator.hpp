#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/outlier_filter.hpp"
#include "rail_planner/uwb/solver_result.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner/uwb/tdoa_solver.hpp"

namespace rail_planner::uwb {

/// Options of locateCycles().
struct LocateOptions {
  /// A cycle is every row within this many seconds of its first row.
  double window_s = 0.02;
  /// Standard deviation of one pair measurement (pairs independent: Q = σ² I).
  double sigma_pair_m = 0.1;
  SolveOptions solve;
  OutlierFilterOptions outliers;
  bool reject_outliers = true;
  /// Use the previous successful fix as prior (last fix) for the next cycle.
  bool track_last_fix = true;
};

/// One cycle's fix.
struct CycleFix {
  double t_s = 0.0;                  ///< mean time of the cycle's rows
  SolverResult result;
  int measurements = 0;              ///< rows in the cycle with known anchors
  int rejected = 0;                  ///< rows the outlier filter removed
  bool consistent = true;
  std::optional<Eigen::Vector3d> truth_m;  ///< mean ground truth of the rows, when present
};

/// Accuracy of fixes against ground truth.
struct LocateSummary {
  int cycles = 0;
  int successes = 0;
  int with_truth = 0;     ///< successful fixes with ground truth
  double rmse_xy_m = 0.0;
  double rmse_3d_m = 0.0;
  double mean_rejected = 0.0;
};

/**
 * Groups rows into cycles by time window, solves each cycle (pairs as
 * measured, Q = σ² I) with outlier rejection, and returns one fix per cycle.
 * Rows naming unknown anchors or a == b are skipped.
 * @param anchors the anchor table
 * @param records rows sorted by time
 * @param options window, noise, method
 * @return fixes in time order
 * @throw std::invalid_argument on a non-positive window or σ
 */
std::vector<CycleFix> locateCycles(const AnchorTable& anchors, const std::vector<TdoaRecord>& records,
                                   const LocateOptions& options = {});

/// RMSE of the successful fixes with ground truth (xy and 3-D; for 2-D
/// anchors both are the xy figure).
LocateSummary summarizeFixes(const std::vector<CycleFix>& fixes);

}  // namespace rail_planner::uwb
