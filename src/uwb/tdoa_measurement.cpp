#include "rail_planner/uwb/tdoa_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace rail_planner::uwb {
namespace {

void checkPairs(const char* where, const Eigen::MatrixXd& anchors,
                const std::vector<AnchorPair>& pairs, const Eigen::VectorXd& x) {
  if (x.size() != anchors.rows()) {
    throw std::invalid_argument(std::string("[") + where + "] position has size " +
                                std::to_string(x.size()) + ", anchors have " +
                                std::to_string(anchors.rows()) + " rows");
  }
  for (const AnchorPair& pair : pairs) {
    if (pair.a < 0 || pair.b < 0 || pair.a >= anchors.cols() || pair.b >= anchors.cols()) {
      throw std::invalid_argument(std::string("[") + where + "] pair (" + std::to_string(pair.a) +
                                  ", " + std::to_string(pair.b) + ") out of range");
    }
  }
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

std::vector<AnchorPair> referencePairs(int anchor_count, int reference) {
  if (anchor_count < 1 || reference < 0 || reference >= anchor_count) {
    throw std::invalid_argument("[referencePairs] reference " + std::to_string(reference) +
                                " invalid for " + std::to_string(anchor_count) + " anchors");
  }
  std::vector<AnchorPair> pairs;
  pairs.reserve(static_cast<std::size_t>(anchor_count - 1));
  for (int i = 0; i < anchor_count; ++i) {
    if (i != reference) pairs.push_back({reference, i});
  }
  return pairs;
}

TdoaMeasurement makeReferenceMeasurement(int anchor_count, const Eigen::VectorXd& range_diff_m,
                                         const Eigen::MatrixXd& covariance, int reference) {
  TdoaMeasurement measurement;
  measurement.pairs = referencePairs(anchor_count, reference);
  measurement.range_diff_m = range_diff_m;
  measurement.covariance = covariance;
  return measurement;
}

std::optional<int> referenceAnchorOf(const std::vector<AnchorPair>& pairs) {
  if (pairs.empty()) return std::nullopt;
  const int reference = pairs.front().a;
  std::vector<int> others;
  others.reserve(pairs.size());
  for (const AnchorPair& pair : pairs) {
    if (pair.a != reference || pair.b == reference) return std::nullopt;
    others.push_back(pair.b);
  }
  std::sort(others.begin(), others.end());
  if (std::adjacent_find(others.begin(), others.end()) != others.end()) return std::nullopt;
  return reference;
}

Eigen::VectorXd predictRangeDifferences(const Eigen::MatrixXd& anchors,
                                        const std::vector<AnchorPair>& pairs,
                                        const Eigen::VectorXd& x) {
  checkPairs("predictRangeDifferences", anchors, pairs, x);
  Eigen::VectorXd f(static_cast<Eigen::Index>(pairs.size()));
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    f[static_cast<Eigen::Index>(k)] =
        (x - anchors.col(pairs[k].b)).norm() - (x - anchors.col(pairs[k].a)).norm();
  }
  return f;
}

Eigen::MatrixXd rangeDifferenceJacobian(const Eigen::MatrixXd& anchors,
                                        const std::vector<AnchorPair>& pairs,
                                        const Eigen::VectorXd& x) {
  checkPairs("rangeDifferenceJacobian", anchors, pairs, x);
  Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(pairs.size()), anchors.rows());
  const auto unit = [&](int i) -> Eigen::VectorXd {
    const Eigen::VectorXd offset = x - anchors.col(i);
    const double norm = offset.norm();
    return norm > 0.0 ? Eigen::VectorXd(offset / norm) : Eigen::VectorXd::Zero(x.size());
  };
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    jacobian.row(static_cast<Eigen::Index>(k)) = (unit(pairs[k].b) - unit(pairs[k].a)).transpose();
  }
  return jacobian;
}

std::optional<TdoaMeasurement> toReferenceForm(const TdoaMeasurement& measurement,
                                               int anchor_count, std::optional<int> reference) {
  const Eigen::Index m = measurement.range_diff_m.size();
  if (anchor_count < 2 || static_cast<Eigen::Index>(measurement.pairs.size()) != m || m == 0 ||
      measurement.covariance.rows() != m || measurement.covariance.cols() != m ||
      !measurement.range_diff_m.allFinite() || !measurement.covariance.allFinite()) {
    return std::nullopt;
  }
  const auto n = static_cast<std::size_t>(anchor_count);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> degree(n, 0);
  for (const AnchorPair& pair : measurement.pairs) {
    if (pair.a < 0 || pair.b < 0 || pair.a >= anchor_count || pair.b >= anchor_count ||
        pair.a == pair.b) {
      return std::nullopt;
    }
    ++degree[static_cast<std::size_t>(pair.a)];
    ++degree[static_cast<std::size_t>(pair.b)];
    parent[static_cast<std::size_t>(findRoot(parent, pair.a))] = findRoot(parent, pair.b);
  }
  std::vector<int> component_size(n, 0);
  for (int i = 0; i < anchor_count; ++i) {
    if (degree[static_cast<std::size_t>(i)] > 0) ++component_size[static_cast<std::size_t>(findRoot(parent, i))];
  }
  int ref = -1;
  if (reference) {
    if (*reference < 0 || *reference >= anchor_count || degree[static_cast<std::size_t>(*reference)] == 0) {
      return std::nullopt;
    }
    ref = *reference;
  } else {
    // The best-connected anchor of the largest component.
    for (int i = 0; i < anchor_count; ++i) {
      const auto si = static_cast<std::size_t>(i);
      if (degree[si] == 0) continue;
      if (ref < 0) {
        ref = i;
        continue;
      }
      const auto sr = static_cast<std::size_t>(ref);
      const int size_i = component_size[static_cast<std::size_t>(findRoot(parent, i))];
      const int size_r = component_size[static_cast<std::size_t>(findRoot(parent, ref))];
      if (size_i > size_r || (size_i == size_r && degree[si] > degree[sr])) ref = i;
    }
  }
  const std::optional<int> already = referenceAnchorOf(measurement.pairs);
  if (already && *already == ref) return measurement;

  const int root = findRoot(parent, ref);
  std::vector<int> column(n, -1);
  std::vector<int> kept_anchors;
  for (int i = 0; i < anchor_count; ++i) {
    if (i != ref && degree[static_cast<std::size_t>(i)] > 0 && findRoot(parent, i) == root) {
      column[static_cast<std::size_t>(i)] = static_cast<int>(kept_anchors.size());
      kept_anchors.push_back(i);
    }
  }
  if (kept_anchors.empty()) return std::nullopt;
  std::vector<Eigen::Index> kept_rows;
  for (Eigen::Index k = 0; k < m; ++k) {
    if (findRoot(parent, measurement.pairs[static_cast<std::size_t>(k)].a) == root) kept_rows.push_back(k);
  }
  const auto rows = static_cast<Eigen::Index>(kept_rows.size());
  const auto cols = static_cast<Eigen::Index>(kept_anchors.size());
  Eigen::MatrixXd incidence = Eigen::MatrixXd::Zero(rows, cols);
  Eigen::VectorXd values(rows);
  Eigen::MatrixXd q(rows, rows);
  for (Eigen::Index row = 0; row < rows; ++row) {
    const AnchorPair& pair = measurement.pairs[static_cast<std::size_t>(kept_rows[static_cast<std::size_t>(row)])];
    if (pair.b != ref) incidence(row, column[static_cast<std::size_t>(pair.b)]) += 1.0;
    if (pair.a != ref) incidence(row, column[static_cast<std::size_t>(pair.a)]) -= 1.0;
    values[row] = measurement.range_diff_m[kept_rows[static_cast<std::size_t>(row)]];
    for (Eigen::Index col = 0; col < rows; ++col) {
      q(row, col) = measurement.covariance(kept_rows[static_cast<std::size_t>(row)],
                                           kept_rows[static_cast<std::size_t>(col)]);
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> q_llt(q);
  if (q_llt.info() != Eigen::Success) return std::nullopt;
  Eigen::MatrixXd whitened = q_llt.matrixL().solve(incidence);
  Eigen::VectorXd whitened_values = q_llt.matrixL().solve(values);
  const Eigen::MatrixXd information = whitened.transpose() * whitened;
  const Eigen::LLT<Eigen::MatrixXd> info_llt(information);
  if (info_llt.info() != Eigen::Success) return std::nullopt;

  TdoaMeasurement out;
  out.pairs.reserve(kept_anchors.size());
  for (int i : kept_anchors) out.pairs.push_back({ref, i});
  out.range_diff_m = info_llt.solve(whitened.transpose() * whitened_values);
  out.covariance = info_llt.solve(Eigen::MatrixXd::Identity(cols, cols));
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose()).eval();
  return out;
}

TdoaMeasurement withoutMeasurement(const TdoaMeasurement& measurement, Eigen::Index index) {
  const Eigen::Index m = measurement.range_diff_m.size();
  if (index < 0 || index >= m || static_cast<Eigen::Index>(measurement.pairs.size()) != m ||
      measurement.covariance.rows() != m || measurement.covariance.cols() != m) {
    throw std::out_of_range("[withoutMeasurement] index " + std::to_string(index) +
                            " out of range for " + std::to_string(m) + " measurements");
  }
  TdoaMeasurement out;
  out.pairs = measurement.pairs;
  out.pairs.erase(out.pairs.begin() + index);
  out.range_diff_m.resize(m - 1);
  out.covariance.resize(m - 1, m - 1);
  for (Eigen::Index i = 0, oi = 0; i < m; ++i) {
    if (i == index) continue;
    out.range_diff_m[oi] = measurement.range_diff_m[i];
    for (Eigen::Index j = 0, oj = 0; j < m; ++j) {
      if (j == index) continue;
      out.covariance(oi, oj) = measurement.covariance(i, j);
      ++oj;
    }
    ++oi;
  }
  return out;
}

}  // namespace rail_planner::uwb
