#include "rail_planner_adapters/tdoa_cycle.hpp"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "internal/checks.hpp"

namespace rail_planner_adapters {

namespace {

using Eigen::Index;

/// "TdoaCycle of robot 3: <reason>".
ConversionError aboutCycle(rail_planner::common::RobotId robot, const std::string& reason) {
  return conversionError("TDOA cycle of robot ", robot, ": ", reason);
}

/// Q from the message's covariance: diagonal from m variances, or the m×m matrix.
Expected<Eigen::MatrixXd> covarianceOf(const std::vector<double>& values, std::size_t m) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) return conversionError("covariance_m2[", k, "] is not finite");
  }
  const auto size = static_cast<Index>(m);
  if (values.size() == m) {
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(size, size);
    for (Index k = 0; k < size; ++k) {
      const double variance = values[static_cast<std::size_t>(k)];
      if (variance <= 0.0) return conversionError("variance covariance_m2[", k, "] = ", variance, " is not > 0");
      q(k, k) = variance;
    }
    return q;
  }
  if (values.size() != m * m) {
    return conversionError("covariance_m2 has ", values.size(), " values; ", m, " pairs need ", m,
                           " variances or ", m * m, " matrix entries");
  }
  Eigen::MatrixXd q(size, size);
  for (Index i = 0; i < size; ++i) {
    for (Index j = 0; j < size; ++j) q(i, j) = values[static_cast<std::size_t>(i * size + j)];
  }
  const double scale = q.diagonal().cwiseAbs().maxCoeff();
  for (Index i = 0; i < size; ++i) {
    for (Index j = i + 1; j < size; ++j) {
      if (std::abs(q(i, j) - q(j, i)) > 1e-9 * scale) {
        return conversionError("covariance_m2 is not symmetric: entry (", i, ",", j, ") = ", q(i, j), ", (", j, ",",
                               i, ") = ", q(j, i));
      }
    }
  }
  q = 0.5 * (q + q.transpose()).eval();
  if (Eigen::LLT<Eigen::MatrixXd>(q).info() != Eigen::Success) {
    return conversionError("covariance_m2 is not positive definite");
  }
  return q;
}

}  // namespace

Expected<RobotTdoaCycle> toTdoaCycle(const TdoaCycleFields& fields, const rail_planner::uwb::AnchorTable& anchors) {
  const std::size_t m = fields.range_diff_m.size();
  if (m == 0) return aboutCycle(fields.robot, "no pairs");
  if (fields.anchor_a.size() != m || fields.anchor_b.size() != m) {
    return aboutCycle(fields.robot, "anchor_a, anchor_b and range_diff_m have " + std::to_string(fields.anchor_a.size()) +
                                        ", " + std::to_string(fields.anchor_b.size()) + " and " + std::to_string(m) +
                                        " entries (they must match)");
  }
  if (auto error = internal::checkPlanTime("stamp", fields.time)) return aboutCycle(fields.robot, error->message);
  RobotTdoaCycle cycle;
  cycle.robot = fields.robot;
  cycle.time = fields.time;
  cycle.measurement.pairs.reserve(m);
  cycle.measurement.range_diff_m.resize(static_cast<Index>(m));
  for (std::size_t k = 0; k < m; ++k) {
    const auto a = anchors.indexOf(fields.anchor_a[k]);
    const auto b = anchors.indexOf(fields.anchor_b[k]);
    if (!a || !b) {
      return aboutCycle(fields.robot, "pair " + std::to_string(k) + " names anchor " +
                                          std::to_string(a ? fields.anchor_b[k] : fields.anchor_a[k]) +
                                          ", which is not in the anchor table");
    }
    if (*a == *b) {
      return aboutCycle(fields.robot, "pair " + std::to_string(k) + " pairs anchor " +
                                          std::to_string(fields.anchor_a[k]) + " with itself");
    }
    if (!std::isfinite(fields.range_diff_m[k])) {
      return aboutCycle(fields.robot, "range_diff_m[" + std::to_string(k) + "] is not finite");
    }
    cycle.measurement.pairs.push_back({*a, *b});
    cycle.measurement.range_diff_m(static_cast<Index>(k)) = fields.range_diff_m[k];
  }
  auto covariance = covarianceOf(fields.covariance_m2, m);
  if (!covariance) return aboutCycle(fields.robot, covariance.error());
  cycle.measurement.covariance = std::move(covariance).value();
  return cycle;
}

Expected<TdoaCycleFields> toFields(const RobotTdoaCycle& cycle, const rail_planner::uwb::AnchorTable& anchors) {
  const auto& measurement = cycle.measurement;
  const auto m = static_cast<std::size_t>(measurement.range_diff_m.size());
  if (m == 0) return aboutCycle(cycle.robot, "no pairs");
  if (measurement.pairs.size() != m || measurement.covariance.rows() != measurement.size() ||
      measurement.covariance.cols() != measurement.size()) {
    return aboutCycle(cycle.robot, "the measurement's pairs, range differences and covariance differ in size");
  }
  const auto columns = static_cast<int>(anchors.ids.size());
  TdoaCycleFields fields;
  fields.robot = cycle.robot;
  fields.time = cycle.time;
  for (std::size_t k = 0; k < m; ++k) {
    const auto& pair = measurement.pairs[k];
    if (pair.a < 0 || pair.b < 0 || pair.a >= columns || pair.b >= columns) {
      return aboutCycle(cycle.robot, "pair " + std::to_string(k) + " names an anchor column outside the table (" +
                                         std::to_string(columns) + " anchors)");
    }
    fields.anchor_a.push_back(anchors.ids[static_cast<std::size_t>(pair.a)]);
    fields.anchor_b.push_back(anchors.ids[static_cast<std::size_t>(pair.b)]);
    fields.range_diff_m.push_back(measurement.range_diff_m(static_cast<Index>(k)));
  }
  const Eigen::MatrixXd& q = measurement.covariance;
  const bool diagonal = (q - Eigen::MatrixXd(q.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  if (diagonal) {
    for (Index k = 0; k < q.rows(); ++k) fields.covariance_m2.push_back(q(k, k));
  } else {
    for (Index i = 0; i < q.rows(); ++i) {
      for (Index j = 0; j < q.cols(); ++j) fields.covariance_m2.push_back(q(i, j));
    }
  }
  // The message must be one the receiving side accepts: run its checks.
  if (auto checked = toTdoaCycle(fields, anchors); !checked) return ConversionError{checked.error()};
  return fields;
}

}  // namespace rail_planner_adapters
