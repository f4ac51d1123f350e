#pragma once

// Seeded random small tracks and brute-force route enumeration for the
// routing tests.

#include <algorithm>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::test {

/// A random track: n stations at random positions, a random spanning forest
/// (one tree, or two when `split`), a few extra segments, lengths drawn
/// independently of the positions in [L_a + L_n, L_a + L_n + 4].
inline track::TrackMap randomTrack(std::mt19937& rng, int n, const track::Kinematics& kinematics,
                                   bool split) {
  std::uniform_real_distribution<double> coordinate(0.0, 10.0);
  std::uniform_real_distribution<double> extra_length(0.0, 4.0);
  track::TrackMap map;
  for (int i = 0; i < n; ++i) {
    track::Station station;
    station.id = 100 + i;
    station.position_m = common::Point2(coordinate(rng), coordinate(rng));
    map.addStation(station);
  }
  const double minimum = kinematics.minimumSegmentLength();
  const int first_of_second = split ? n / 2 : n;  // stations >= this form a second component
  const auto same_component = [&](int a, int b) {
    return (a < first_of_second) == (b < first_of_second);
  };
  for (int i = 1; i < n; ++i) {
    if (i == first_of_second) continue;  // root of the second tree
    const int lo = i < first_of_second ? 0 : first_of_second;
    std::uniform_int_distribution<int> parent(lo, i - 1);
    map.addSegment(static_cast<common::StationIndex>(i),
                   static_cast<common::StationIndex>(parent(rng)), minimum + extra_length(rng));
  }
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_int_distribution<int> extras(0, n / 2 + 1);
  const int extra = extras(rng);
  for (int k = 0; k < extra; ++k) {
    const int a = pick(rng);
    const int b = pick(rng);
    if (a == b || !same_component(a, b)) continue;
    const auto sa = static_cast<common::StationIndex>(a);
    const auto sb = static_cast<common::StationIndex>(b);
    if (map.findSegment(sa, sb)) continue;
    map.addSegment(sa, sb, minimum + extra_length(rng));
  }
  return map;
}

/// Calls visit(route) for every simple path from `from` to `to`.
inline void forEachSimplePath(const track::TrackMap& map, common::StationIndex from,
                              common::StationIndex to,
                              const std::function<void(const std::vector<common::StationIndex>&)>& visit) {
  std::vector<common::StationIndex> path{from};
  std::vector<bool> on_path(map.stationCount(), false);
  on_path[from] = true;
  std::function<void()> extend = [&]() {
    const common::StationIndex here = path.back();
    if (here == to) {
      visit(path);
      return;
    }
    for (const track::Adjacent& adjacent : map.neighbours(here)) {
      if (on_path[adjacent.station]) continue;
      on_path[adjacent.station] = true;
      path.push_back(adjacent.station);
      extend();
      path.pop_back();
      on_path[adjacent.station] = false;
    }
  };
  extend();
}

/// The least Table 1 travel time over every walk from `from` to `to` that
/// drives no directed arc twice (stations may repeat), by exhaustive depth-first
/// search; +inf when there is none. A fastest walk never needs to drive an arc
/// twice in one direction nor to continue past `to`. Branches are cut once the
/// travel time of the walk so far (as a route of its own) reaches the best
/// found: extending a walk by one station adds that station's pass plus the
/// segment's t_jk, both >= 0, so the cut loses nothing (checked as it goes).
inline double bruteForceFastestWalk(const track::TrackMap& map, const timing::WindowModel& model,
                                    common::StationIndex from, common::StationIndex to) {
  if (from == to) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<common::StationIndex> path{from};
  // used[segment * 2 + direction]: direction 0 = a -> b, 1 = b -> a
  std::vector<bool> used(2 * map.segmentCount(), false);
  std::function<void(double)> extend = [&](double time_so_far) {
    const common::StationIndex here = path.back();
    for (const track::Adjacent& adjacent : map.neighbours(here)) {
      const auto& segment = map.segment(adjacent.segment);
      const std::size_t arc = 2 * adjacent.segment + (segment.a == here ? 0 : 1);
      if (used[arc]) continue;
      used[arc] = true;
      path.push_back(adjacent.station);
      const double time = timing::computeRouteTiming(map, model, path, 0.0).travel_time;
      if (time < time_so_far - 1e-12) {
        ADD_FAILURE() << "extending a walk made it faster: the brute force's cut is unsound";
      }
      if (adjacent.station == to) {
        best = std::min(best, time);
      } else if (time < best) {
        extend(time);
      }
      path.pop_back();
      used[arc] = false;
    }
  };
  extend(0.0);
  return best;
}

}  // namespace rail_planner::test
