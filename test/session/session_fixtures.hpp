#pragma once

// Helpers of the session tests on top of the coordination fixtures
// (test/coordination/fixtures.hpp: maps, requests, snapshots, the window
// validator), which they reuse rather than copy.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "coordination/fixtures.hpp"
#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::session::test {

using coordination::test::demoKinematics;

/// A workshop on a map with the demo kinematics.
inline track::WorkshopConfig workshop(track::TrackMap map, std::string name = "test") {
  track::WorkshopConfig config;
  config.name = name;
  config.source_file = name + ".yaml";
  config.track = std::move(map);
  config.kinematics = demoKinematics();
  return config;
}

/// Everything a session call must leave alone when it changes nothing.
struct FleetState {
  std::map<common::RobotId, timing::Itinerary> plans;
  std::map<common::RobotId, coordination::RobotStatus> statuses;
  std::size_t closures = 0;
  common::Time now = 0.0;
  common::Time horizon_end = 0.0;
  std::size_t pieces = 0;
};

inline FleetState state(const FleetSession& s) {
  FleetState out;
  out.plans = coordination::test::snapshot(s.coordinator());
  for (const auto id : s.coordinator().robots()) out.statuses[id] = s.coordinator().status(id);
  out.closures = s.coordinator().closures().size();
  out.now = s.now();
  out.horizon_end = s.horizonEnd();
  out.pieces = s.itineraries().size();
  return out;
}

/// ASSERTs that nothing changed, for any robot: itineraries bit for bit
/// (visits and metrics), statuses, closures, the clock and the window.
inline void expectUnchanged(const FleetSession& s, const FleetState& before, const std::string& where) {
  const FleetState now = state(s);
  ASSERT_EQ(now.plans.size(), before.plans.size()) << where;
  for (const auto& [id, old] : before.plans) {
    ASSERT_TRUE(now.plans.count(id)) << where << ": robot " << id << " is gone";
    const auto& it = now.plans.at(id);
    ASSERT_EQ(it.visits.size(), old.visits.size()) << where << ": robot " << id;
    for (std::size_t i = 0; i < it.visits.size(); ++i) {
      ASSERT_EQ(it.visits[i].station, old.visits[i].station) << where << ": robot " << id;
      ASSERT_EQ(it.visits[i].t_in, old.visits[i].t_in) << where << ": robot " << id;
      ASSERT_EQ(it.visits[i].t_out, old.visits[i].t_out) << where << ": robot " << id;
    }
    ASSERT_EQ(it.arrival, old.arrival) << where << ": robot " << id;
    ASSERT_EQ(it.distance_m, old.distance_m) << where << ": robot " << id;
    ASSERT_EQ(it.weighted_distance, old.weighted_distance) << where << ": robot " << id;
    ASSERT_EQ(now.statuses.at(id), before.statuses.at(id)) << where << ": robot " << id;
  }
  ASSERT_EQ(now.closures, before.closures) << where;
  ASSERT_EQ(now.pieces, before.pieces) << where;
  ASSERT_EQ(now.now, before.now) << where;
  ASSERT_EQ(now.horizon_end, before.horizon_end) << where;
}

/// The independent validator on the whole fleet.
inline void expectValid(const FleetSession& s, const std::string& where) {
  const auto report = validation::validate(s.map(), s.config().kinematics, s.itineraries(), s.coordinator().closures());
  ASSERT_TRUE(report.ok()) << where << ": " << report.summary() << "\n"
                           << report.violations[0].describe(s.map());
}

/// Arc length of each visit's station along an itinerary.
inline std::vector<double> arcLengths(const track::TrackMap& map, const timing::Itinerary& it) {
  std::vector<double> s(it.visits.size(), 0.0);
  for (std::size_t i = 1; i < it.visits.size(); ++i) {
    s[i] = s[i - 1] + map.segment(*map.findSegment(it.visits[i - 1].station, it.visits[i].station)).length_m;
  }
  return s;
}

}  // namespace rail_planner::session::test
