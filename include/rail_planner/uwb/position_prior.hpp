#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace rail_planner::uwb {

/**
 * What we know about where the tag can be, used to choose between the two
 * roots of Chan's closed form (ERRATA 17) and to break ties.
 *
 * Candidates are ranked by, in order: inside the work area; nearer the rail
 * (when `rail_distance_m` is set; distances within `rail_tie_m` count as
 * equal); nearer the last fix (when set); nearer the work area's centre.
 */
struct PositionPrior {
  /// Work area corners (metres). Empty: the bounding box of the anchors. A box
  /// with fewer dimensions than the position constrains only its first ones
  /// (e.g. an x-y box for a 3-D solve).
  Eigen::VectorXd work_area_min_m;
  Eigen::VectorXd work_area_max_m;
  /// The previous fix of this tag; empty: none.
  Eigen::VectorXd last_fix_m;
  /// Distance from a position to the rail (e.g. from a TrackMap); empty: unused.
  std::function<double(const Eigen::VectorXd&)> rail_distance_m;
  /// Rail distances closer than this are a tie.
  double rail_tie_m = 0.5;
};

/// The candidate the prior prefers.
/// @param candidates positions of equal dimension (at least one)
/// @param prior the prior
/// @param anchors D×N anchors, for the default work area
/// @return an index into candidates
/// @throw std::invalid_argument when candidates is empty
std::size_t choosePreferred(const std::vector<Eigen::VectorXd>& candidates,
                            const PositionPrior& prior, const Eigen::MatrixXd& anchors);

}  // namespace rail_planner::uwb
