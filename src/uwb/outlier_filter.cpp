#include "rail_planner/uwb/outlier_filter.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "internal/problem.hpp"

namespace rail_planner::uwb {
namespace {

// Standard normal quantile (P. J. Acklam's rational approximation, |error| < 1.2e-9).
double normalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  if (p > 1.0 - kLow) return -normalQuantile(1.0 - p);
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Regularised lower incomplete gamma P(a, x): its power series below a + 1,
// else the complement from Lentz's continued fraction.
double lowerGammaRegularized(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < 500 && std::abs(term) > 1e-16 * std::abs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return std::exp(log_prefix) * sum;
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double chiSquareQuantile(double probability, int dof) {
  if (dof < 1 || !(probability > 0.0 && probability < 1.0)) {
    throw std::invalid_argument("[chiSquareQuantile] need dof ≥ 1 and 0 < probability < 1");
  }
  if (dof == 1) {
    const double z = normalQuantile(0.5 * (1.0 + probability));
    return z * z;
  }
  if (dof == 2) return -2.0 * std::log1p(-probability);
  // Wilson–Hilferty as the start, then Newton on the CDF (density known in closed form).
  const double k = dof;
  const double z = normalQuantile(probability);
  const double h = 2.0 / (9.0 * k);
  const double cube = std::max(1.0 - h + z * std::sqrt(h), 0.1);
  double q = k * cube * cube * cube;
  const double a = 0.5 * k;
  for (int i = 0; i < 50; ++i) {
    const double error = lowerGammaRegularized(a, 0.5 * q) - probability;
    const double density = std::exp((a - 1.0) * std::log(0.5 * q) - 0.5 * q - std::lgamma(a)) * 0.5;
    if (!(density > 0.0)) break;
    const double step = error / density;
    q = std::max(q - step, 0.5 * q);
    if (std::abs(step) < 1e-12 * q) break;
  }
  return q;
}

OutlierFilter::OutlierFilter(OutlierFilterOptions options, SolveOptions solve)
    : options_(options), solve_(std::move(solve)) {
  if (!(options_.gate_probability > 0.0 && options_.gate_probability < 1.0) ||
      options_.max_rejections < 0 || options_.min_redundancy < 0 || !(options_.separation_sigmas >= 0.0)) {
    throw std::invalid_argument(
        "[OutlierFilter::OutlierFilter] need 0 < gate_probability < 1 and non-negative counts");
  }
}

FilteredFix OutlierFilter::solve(const Eigen::MatrixXd& anchors, const TdoaMeasurement& measurement) const {
  FilteredFix out;
  const Eigen::Index m = measurement.range_diff_m.size();
  const bool shaped = static_cast<Eigen::Index>(measurement.pairs.size()) == m &&
                      measurement.covariance.rows() == m && measurement.covariance.cols() == m;
  TdoaMeasurement current = measurement;
  std::vector<Eigen::Index> original_index(static_cast<std::size_t>(m));
  std::iota(original_index.begin(), original_index.end(), Eigen::Index{0});

  // 1. Pairs no position explains: |d_b − d_a| ≤ |s_a − s_b| always holds.
  if (shaped) {
    for (Eigen::Index k = m - 1; k >= 0; --k) {
      const AnchorPair& pair = measurement.pairs[static_cast<std::size_t>(k)];
      if (pair.a < 0 || pair.b < 0 || pair.a >= anchors.cols() || pair.b >= anchors.cols()) continue;
      const double separation = (anchors.col(pair.a) - anchors.col(pair.b)).norm();
      const double sigma = std::sqrt(std::max(measurement.covariance(k, k), 0.0));
      if (std::abs(measurement.range_diff_m[k]) > separation + options_.separation_sigmas * sigma) {
        current = withoutMeasurement(current, k);
        original_index.erase(original_index.begin() + k);
        out.rejected.insert(out.rejected.begin(), k);
      }
    }
  }
  out.result = solveTdoa(anchors, current, solve_);
  const int dimension = internal::solveDimension(anchors, solve_.known_z_m);
  if (!out.result || dimension == 0) {
    out.consistent = false;
    return out;
  }
  // 2. Residual gating, leave-one-out.
  int removed = 0;
  while (removed < options_.max_rejections) {
    const Eigen::Index size = current.range_diff_m.size();
    const int redundancy = static_cast<int>(size) - dimension;
    if (redundancy < 1 || out.result.residual <= chiSquareQuantile(options_.gate_probability, redundancy)) break;
    if (redundancy - 1 < options_.min_redundancy) break;
    Eigen::Index best_index = -1;
    SolverResult best;
    best.residual = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < size; ++k) {
      SolverResult trial = solveTdoa(anchors, withoutMeasurement(current, k), solve_);
      if (trial && trial.residual < best.residual) {
        best = std::move(trial);
        best_index = k;
      }
    }
    if (best_index < 0) break;
    out.rejected.push_back(original_index[static_cast<std::size_t>(best_index)]);
    original_index.erase(original_index.begin() + best_index);
    current = withoutMeasurement(current, best_index);
    out.result = std::move(best);
    ++removed;
  }
  const int redundancy = static_cast<int>(current.range_diff_m.size()) - dimension;
  out.consistent =
      redundancy < 1 || out.result.residual <= chiSquareQuantile(options_.gate_probability, redundancy);
  return out;
}

}  // namespace rail_planner::uwb
