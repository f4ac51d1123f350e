#pragma once

// Small hand-built tracks and timed routes for the coordination tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/validation/validator.hpp"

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

/// A w × h grid of 5 m cells with about `blocked` of the cells removed, connected.
inline track::TrackMap randomGrid(std::mt19937& rng, int w, int h, double blocked) {
  std::bernoulli_distribution block(blocked);
  for (;;) {
    track::TrackMap map;
    std::vector<int> index(static_cast<std::size_t>(w * h), -1);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (block(rng)) continue;
        index[static_cast<std::size_t>(y * w + x)] = static_cast<int>(
            map.addStation({y * w + x + 1, track::StationKind::Junction, {x * 5.0, y * 5.0}, ""}));
      }
    }
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int s = index[static_cast<std::size_t>(y * w + x)];
        if (s < 0) continue;
        if (x + 1 < w && index[static_cast<std::size_t>(y * w + x + 1)] >= 0) {
          map.addSegment(static_cast<common::StationIndex>(s), static_cast<common::StationIndex>(index[static_cast<std::size_t>(y * w + x + 1)]));
        }
        if (y + 1 < h && index[static_cast<std::size_t>((y + 1) * w + x)] >= 0) {
          map.addSegment(static_cast<common::StationIndex>(s), static_cast<common::StationIndex>(index[static_cast<std::size_t>((y + 1) * w + x)]));
        }
      }
    }
    if (map.stationCount() > static_cast<std::size_t>(w * h / 2) && map.componentCount() == 1) return map;
  }
}

/// A request with the fields tests usually set.
inline Request request(common::RobotId robot, int priority, common::StationIndex start, common::StationIndex goal,
                       std::string name = "", common::Time release_time = 0.0) {
  Request r;
  r.robot = robot;
  r.priority = priority;
  r.start = start;
  r.goal = goal;
  r.release_time = release_time;
  r.name = std::move(name);
  return r;
}

inline std::vector<Request> randomRequests(std::mt19937& rng, const track::TrackMap& map, int robots) {
  std::vector<common::StationIndex> cells(map.stationCount());
  for (common::StationIndex s = 0; s < cells.size(); ++s) cells[s] = s;
  std::shuffle(cells.begin(), cells.end(), rng);
  std::vector<int> priorities(static_cast<std::size_t>(robots));
  for (int i = 0; i < robots; ++i) priorities[static_cast<std::size_t>(i)] = i + 1;
  std::shuffle(priorities.begin(), priorities.end(), rng);
  std::vector<Request> requests;
  for (int i = 0; i < robots; ++i) {
    Request r;
    r.robot = i + 1;
    r.priority = priorities[static_cast<std::size_t>(i)];
    r.start = cells[static_cast<std::size_t>(i)];
    r.goal = cells[static_cast<std::size_t>(robots + i)];
    requests.push_back(r);
  }
  return requests;
}

/// randomRequests() released one after the other, `spacing` seconds apart.
inline std::vector<Request> staggered(std::mt19937& rng, const track::TrackMap& map, int robots, double spacing) {
  auto requests = randomRequests(rng, map, robots);
  for (std::size_t i = 0; i < requests.size(); ++i) requests[i].release_time = spacing * static_cast<double>(i);
  return requests;
}

/// Every robot's itinerary, by id.
inline std::map<common::RobotId, timing::Itinerary> snapshot(const Coordinator& c) {
  std::map<common::RobotId, timing::Itinerary> out;
  for (const common::RobotId id : c.robots()) out[id] = c.itinerary(id);
  return out;
}

/// ASSERTs that the robots an event did not report keep their itineraries bit for bit.
inline void expectUntouched(const Coordinator& c, const std::map<common::RobotId, timing::Itinerary>& before,
                     const EventResult& result, const std::string& where) {
  std::set<common::RobotId> changed;
  for (const auto& change : result.changes) changed.insert(change.robot);
  for (const auto& [id, it] : before) {
    if (changed.count(id)) continue;
    const auto robots = c.robots();
    ASSERT_TRUE(std::find(robots.begin(), robots.end(), id) != robots.end()) << where;
    const auto& now = c.itinerary(id);
    ASSERT_EQ(now.visits.size(), it.visits.size()) << where << ": robot " << id << " changed unreported";
    for (std::size_t i = 0; i < it.visits.size(); ++i) {
      ASSERT_EQ(now.visits[i].station, it.visits[i].station) << where << ": robot " << id;
      ASSERT_EQ(now.visits[i].t_in, it.visits[i].t_in) << where << ": robot " << id;
      ASSERT_EQ(now.visits[i].t_out, it.visits[i].t_out) << where << ": robot " << id;
    }
  }
}

/// The plans as far as the coordinator vouches for them: the visits entered
/// by `end`; a held robot's open-ended stand lasts until it is tried again
/// (the next roll), so it is cut at `end` too (kept at least 3 s, more than
/// any pass, so the cut itself is drivable).
inline std::vector<timing::Itinerary> cutAt(const Coordinator& c, common::Time end) {
  std::vector<timing::Itinerary> out;
  for (timing::Itinerary it : c.itineraries()) {
    std::size_t keep = 0;
    while (keep < it.visits.size() && it.visits[keep].t_in <= end) ++keep;
    it.visits.resize(keep);
    if (!it.visits.empty() && it.visits.back().t_out == common::kInfiniteTime &&
        c.status(it.robot) == RobotStatus::Held) {
      it.visits.back().t_out = std::max(end, it.visits.back().t_in + 3.0);
    }
    out.push_back(it);
  }
  return out;
}

/// The independent validator on the plans cut at horizonEnd().
inline validation::ValidationReport validateWindow(const Coordinator& c) {
  return validation::validate(c.map(), c.kinematics(), cutAt(c, c.horizonEnd()), c.closures());
}

inline void expectValidInWindow(const Coordinator& c, const std::string& where) {
  ASSERT_LT(c.horizonEnd(), common::kInfiniteTime) << where;
  const auto report = validateWindow(c);
  ASSERT_TRUE(report.ok()) << where << " (window to " << c.horizonEnd() << " s): " << report.summary()
                           << "\n" << report.violations[0].describe(c.map());
}

/// An event's changes and leftover conflicts, one per line (for failure messages).
inline std::string explain(const EventResult& result, const track::TrackMap& map) {
  std::string out = result.event;
  for (const auto& change : result.changes) {
    out += "\n  " + std::to_string(change.robot) + " " + toString(change.what) + " " +
           toString(change.strategy) + ": " + change.why;
  }
  for (const auto& conflict : result.conflicts_after) out += "\n  left: " + conflict.describe(map);
  return out;
}

/// The stations nobody holds from `now` − 1 s on (where a new request may start).
inline std::vector<common::StationIndex> stationsFreeFrom(const Coordinator& c, common::Time now) {
  std::vector<common::StationIndex> free;
  for (common::StationIndex s = 0; s < c.map().stationCount(); ++s) {
    const auto& holds = c.table().stationHolds(s);
    if (std::all_of(holds.begin(), holds.end(),
                    [&](const reservation::StationHold& h) { return h.t_out < now - 1.0; })) {
      free.push_back(s);
    }
  }
  return free;
}

/// A new robot `id` released at `now` between two stations nobody holds from
/// then on, random priority 1–9; nullopt when fewer than two are free.
inline std::optional<Request> newRequestAt(std::mt19937& rng, const Coordinator& c, common::Time now,
                                           common::RobotId id) {
  std::vector<common::StationIndex> free = stationsFreeFrom(c, now);
  if (free.size() < 2) return std::nullopt;
  std::shuffle(free.begin(), free.end(), rng);
  Request r;
  r.robot = id;
  r.priority = std::uniform_int_distribution<int>(1, 9)(rng);
  r.start = free[0];
  r.goal = free[1];
  r.release_time = now;
  return r;
}

/// A robot picked at random among those with one of `statuses`; nullopt when none has.
inline std::optional<common::RobotId> randomRobot(std::mt19937& rng, const Coordinator& c,
                                                  std::initializer_list<RobotStatus> statuses) {
  std::vector<common::RobotId> candidates;
  for (const common::RobotId id : c.robots()) {
    if (std::find(statuses.begin(), statuses.end(), c.status(id)) != statuses.end()) candidates.push_back(id);
  }
  if (candidates.empty()) return std::nullopt;
  return candidates[std::uniform_int_distribution<std::size_t>(0, candidates.size() - 1)(rng)];
}

}  // namespace rail_planner::coordination::test
