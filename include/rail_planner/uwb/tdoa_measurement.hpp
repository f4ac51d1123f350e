#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace rail_planner::uwb {

/**
 * An ordered anchor pair. Its range difference is d_b − d_a: distance to anchor
 * b minus distance to anchor a (the UTIL `idA,idB,tdoa_meas` convention; with
 * a = reference it is Chan's r_b1 = R_b − R_1).
 */
struct AnchorPair {
  int a = 0;
  int b = 0;
};

/**
 * One cycle of TDOA measurements: range differences for anchor pairs and their
 * covariance Q (metres²). Anchors are the columns of a D×N matrix (D = 2 or 3)
 * passed alongside; pair indices are column indices.
 *
 * Two shapes are common: the reference form (every pair is (ref, i), as Chan
 * needs) and arbitrary pairs (TDOA2 chains, TDOA3 systems). Taylor and the
 * robust solver take either; Chan converts arbitrary pairs with
 * toReferenceForm().
 */
struct TdoaMeasurement {
  std::vector<AnchorPair> pairs;
  Eigen::VectorXd range_diff_m;  ///< range_diff_m[k] = d_{pairs[k].b} − d_{pairs[k].a}
  Eigen::MatrixXd covariance;    ///< Q, m×m symmetric positive definite

  Eigen::Index size() const { return range_diff_m.size(); }
};

/// The pairs (reference, i) for every anchor i != reference, in increasing i.
/// @param anchor_count N ≥ 1
/// @param reference 0 ≤ reference < N
/// @return N − 1 pairs
/// @throw std::invalid_argument on a bad count or reference
std::vector<AnchorPair> referencePairs(int anchor_count, int reference = 0);

/// A reference-form measurement r_k = d_{i_k} − d_reference (i_k: the anchors
/// other than the reference, increasing).
/// @param anchor_count N
/// @param range_diff_m the N − 1 differences
/// @param covariance their Q (N−1)×(N−1)
/// @param reference the reference anchor
/// @return the measurement (its content is validated by the solvers, not here)
/// @throw std::invalid_argument on a bad count or reference
TdoaMeasurement makeReferenceMeasurement(int anchor_count, const Eigen::VectorXd& range_diff_m,
                                         const Eigen::MatrixXd& covariance, int reference = 0);

/// The reference anchor when every pair is (ref, i) with distinct i != ref.
/// @return the reference, or nullopt for any other shape (including no pairs)
std::optional<int> referenceAnchorOf(const std::vector<AnchorPair>& pairs);

/// Noise-free range differences for position x.
/// @param anchors D×N, one anchor per column
/// @param pairs indices into the anchors' columns
/// @param x position, size D
/// @return one value per pair: |x − s_b| − |x − s_a|
/// @throw std::invalid_argument on a size mismatch or an index out of range
Eigen::VectorXd predictRangeDifferences(const Eigen::MatrixXd& anchors,
                                        const std::vector<AnchorPair>& pairs,
                                        const Eigen::VectorXd& x);

/// Jacobian of predictRangeDifferences: row k = (x − s_b)ᵀ/|x − s_b| − (x − s_a)ᵀ/|x − s_a|
/// (a zero distance contributes a zero gradient).
/// @return m×D
/// @throw std::invalid_argument as predictRangeDifferences
Eigen::MatrixXd rangeDifferenceJacobian(const Eigen::MatrixXd& anchors,
                                        const std::vector<AnchorPair>& pairs,
                                        const Eigen::VectorXd& x);

/**
 * Converts arbitrary pairs to the reference form by linear best unbiased
 * estimation: with P the pairs' incidence matrix (+1 at b, −1 at a) with the
 * reference column removed, û = (PᵀQ⁻¹P)⁻¹PᵀQ⁻¹r and Cov(û) = (PᵀQ⁻¹P)⁻¹. A chain
 * (0,1),(1,2),… gives the chained sums; a closed loop averages its redundancy.
 *
 * Only anchors connected to the reference through the pairs are kept.
 * @param measurement any pairs with SPD covariance
 * @param anchor_count N (pair indices must be below it)
 * @param reference the reference anchor; nullopt picks the best-connected
 *        anchor of the largest connected component
 * @return the reference-form measurement, or nullopt when the input is invalid
 *         (bad indices, sizes, non-finite values, Q not SPD) or fewer than two
 *         anchors are connected to the reference
 */
std::optional<TdoaMeasurement> toReferenceForm(const TdoaMeasurement& measurement,
                                               int anchor_count,
                                               std::optional<int> reference = std::nullopt);

/// A copy without measurement `index` (row and column removed from Q).
/// @throw std::out_of_range on a bad index
TdoaMeasurement withoutMeasurement(const TdoaMeasurement& measurement, Eigen::Index index);

}  // namespace rail_planner::uwb
