#include "rail_planner/common/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace rail_planner::common {

double headingChangeDeg(const Point2& a, const Point2& b, const Point2& c) {
  const Point2 in = b - a;
  const Point2 out = c - b;
  const double norms = in.norm() * out.norm();
  if (norms <= 0.0) return 0.0;
  const double cosine = std::clamp(in.dot(out) / norms, -1.0, 1.0);
  return std::acos(cosine) * 180.0 / M_PI;
}

SegmentProjection projectOntoSegment(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double length_sq = ab.squaredNorm();
  double fraction = 0.0;
  if (length_sq > 0.0) fraction = std::clamp((p - a).dot(ab) / length_sq, 0.0, 1.0);
  const Point2 closest = a + fraction * ab;
  return {(p - closest).norm(), fraction};
}

}  // namespace rail_planner::common
