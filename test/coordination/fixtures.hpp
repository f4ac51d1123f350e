#pragma once

// Small hand-built tracks and timed routes for the coordination tests.
#include <string>
#include <vector>

#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::coordination::test {

/// The demo workshop's kinematics: t_s 3 s, t_0 = t_e 1.5 s, 5 m segments take 5 s.
inline track::Kinematics demoKinematics() {
  track::Kinematics k;
  k.straight_speed_mps = 1.0;
  k.turn_speed_mps = 0.5;
  k.station_zone_m = 2.0;
  k.robot_length_m = 1.0;
  k.max_robots_per_segment = 4;
  k.turn_angle_deg = 30.0;
  return k;
}

/// A full grid of w × h stations, 5 m apart; station id = y * w + x + 1, index = y * w + x.
inline track::TrackMap gridMap(int w, int h, double cell_m = 5.0) {
  track::TrackMap map;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      map.addStation({y * w + x + 1, track::StationKind::Junction, {x * cell_m, y * cell_m}, ""});
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto s = static_cast<common::StationIndex>(y * w + x);
      if (x + 1 < w) map.addSegment(s, s + 1);
      if (y + 1 < h) map.addSegment(s, s + static_cast<common::StationIndex>(w));
    }
  }
  return map;
}

/// A route timed by Table 1 (no waiting unless given), parked at its goal.
inline timing::Itinerary timed(const track::TrackMap& map, const track::Kinematics& kinematics,
                               common::RobotId robot, const std::vector<common::StationIndex>& route,
                               common::Time departure, const std::vector<common::Duration>& waits = {},
                               bool park = true) {
  const timing::WindowModel model(kinematics);
  const auto timing = timing::computeRouteTiming(map, model, route, departure, waits, park);
  timing::Itinerary itinerary;
  itinerary.robot = robot;
  itinerary.priority = static_cast<int>(robot);
  for (const auto& window : timing.stations) {
    itinerary.visits.push_back({window.station, window.t_in, window.t_out});
  }
  itinerary.departure = timing.stations.front().t_out;
  itinerary.arrival = timing.arrival;
  itinerary.travel_time = timing.travel_time;
  itinerary.waiting = timing.waiting;
  itinerary.distance_m = timing.distance_m;
  itinerary.weighted_distance = timing.distance_m;
  itinerary.turns = timing.turns;
  return itinerary;
}

}  // namespace rail_planner::coordination::test
