#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb {

/**
 * Cramér–Rao lower bound of an unbiased TDOA fix at x: (Jᵀ Q⁻¹ J)⁻¹ with J the
 * range-difference Jacobian. It depends on the physical noise, not on how the
 * differences are formed: the reference form against any reference anchor
 * with Q = σ²(I + 11ᵀ), or a spanning chain with Q = σ² P Pᵀ, give one bound.
 * @param anchors D×N anchors
 * @param pairs the measured pairs
 * @param covariance Q, m×m SPD
 * @param x the true position (size D; with a known height: 3-D or x-y)
 * @param known_z_m the tag's known height (3-D anchors): bound on x, y only,
 *        returned as 3×3 with zero z row and column
 * @return D×D (or 3×3 as above); nullopt when the input is invalid or the
 *         information matrix is singular
 */
std::optional<Eigen::MatrixXd> tdoaCrlb(const Eigen::MatrixXd& anchors,
                                        const std::vector<AnchorPair>& pairs,
                                        const Eigen::MatrixXd& covariance, const Eigen::VectorXd& x,
                                        std::optional<double> known_z_m = std::nullopt);

/// tdoaCrlb() with the pairs and Q of a measurement (its values are unused).
std::optional<Eigen::MatrixXd> tdoaCrlb(const Eigen::MatrixXd& anchors,
                                        const TdoaMeasurement& measurement,
                                        const Eigen::VectorXd& x,
                                        std::optional<double> known_z_m = std::nullopt);

}  // namespace rail_planner::uwb
