#pragma once

#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb {

// Noise covariances Q for TDOA range differences (metres²). Which one applies
// depends on where the noise enters: per anchor (arrival times, TOA-like), per
// difference (the convention of Chan & Ho 1994 and of the paper's experiment,
// ERRATA 15) or per pair (TDOA2 / TDOA3 packets, each pair measured on its own).

/// Reference form, i.i.d. per-anchor range noise σ: Q = σ²(I + 11ᵀ), since
/// r_i = n_i − n_1 shares n_1. Each difference then has variance 2σ².
/// @param count m = N − 1 differences (≥ 1)
/// @param sigma_anchor_m σ > 0
/// @throw std::invalid_argument on count < 1 or σ not positive and finite
Eigen::MatrixXd perAnchorCovariance(Eigen::Index count, double sigma_anchor_m);

/// Reference form, each difference with standard deviation σ and correlation
/// 0.5: Q = σ²/2 (I + 11ᵀ) (per-anchor noise σ/√2).
/// @throw std::invalid_argument as perAnchorCovariance
Eigen::MatrixXd perDifferenceCovariance(Eigen::Index count, double sigma_difference_m);

/// Any pairs, i.i.d. per-anchor noise σ: Q = σ² P Pᵀ with P the incidence
/// matrix (+1 at b, −1 at a). Equals perAnchorCovariance for the reference form.
/// @throw std::invalid_argument on a bad σ or a negative index
Eigen::MatrixXd pairCovarianceFromAnchorNoise(const std::vector<AnchorPair>& pairs,
                                              double sigma_anchor_m);

/// Any pairs, each measured independently with standard deviation σ: Q = σ² I.
/// @throw std::invalid_argument as perAnchorCovariance
Eigen::MatrixXd independentPairCovariance(Eigen::Index count, double sigma_pair_m);

}  // namespace rail_planner::uwb
