#include "rail_planner/uwb/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rail_planner/uwb/chan_solver.hpp"
#include "rail_planner/uwb/crlb.hpp"
#include "rail_planner/uwb/noise_model.hpp"
#include "rail_planner/uwb/robust_solver.hpp"
#include "rail_planner/uwb/taylor_solver.hpp"

namespace rail_planner::uwb {
namespace {

/// Errors of one method in one cell.
struct ErrorAccumulator {
  std::vector<double> errors;
  int failures = 0;

  void add(const SolverResult& result, const Eigen::VectorXd& truth) {
    if (!result) {
      ++failures;
      return;
    }
    errors.push_back((result.position_m - truth).norm());
  }

  TdoaExperimentRow row(int anchors, double sigma, const char* method, int trials) {
    TdoaExperimentRow out;
    out.anchors = anchors;
    out.sigma_m = sigma;
    out.method = method;
    out.failures = failures;
    out.trials = trials;
    if (!errors.empty()) {
      double sum = 0.0;
      double sum_sq = 0.0;
      for (double e : errors) {
        sum += e;
        sum_sq += e * e;
      }
      const auto n = static_cast<double>(errors.size());
      out.mean_error_m = sum / n;
      out.rmse_m = std::sqrt(sum_sq / n);
      std::vector<double> sorted = errors;
      const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
      std::nth_element(sorted.begin(), middle, sorted.end());
      out.median_error_m = *middle;
    }
    return out;
  }
};

}  // namespace

TdoaMeasurement simulateTdoa(const Eigen::MatrixXd& anchors, const Eigen::VectorXd& x,
                             double sigma_difference_m, std::mt19937_64& rng, int reference) {
  const auto n = static_cast<int>(anchors.cols());
  if (x.size() != anchors.rows() || n < 2) {
    throw std::invalid_argument("[simulateTdoa] position size must match the anchors' rows, N ≥ 2");
  }
  if (!std::isfinite(sigma_difference_m) || sigma_difference_m <= 0.0) {
    throw std::invalid_argument("[simulateTdoa] sigma must be positive and finite");
  }
  TdoaMeasurement measurement;
  measurement.pairs = referencePairs(n, reference);
  std::normal_distribution<double> noise(0.0, sigma_difference_m / std::sqrt(2.0));
  Eigen::VectorXd ranges(n);
  for (int i = 0; i < n; ++i) ranges[i] = (x - anchors.col(i)).norm() + noise(rng);
  measurement.range_diff_m.resize(n - 1);
  for (int k = 0; k < n - 1; ++k) {
    measurement.range_diff_m[k] = ranges[measurement.pairs[static_cast<std::size_t>(k)].b] - ranges[reference];
  }
  measurement.covariance = perDifferenceCovariance(n - 1, sigma_difference_m);
  return measurement;
}

Eigen::MatrixXd experimentAnchors(int count, double side_m) {
  if (count < 3 || count > 7 || !(side_m > 0.0)) {
    throw std::invalid_argument("[experimentAnchors] count must be 3..7 and side positive, got " +
                                std::to_string(count));
  }
  const double s = side_m;
  Eigen::Matrix<double, 2, 7> all;
  all << 0, 0, s, s, s / 2, s / 2, s / 2,
         0, s, 0, s, s / 2, 0, s;
  return all.leftCols(count);
}

std::vector<TdoaExperimentRow> runTdoaExperiment(
    const TdoaExperimentConfig& config, const std::function<void(std::size_t, std::size_t)>& progress) {
  if (config.trials < 1 || config.anchor_counts.empty() || config.sigmas_m.empty()) {
    throw std::invalid_argument("[runTdoaExperiment] need trials ≥ 1, anchor counts and sigmas");
  }
  for (double sigma : config.sigmas_m) {
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      throw std::invalid_argument("[runTdoaExperiment] sigmas must be positive");
    }
  }
  const std::size_t total =
      config.anchor_counts.size() * config.sigmas_m.size() * static_cast<std::size_t>(config.trials);
  std::size_t done = 0;
  std::vector<TdoaExperimentRow> rows;
  PositionPrior square;
  square.work_area_min_m = Eigen::Vector2d::Zero();
  square.work_area_max_m = Eigen::Vector2d::Constant(config.side_m);
  ChanOptions chan_options;
  chan_options.prior = square;
  RobustOptions robust_options;
  robust_options.prior = square;
  ChanSolver chan(chan_options);
  TaylorSolver taylor;
  RobustSolver robust(robust_options);
  for (int count : config.anchor_counts) {
    const Eigen::MatrixXd anchors = experimentAnchors(count, config.side_m);
    for (std::size_t s = 0; s < config.sigmas_m.size(); ++s) {
      const double sigma = config.sigmas_m[s];
      // One stream per cell, so a cell's numbers do not depend on the others.
      std::mt19937_64 rng(config.seed * 1000003ULL + static_cast<std::uint64_t>(count) * 7919ULL + s);
      std::uniform_real_distribution<double> coordinate(0.0, config.side_m);
      ErrorAccumulator chan_errors, taylor_errors, robust_errors;
      double crlb_trace_sum = 0.0;
      double crlb_sqrt_sum = 0.0;
      int crlb_count = 0;
      for (int trial = 0; trial < config.trials; ++trial) {
        const Eigen::Vector2d truth(coordinate(rng), coordinate(rng));
        const TdoaMeasurement measurement = simulateTdoa(anchors, truth, sigma, rng);
        chan_errors.add(chan.compute(anchors, measurement).result(), truth);
        taylor_errors.add(taylor.compute(anchors, measurement).result(), truth);
        robust_errors.add(robust.compute(anchors, measurement).result(), truth);
        if (const auto bound = tdoaCrlb(anchors, measurement, truth)) {
          crlb_trace_sum += bound->trace();
          crlb_sqrt_sum += std::sqrt(bound->trace());
          ++crlb_count;
        }
      }
      rows.push_back(chan_errors.row(count, sigma, "chan", config.trials));
      rows.push_back(taylor_errors.row(count, sigma, "taylor", config.trials));
      rows.push_back(robust_errors.row(count, sigma, "robust", config.trials));
      TdoaExperimentRow bound;
      bound.anchors = count;
      bound.sigma_m = sigma;
      bound.method = "crlb";
      bound.trials = config.trials;
      bound.failures = config.trials - crlb_count;
      if (crlb_count > 0) {
        bound.rmse_m = std::sqrt(crlb_trace_sum / crlb_count);
        bound.mean_error_m = crlb_sqrt_sum / crlb_count;
        bound.median_error_m = bound.mean_error_m;
      }
      rows.push_back(bound);
      done += static_cast<std::size_t>(config.trials);
      if (progress) progress(done, total);
    }
  }
  return rows;
}

}  // namespace rail_planner::uwb
