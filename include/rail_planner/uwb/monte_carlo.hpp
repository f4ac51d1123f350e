#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rail_planner/uwb/tdoa_measurement.hpp"

namespace rail_planner::uwb {

/**
 * A noisy reference-form measurement of the true position x: per-anchor
 * Gaussian range noise with standard deviation σ/√2, so every difference has
 * standard deviation σ and Q = σ²/2 (I + 11ᵀ) (ERRATA 15: σ in metres).
 * @param anchors D×N anchors
 * @param x true position, size D
 * @param sigma_difference_m σ > 0
 * @param rng the random source (seed it for reproducible runs)
 * @param reference the reference anchor
 * @return the measurement with its covariance
 * @throw std::invalid_argument on a bad size, σ or reference
 */
TdoaMeasurement simulateTdoa(const Eigen::MatrixXd& anchors, const Eigen::VectorXd& x,
                             double sigma_difference_m, std::mt19937_64& rng, int reference = 0);

/**
 * The anchors of the paper's experiment (Section 2.2.2 / 3.2.2) for a count
 * of 3..7: the corners of the side×side square (0,0), (0,s), (s,0), (s,s) in
 * that order (3 anchors: the first three), then the centre (s/2, s/2), then
 * the edge midpoints (s/2, 0) and (s/2, s). The paper does not give its layout
 * for other counts than 4; this is ours.
 * @throw std::invalid_argument for a count outside 3..7 or side ≤ 0
 */
Eigen::MatrixXd experimentAnchors(int count, double side_m = 200.0);

/// The paper's Figures 3 and 4 as a Monte Carlo run.
struct TdoaExperimentConfig {
  std::vector<int> anchor_counts{3, 4, 5, 6, 7};
  std::vector<double> sigmas_m{0.1, 0.2, 0.3, 0.4, 0.5};
  int trials = 1000;            ///< per anchor count and σ; targets uniform in the square
  std::uint64_t seed = 1;
  double side_m = 200.0;
};

/// One point of a curve. `method` is "chan", "taylor", "robust" or "crlb"
/// (for "crlb": rmse_m = sqrt(mean trace CRLB), mean_error_m = mean sqrt(trace)).
struct TdoaExperimentRow {
  int anchors = 0;
  double sigma_m = 0.0;
  std::string method;
  double rmse_m = 0.0;        ///< over successful fixes
  double mean_error_m = 0.0;  ///< mean Euclidean error over successful fixes (the paper's measure)
  double median_error_m = 0.0;
  int failures = 0;           ///< fixes whose status was not Success
  int trials = 0;
};

/**
 * Runs the experiment: for every anchor count and σ, `trials` targets drawn
 * uniformly in the square, one noisy measurement each, solved by Chan, Taylor
 * (started at the anchors' centroid, the usual no-prior start) and the robust
 * solver on the same data, plus the CRLB at the same targets. The work area
 * prior is the square.
 * @param config the run
 * @param progress called after each (count, σ) cell with (done, total) trials
 * @return rows ordered by anchors, σ, method
 * @throw std::invalid_argument on a bad config
 */
std::vector<TdoaExperimentRow> runTdoaExperiment(
    const TdoaExperimentConfig& config,
    const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace rail_planner::uwb
