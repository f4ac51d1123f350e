#pragma once

#include <Eigen/Core>

namespace rail_planner::common {

/// A point in the workshop plane, metres.
using Point2 = Eigen::Vector2d;

/// Absolute heading change, in degrees within [0, 180], when travelling
/// a→b and then b→c. Returns 0 when either leg has zero length.
double headingChangeDeg(const Point2& a, const Point2& b, const Point2& c);

/// Distance from p to the segment [a, b], and the fraction along it (0..1)
/// of the closest point.
struct SegmentProjection {
  double distance_m = 0.0;
  double fraction = 0.0;
};
SegmentProjection projectOntoSegment(const Point2& p, const Point2& a, const Point2& b);

}  // namespace rail_planner::common
