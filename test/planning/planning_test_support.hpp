#pragma once

// Hand-built track maps for the planner tests (the random ones are in
// fixtures/track_fixtures.hpp), and the shared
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
#include "fixtures/track_fixtures.hpp"

namespace rail_planner::planning::test {

/// Rail kinematics close to a fab's: 1 m/s straight, 0.5 m/s turning, 0.5 m zones, 0.4 m robots.
inline track::Kinematics railKinematics(int max_per_segment = 4) {
  return rail_planner::test::kinematics(1.0, 0.5, 0.5, 0.4, max_per_segment);
}

inline void addStation(track::TrackMap& map, common::StationId id, double x, double y) {
  map.addStation({id, track::StationKind::Junction, {x, y}, ""});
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
