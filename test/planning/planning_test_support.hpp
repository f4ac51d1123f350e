#pragma once

// Hand-built and random track maps for the planner tests, and the shared
// conflict-free invariant (validation::validate, the independent checker).

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "rail_planner/timing/closure.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::planning::test {

/// Rail kinematics close to a fab's: 1 m/s straight, 0.5 m/s turning, 0.5 m zones, 0.4 m robots.
inline track::Kinematics railKinematics(int max_per_segment = 4) {
  track::Kinematics k;
  k.straight_speed_mps = 1.0;
  k.turn_speed_mps = 0.5;
  k.station_zone_m = 0.5;
  k.robot_length_m = 0.4;
  k.max_robots_per_segment = max_per_segment;
  k.turn_angle_deg = 30.0;
  return k;
}

inline void addStation(track::TrackMap& map, common::StationId id, double x, double y) {
  map.addStation({id, track::StationKind::Junction, {x, y}, ""});
}

/**
 * A random connected track: a rows × cols lattice with 2 m spacing, jittered
 * positions (so turn angles vary), a random spanning tree plus extra edges
 * with probability `extra`, and some random segment lengths above the
 * geometric distance (curved rail).
 */
inline track::TrackMap randomTrack(std::uint32_t seed, int rows, int cols, double extra) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  track::TrackMap map;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      addStation(map, r * cols + c + 1, 2.0 * c + jitter(random), 2.0 * r + jitter(random));
    }
  }
  struct Edge { int a, b; };
  std::vector<Edge> edges;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (c + 1 < cols) edges.push_back({r * cols + c, r * cols + c + 1});
      if (r + 1 < rows) edges.push_back({r * cols + c, (r + 1) * cols + c});
    }
  }
  std::shuffle(edges.begin(), edges.end(), random);
  std::vector<int> parent(static_cast<std::size_t>(rows * cols));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  for (const Edge& edge : edges) {
    const int ra = find(edge.a);
    const int rb = find(edge.b);
    const bool tree = ra != rb;
    if (tree) parent[static_cast<std::size_t>(ra)] = rb;
    if (tree || unit(random) < extra) {
      const auto a = static_cast<common::StationIndex>(edge.a);
      const auto b = static_cast<common::StationIndex>(edge.b);
      const double straight = (map.station(a).position_m - map.station(b).position_m).norm();
      const double length = unit(random) < 0.2 ? straight * (1.0 + unit(random)) : straight;
      map.addSegment(a, b, length);
    }
  }
  return map;
}

/// Distinct random stations.
inline std::vector<common::StationIndex> distinctStations(std::mt19937& random, std::size_t count,
                                                          std::size_t total) {
  std::vector<common::StationIndex> all(total);
  std::iota(all.begin(), all.end(), 0);
  std::shuffle(all.begin(), all.end(), random);
  all.resize(count);
  return all;
}

/// Expects validation::validate() to find nothing, printing what it found.
inline void expectConflictFree(const track::TrackMap& map, const track::Kinematics& kinematics,
                               const std::vector<timing::Itinerary>& itineraries,
                               const std::vector<timing::Closure>& closures = {},
                               const validation::ValidatorOptions& options = {}) {
  const auto report = validation::validate(map, kinematics, itineraries, closures, options);
  EXPECT_TRUE(report.ok()) << report.summary();
  std::size_t shown = 0;
  for (const auto& violation : report.violations) {
    if (++shown > 10) break;
    ADD_FAILURE() << violation.describe(map);
  }
}

/// The waits an itinerary chose, one per visit (goal: 0), for computeRouteTiming.
inline std::vector<double> waitsOf(const track::TrackMap& map, const timing::WindowModel& model,
                            const timing::Itinerary& itinerary) {
  const auto route = itinerary.route();
  std::vector<double> waits(route.size(), 0.0);
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    const auto pass = timing::passKindAt(map, model.kinematics(), route, i);
    waits[i] = std::max(0.0, itinerary.visits[i].t_out - itinerary.visits[i].t_in - model.passDuration(pass));
  }
  return waits;
}

/// The itinerary's visits are exactly the windows computeRouteTiming gives its route and waits.
inline void expectMatchesRouteTiming(const track::TrackMap& map, const timing::WindowModel& model,
                              const timing::Itinerary& itinerary) {
  ASSERT_FALSE(itinerary.empty());
  const auto route = itinerary.route();
  const auto timing = timing::computeRouteTiming(map, model, route, itinerary.visits.front().t_in,
                                                 waitsOf(map, model, itinerary));
  ASSERT_EQ(timing.stations.size(), itinerary.visits.size());
  for (std::size_t i = 0; i < route.size(); ++i) {
    EXPECT_NEAR(timing.stations[i].t_in, itinerary.visits[i].t_in, 1e-9) << "visit " << i;
    if (i + 1 < route.size()) {
      EXPECT_NEAR(timing.stations[i].t_out, itinerary.visits[i].t_out, 1e-9) << "visit " << i;
    } else {
      EXPECT_EQ(itinerary.visits[i].t_out, common::kInfiniteTime);
    }
  }
  EXPECT_NEAR(timing.arrival, itinerary.arrival, 1e-9);
  EXPECT_NEAR(timing.distance_m, itinerary.distance_m, 1e-9);
  EXPECT_EQ(timing.turns, itinerary.turns);
  EXPECT_NEAR(itinerary.departure, itinerary.visits.front().t_out, 1e-12);
}

}  // namespace rail_planner::planning::test
