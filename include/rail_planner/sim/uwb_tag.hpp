#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "rail_planner/track/track_map.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::sim {

/**
 * Anchors for a track that has no anchor file: the four corners of its
 * bounding box, `margin_m` outside it, at `low_z_m`, and the four midpoints of
 * its sides at `high_z_m` (two heights, so a 3-D solve is not degenerate),
 * ids 0 to 7. A planner and its robots that both use it agree on the table.
 * @param map the track (at least one station)
 * @param margin_m how far outside the stations, >= 0
 * @param low_z_m the corners' height
 * @param high_z_m the midpoints' height (!= low_z_m)
 * @return the table, 3×8
 * @throw std::invalid_argument on a map without stations, a negative or
 *        non-finite margin, or equal or non-finite heights
 */
uwb::AnchorTable anchorsAroundTrack(const track::TrackMap& map, double margin_m = 5.0, double low_z_m = 3.0,
                                    double high_z_m = 6.0);

/**
 * A robot's UWB tag: one TDOA cycle of a tag at a known point, with the
 * uwb module's noise model for i.i.d. per-anchor range noise σ (arrival-time
 * noise): r_k = |x − s_b| − |x − s_a| + n_b − n_a, Q = σ² P Pᵀ
 * (uwb::pairCovarianceFromAnchorNoise). The pairs are the reference form
 * (anchor column 0, i) for every other anchor.
 */
class UwbTag {
 public:
  /**
   * @param anchors the anchor table (2-D or 3-D; at least two anchors)
   * @param sigma_m σ of each anchor's range noise, > 0
   * @param height_m the tag's height (used when the anchors are 3-D)
   * @param seed the noise's seed
   * @throw std::invalid_argument on fewer than two anchors, rows other than
   *        2 or 3, or σ or the height not finite (σ also > 0)
   */
  UwbTag(uwb::AnchorTable anchors, double sigma_m, double height_m, std::uint64_t seed);

  /// @param position_m the tag's point on the floor plan
  /// @return one cycle: pairs (columns of the anchor table), range differences and Q
  uwb::TdoaMeasurement measure(const Eigen::Vector2d& position_m);

  const uwb::AnchorTable& anchors() const { return anchors_; }

 private:
  uwb::AnchorTable anchors_;
  double sigma_m_;
  double height_m_;
  std::vector<uwb::AnchorPair> pairs_;
  Eigen::MatrixXd covariance_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace rail_planner::sim
