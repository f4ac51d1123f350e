#include "rail_planner/uwb/anchor_geometry.hpp"

#include <Eigen/Eigenvalues>

namespace rail_planner::uwb {

AnchorGeometryCheck checkAnchorGeometry(const Eigen::MatrixXd& anchors, const std::vector<int>& used,
                                        int dimension, double coincidence_m) {
  if ((dimension != 2 && dimension != 3) || anchors.rows() < dimension) {
    return {SolverStatus::InvalidInput, "anchors have fewer rows than the dimension"};
  }
  for (int i : used) {
    if (i < 0 || i >= anchors.cols()) return {SolverStatus::InvalidInput, "anchor index out of range"};
    if (!anchors.col(i).topRows(dimension).allFinite()) {
      return {SolverStatus::InvalidInput, "anchor " + std::to_string(i) + " is not finite"};
    }
  }
  if (static_cast<int>(used.size()) < dimension + 1) {
    return {SolverStatus::InvalidInput, "need at least " + std::to_string(dimension + 1) + " anchors"};
  }
  for (std::size_t j = 0; j < used.size(); ++j) {
    for (std::size_t k = j + 1; k < used.size(); ++k) {
      // Coincidence is judged in full 3-D: two anchors above each other are
      // distinct even when only x-y is solved.
      if ((anchors.col(used[j]) - anchors.col(used[k])).norm() < coincidence_m) {
        return {SolverStatus::DegenerateGeometry,
                "anchors " + std::to_string(used[j]) + " and " + std::to_string(used[k]) + " coincide"};
      }
    }
  }
  // Spread of the anchors: eigenvalues of their scatter about the centroid
  // (fixed-size: this runs on every solve).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : used) centroid.head(dimension) += anchors.col(i).topRows(dimension);
  centroid /= static_cast<double>(used.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i : used) {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    offset.head(dimension) = anchors.col(i).topRows(dimension) - centroid.head(dimension);
    scatter += offset * offset.transpose();
  }
  double largest = 0.0;
  double smallest = 0.0;
  if (dimension == 2) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter.topLeftCorner<2, 2>(), Eigen::EigenvaluesOnly);
    largest = eigen.eigenvalues().maxCoeff();
    smallest = eigen.eigenvalues().minCoeff();
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter, Eigen::EigenvaluesOnly);
    largest = eigen.eigenvalues().maxCoeff();
    smallest = eigen.eigenvalues().minCoeff();
  }
  if (!(largest > 0.0) || smallest <= 1e-14 * largest) {
    return {SolverStatus::DegenerateGeometry,
            dimension == 2 ? "anchors are collinear" : "anchors are coplanar"};
  }
  return {};
}

}  // namespace rail_planner::uwb
