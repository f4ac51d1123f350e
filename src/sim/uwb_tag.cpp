// A simulated UWB tag: TDOA cycles of a known point with the uwb noise model.
#include "rail_planner/sim/uwb_tag.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "rail_planner/uwb/noise_model.hpp"

namespace rail_planner::sim {

uwb::AnchorTable anchorsAroundTrack(const track::TrackMap& map, double margin_m, double low_z_m,
                                    double high_z_m) {
  if (map.stationCount() == 0) throw std::invalid_argument("[anchorsAroundTrack] the track has no stations");
  if (!(std::isfinite(margin_m) && margin_m >= 0.0)) {
    throw std::invalid_argument("[anchorsAroundTrack] margin must be finite and >= 0");
  }
  if (!std::isfinite(low_z_m) || !std::isfinite(high_z_m) || low_z_m == high_z_m) {
    throw std::invalid_argument("[anchorsAroundTrack] the two heights must be finite and different");
  }
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = -low;
  for (std::size_t i = 0; i < map.stationCount(); ++i) {
    const auto& p = map.station(static_cast<common::StationIndex>(i)).position_m;
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  low.array() -= margin_m;
  high.array() += margin_m;
  const Eigen::Vector2d mid = 0.5 * (low + high);
  uwb::AnchorTable table;
  table.positions_m.resize(3, 8);
  table.positions_m << low.x(), high.x(), high.x(), low.x(), mid.x(), high.x(), mid.x(), low.x(),  //
      low.y(), low.y(), high.y(), high.y(), low.y(), mid.y(), high.y(), mid.y(),                   //
      low_z_m, low_z_m, low_z_m, low_z_m, high_z_m, high_z_m, high_z_m, high_z_m;
  for (int id = 0; id < 8; ++id) table.ids.push_back(id);
  return table;
}

UwbTag::UwbTag(uwb::AnchorTable anchors, double sigma_m, double height_m, std::uint64_t seed)
    : anchors_(std::move(anchors)), sigma_m_(sigma_m), height_m_(height_m), rng_(seed) {
  const auto rows = anchors_.positions_m.rows();
  const auto n = anchors_.positions_m.cols();
  if (n < 2 || (rows != 2 && rows != 3) || static_cast<std::size_t>(n) != anchors_.ids.size()) {
    throw std::invalid_argument("[UwbTag] need at least two anchors in 2-D or 3-D, one id each");
  }
  if (!(std::isfinite(sigma_m) && sigma_m > 0.0) || !std::isfinite(height_m)) {
    throw std::invalid_argument("[UwbTag] sigma must be finite and > 0 and the height finite");
  }
  pairs_ = uwb::referencePairs(static_cast<int>(n), 0);
  covariance_ = uwb::pairCovarianceFromAnchorNoise(pairs_, sigma_m_);
}

uwb::TdoaMeasurement UwbTag::measure(const Eigen::Vector2d& position_m) {
  const auto rows = anchors_.positions_m.rows();
  Eigen::VectorXd x(rows);
  x.head<2>() = position_m;
  if (rows == 3) x(2) = height_m_;
  uwb::TdoaMeasurement measurement;
  measurement.pairs = pairs_;
  measurement.range_diff_m = uwb::predictRangeDifferences(anchors_.positions_m, pairs_, x);
  Eigen::VectorXd anchor_noise(anchors_.positions_m.cols());
  for (Eigen::Index j = 0; j < anchor_noise.size(); ++j) anchor_noise(j) = sigma_m_ * noise_(rng_);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    measurement.range_diff_m(static_cast<Eigen::Index>(k)) += anchor_noise(pairs_[k].b) - anchor_noise(pairs_[k].a);
  }
  measurement.covariance = covariance_;
  return measurement;
}

}  // namespace rail_planner::sim
