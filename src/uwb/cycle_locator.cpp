#include "rail_planner/uwb/cycle_locator.hpp"

#include <cmath>
#include <stdexcept>

#include "rail_planner/uwb/noise_model.hpp"

namespace rail_planner::uwb {

std::vector<CycleFix> locateCycles(const AnchorTable& anchors, const std::vector<TdoaRecord>& records,
                                   const LocateOptions& options) {
  if (!(options.window_s > 0.0) || !(options.sigma_pair_m > 0.0)) {
    throw std::invalid_argument("[locateCycles] window and sigma must be positive");
  }
  std::vector<CycleFix> fixes;
  OutlierFilterOptions filter_options = options.outliers;
  if (!options.reject_outliers) {
    filter_options.max_rejections = 0;
    filter_options.separation_sigmas = 1e300;
  }
  OutlierFilter filter(filter_options, options.solve);
  Eigen::VectorXd last_fix = options.solve.prior.last_fix_m;

  std::size_t begin = 0;
  while (begin < records.size()) {
    std::size_t end = begin;
    while (end < records.size() && records[end].t_s - records[begin].t_s < options.window_s) ++end;
    TdoaMeasurement measurement;
    double t_sum = 0.0;
    Eigen::Vector3d truth_sum = Eigen::Vector3d::Zero();
    int truth_count = 0;
    std::vector<double> values;
    for (std::size_t i = begin; i < end; ++i) {
      const TdoaRecord& record = records[i];
      const auto a = anchors.indexOf(record.id_a);
      const auto b = anchors.indexOf(record.id_b);
      if (!a || !b || *a == *b) continue;
      measurement.pairs.push_back({*a, *b});
      values.push_back(record.range_diff_m);
      t_sum += record.t_s;
      if (record.truth_m) {
        truth_sum += *record.truth_m;
        ++truth_count;
      }
    }
    begin = end;
    if (measurement.pairs.empty()) continue;
    measurement.range_diff_m = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    measurement.covariance = independentPairCovariance(measurement.size(), options.sigma_pair_m);

    CycleFix fix;
    fix.t_s = t_sum / static_cast<double>(values.size());
    fix.measurements = static_cast<int>(values.size());
    if (truth_count > 0) fix.truth_m = truth_sum / truth_count;
    if (options.track_last_fix && last_fix.size() > 0) {
      SolveOptions solve = options.solve;
      solve.prior.last_fix_m = last_fix;
      filter.setSolveOptions(solve);
    }
    const FilteredFix filtered = filter.solve(anchors.positions_m, measurement);
    fix.result = filtered.result;
    fix.rejected = static_cast<int>(filtered.rejected.size());
    fix.consistent = filtered.consistent;
    if (fix.result) last_fix = fix.result.position_m;
    fixes.push_back(std::move(fix));
  }
  return fixes;
}

LocateSummary summarizeFixes(const std::vector<CycleFix>& fixes) {
  LocateSummary summary;
  summary.cycles = static_cast<int>(fixes.size());
  double sum_xy = 0.0;
  double sum_3d = 0.0;
  double rejected = 0.0;
  for (const CycleFix& fix : fixes) {
    rejected += fix.rejected;
    if (!fix.result) continue;
    ++summary.successes;
    if (!fix.truth_m) continue;
    ++summary.with_truth;
    const Eigen::VectorXd& p = fix.result.position_m;
    const double dx = p[0] - (*fix.truth_m)[0];
    const double dy = p[1] - (*fix.truth_m)[1];
    const double dz = p.size() > 2 ? p[2] - (*fix.truth_m)[2] : 0.0;
    sum_xy += dx * dx + dy * dy;
    sum_3d += dx * dx + dy * dy + dz * dz;
  }
  if (summary.with_truth > 0) {
    summary.rmse_xy_m = std::sqrt(sum_xy / summary.with_truth);
    summary.rmse_3d_m = std::sqrt(sum_3d / summary.with_truth);
  }
  if (summary.cycles > 0) summary.mean_rejected = rejected / summary.cycles;
  return summary;
}

}  // namespace rail_planner::uwb
