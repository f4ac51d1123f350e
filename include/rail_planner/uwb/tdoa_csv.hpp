#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rail_planner::uwb {

/// Anchors read from `id,x,y,z` (or `id,x,y` for 2-D).
struct AnchorTable {
  std::vector<int> ids;
  Eigen::MatrixXd positions_m;  ///< D×N, column i is anchor ids[i]

  /// The column of anchor `id`, if any.
  std::optional<int> indexOf(int id) const;
};

/// One TDOA row: range_diff_m = d_B − d_A for anchors id_a, id_b.
struct TdoaRecord {
  double t_s = 0.0;
  int id_a = 0;
  int id_b = 0;
  double range_diff_m = 0.0;
  /// Ground truth when the file has tag_gt_x,tag_gt_y,tag_gt_z (or gt_x,gt_y,gt_z).
  std::optional<Eigen::Vector3d> truth_m;
};

/// Reads an anchor CSV with a header naming `id,x,y[,z]` (any column order).
/// @throw common::ConfigError naming the file and line on a missing column,
///        a bad number, a duplicate id or no anchors
AnchorTable loadAnchorsCsv(const std::string& path);

/// Reads TDOA rows. Headers `t,idA,idB,range_diff` and the UTIL slice's
/// `t_tdoa,idA,idB,tdoa_meas` are both accepted; extra columns are ignored.
/// Rows are returned sorted by time.
/// @throw common::ConfigError naming the file and line on a missing column or a bad number
std::vector<TdoaRecord> loadTdoaCsv(const std::string& path);

}  // namespace rail_planner::uwb
