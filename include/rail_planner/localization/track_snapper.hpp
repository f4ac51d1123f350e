#pragma once

#include <optional>
#include <unordered_map>
#include <vector>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::localization {

/// A point projected onto a rail segment.
struct TrackSnap {
  common::SegmentIndex segment = common::kNoSegment;
  double fraction = 0.0;    ///< 0 at the segment's station a, 1 at b
  double distance_m = 0.0;  ///< from the point to the rail
  common::Point2 point_m{0.0, 0.0};
};

/**
 * Nearest-segment queries on a TrackMap through a uniform grid, so a fix
 * costs a few projections even on a 20,000-station fab. The map must outlive
 * the snapper and not change.
 */
class TrackSnapper {
 public:
  /// @param map the track
  /// @param cell_m grid cell size; 0 picks the median segment length
  /// @throw std::invalid_argument on a negative or non-finite cell size
  explicit TrackSnapper(const track::TrackMap& map, double cell_m = 0.0);

  /// The projection onto one segment. @throw std::out_of_range on a bad index
  TrackSnap project(const common::Point2& p, common::SegmentIndex segment) const;

  /// The nearest segment, except that a preferred segment wins when it is no
  /// more than `preference_m` farther than the nearest one (a robot's planned
  /// segments near junctions, where several rails meet).
  /// @return nullopt for a map without segments or a non-finite point
  std::optional<TrackSnap> snap(const common::Point2& p,
                                const std::vector<common::SegmentIndex>& preferred = {},
                                double preference_m = 0.5) const;

  const track::TrackMap& map() const { return *map_; }

 private:
  long long key(long long ix, long long iy) const { return ix * 1000003LL + iy; }

  const track::TrackMap* map_;
  double cell_m_ = 1.0;
  common::Point2 origin_{0.0, 0.0};
  long long columns_ = 1;
  long long rows_ = 1;
  std::unordered_map<long long, std::vector<common::SegmentIndex>> cells_;
};

}  // namespace rail_planner::localization
