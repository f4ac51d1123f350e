#pragma once

// Brute-force route enumeration for the routing tests (their seeded random
// tracks: fixtures/track_fixtures.hpp, randomTreeTrack).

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
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::test {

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
