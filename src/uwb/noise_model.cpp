#include "rail_planner/uwb/noise_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rail_planner::uwb {
namespace {

void checkSigma(const char* where, double sigma) {
  if (!std::isfinite(sigma) || sigma <= 0.0) {
    throw std::invalid_argument(std::string("[") + where + "] sigma must be positive and finite, got " +
                                std::to_string(sigma));
  }
}

void checkCount(const char* where, Eigen::Index count) {
  if (count < 1) {
    throw std::invalid_argument(std::string("[") + where + "] need at least one difference, got " +
                                std::to_string(count));
  }
}

}  // namespace

Eigen::MatrixXd perAnchorCovariance(Eigen::Index count, double sigma_anchor_m) {
  checkCount("perAnchorCovariance", count);
  checkSigma("perAnchorCovariance", sigma_anchor_m);
  const double variance = sigma_anchor_m * sigma_anchor_m;
  Eigen::MatrixXd q = Eigen::MatrixXd::Constant(count, count, variance);
  q.diagonal().array() += variance;
  return q;
}

Eigen::MatrixXd perDifferenceCovariance(Eigen::Index count, double sigma_difference_m) {
  checkCount("perDifferenceCovariance", count);
  checkSigma("perDifferenceCovariance", sigma_difference_m);
  return perAnchorCovariance(count, sigma_difference_m / std::sqrt(2.0));
}

Eigen::MatrixXd pairCovarianceFromAnchorNoise(const std::vector<AnchorPair>& pairs,
                                              double sigma_anchor_m) {
  checkCount("pairCovarianceFromAnchorNoise", static_cast<Eigen::Index>(pairs.size()));
  checkSigma("pairCovarianceFromAnchorNoise", sigma_anchor_m);
  const auto m = static_cast<Eigen::Index>(pairs.size());
  Eigen::MatrixXd q(m, m);
  // (P Pᵀ)_kl = [b_k = b_l] + [a_k = a_l] − [b_k = a_l] − [a_k = b_l].
  for (Eigen::Index k = 0; k < m; ++k) {
    const AnchorPair& pk = pairs[static_cast<std::size_t>(k)];
    if (pk.a < 0 || pk.b < 0) throw std::invalid_argument("[pairCovarianceFromAnchorNoise] negative index");
    for (Eigen::Index l = 0; l < m; ++l) {
      const AnchorPair& pl = pairs[static_cast<std::size_t>(l)];
      q(k, l) = (pk.b == pl.b) + (pk.a == pl.a) - (pk.b == pl.a) - (pk.a == pl.b);
    }
  }
  return sigma_anchor_m * sigma_anchor_m * q;
}

Eigen::MatrixXd independentPairCovariance(Eigen::Index count, double sigma_pair_m) {
  checkCount("independentPairCovariance", count);
  checkSigma("independentPairCovariance", sigma_pair_m);
  return Eigen::MatrixXd::Identity(count, count) * (sigma_pair_m * sigma_pair_m);
}

}  // namespace rail_planner::uwb
