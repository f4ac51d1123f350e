#include "rail_planner/localization/track_snapper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rail_planner::localization {

namespace {
constexpr long long kMaxRings = 64;  // a point this many cells outside the grid scans all segments
}

TrackSnapper::TrackSnapper(const track::TrackMap& map, double cell_m) : map_(&map) {
  if (!std::isfinite(cell_m) || cell_m < 0.0) {
    throw std::invalid_argument("[TrackSnapper::TrackSnapper] cell size must be finite and non-negative");
  }
  if (map.segmentCount() == 0) return;
  if (cell_m == 0.0) {
    std::vector<double> lengths;
    lengths.reserve(map.segmentCount());
    for (const track::Segment& segment : map.segments()) {
      lengths.push_back((map.station(segment.a).position_m - map.station(segment.b).position_m).norm());
    }
    std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2), lengths.end());
    cell_m = std::max(lengths[lengths.size() / 2], 1e-3);
  }
  cell_m_ = cell_m;
  common::Point2 low = map.station(0).position_m;
  common::Point2 high = low;
  for (const track::Station& station : map.stations()) {
    low = low.cwiseMin(station.position_m);
    high = high.cwiseMax(station.position_m);
  }
  origin_ = low;
  columns_ = static_cast<long long>(std::floor((high.x() - low.x()) / cell_m_)) + 1;
  rows_ = static_cast<long long>(std::floor((high.y() - low.y()) / cell_m_)) + 1;
  for (common::SegmentIndex s = 0; s < map.segmentCount(); ++s) {
    const track::Segment& segment = map.segment(s);
    const common::Point2 a = map.station(segment.a).position_m;
    const common::Point2 b = map.station(segment.b).position_m;
    const auto x0 = static_cast<long long>(std::floor((std::min(a.x(), b.x()) - origin_.x()) / cell_m_));
    const auto x1 = static_cast<long long>(std::floor((std::max(a.x(), b.x()) - origin_.x()) / cell_m_));
    const auto y0 = static_cast<long long>(std::floor((std::min(a.y(), b.y()) - origin_.y()) / cell_m_));
    const auto y1 = static_cast<long long>(std::floor((std::max(a.y(), b.y()) - origin_.y()) / cell_m_));
    for (long long ix = x0; ix <= x1; ++ix) {
      for (long long iy = y0; iy <= y1; ++iy) cells_[key(ix, iy)].push_back(s);
    }
  }
}

TrackSnap TrackSnapper::project(const common::Point2& p, common::SegmentIndex segment_index) const {
  const track::Segment& segment = map_->segment(segment_index);
  const common::Point2& a = map_->station(segment.a).position_m;
  const common::Point2& b = map_->station(segment.b).position_m;
  const common::SegmentProjection projection = common::projectOntoSegment(p, a, b);
  return {segment_index, projection.fraction, projection.distance_m, a + projection.fraction * (b - a)};
}

std::optional<TrackSnap> TrackSnapper::snap(const common::Point2& p,
                                            const std::vector<common::SegmentIndex>& preferred,
                                            double preference_m) const {
  if (map_->segmentCount() == 0 || !p.allFinite()) return std::nullopt;
  std::optional<TrackSnap> best;
  const auto consider = [&](common::SegmentIndex s) {
    const TrackSnap candidate = project(p, s);
    if (!best || candidate.distance_m < best->distance_m) best = candidate;
  };
  const auto cx = static_cast<long long>(std::floor((p.x() - origin_.x()) / cell_m_));
  const auto cy = static_cast<long long>(std::floor((p.y() - origin_.y()) / cell_m_));
  const long long max_ring =
      std::max({std::abs(cx), std::abs(cx - (columns_ - 1)), std::abs(cy), std::abs(cy - (rows_ - 1))});
  // How far (in cells) the point lies outside the grid: only from far away
  // is scanning every segment cheaper than the rings (which stop as soon as
  // the nearest segment is found, whatever the size of the map).
  const long long outside = std::max({0LL, -cx, cx - (columns_ - 1), -cy, cy - (rows_ - 1)});
  if (outside > kMaxRings) {
    for (common::SegmentIndex s = 0; s < map_->segmentCount(); ++s) consider(s);
  } else {
    // Rings of cells around p; after ring r every unseen segment is ≥ r cells away.
    for (long long ring = 0; ring <= max_ring; ++ring) {
      for (long long ix = cx - ring; ix <= cx + ring; ++ix) {
        for (long long iy = cy - ring; iy <= cy + ring; ++iy) {
          if (std::max(std::abs(ix - cx), std::abs(iy - cy)) != ring) continue;
          if (ix < 0 || iy < 0 || ix >= columns_ || iy >= rows_) continue;
          const auto it = cells_.find(key(ix, iy));
          if (it == cells_.end()) continue;
          for (common::SegmentIndex s : it->second) consider(s);
        }
      }
      if (best && best->distance_m <= static_cast<double>(ring) * cell_m_) break;
    }
  }
  std::optional<TrackSnap> best_preferred;
  for (common::SegmentIndex s : preferred) {
    if (s >= map_->segmentCount()) continue;
    const TrackSnap candidate = project(p, s);
    if (!best_preferred || candidate.distance_m < best_preferred->distance_m) best_preferred = candidate;
  }
  if (best_preferred && best && best_preferred->distance_m <= best->distance_m + preference_m) {
    return best_preferred;
  }
  return best;
}

}  // namespace rail_planner::localization
