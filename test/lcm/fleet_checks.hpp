#pragma once

// What the fleet tests judge from the robot agents' own reports (their
// robot_state_t, as adapters::RobotReport): the station zones a reported
// body reaches into, and that no two robots ever shared a zone or met
// head-on on a segment. Shared by lcm_fleet_check (a planner stand-in) and
// lcm_node_fleet_check (the real node).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "rail_planner/track/workshop_config.hpp"
#include "rail_planner_adapters/robot_report.hpp"

namespace rail_planner_lcm::test {

/// The station zones a reported body touches (centre ± L_a/2 against zones
/// of L_n centred on the stations); none for a report without a position.
inline std::set<rail_planner::common::StationIndex> zonesOf(const rail_planner_adapters::RobotReport& r,
                                                           const rail_planner::track::WorkshopConfig& w) {
  using Kind = rail_planner_adapters::RailPosition::Kind;
  if (r.position.kind == Kind::AtStation) return {r.position.station};
  std::set<rail_planner::common::StationIndex> zones;
  if (r.position.kind != Kind::OnSegment) return zones;  // not stated (driving into a plan's start)
  const double half_body = 0.5 * w.kinematics.robot_length_m;
  const double half_zone = 0.5 * w.kinematics.station_zone_m;
  const double length = w.track.segment(r.position.segment).length_m;
  if (r.position.offset_m - half_body < half_zone - 1e-6) zones.insert(r.position.from);
  if (r.position.offset_m + half_body > length - half_zone + 1e-6) zones.insert(r.position.to);
  return zones;
}

/// One robot's use of a zone or a segment, from two consecutive reports that agree.
struct Use {
  rail_planner::common::RobotId robot;
  double begin, end;
};

using Reports = std::map<rail_planner::common::RobotId, std::vector<rail_planner_adapters::RobotReport>>;

/// The zones held and the segments driven (per direction), from consecutive
/// reports that agree (so at most one report period short of what the robots did).
struct Uses {
  std::map<rail_planner::common::StationIndex, std::vector<Use>> zones;
  std::map<std::pair<rail_planner::common::SegmentIndex, rail_planner::common::StationIndex>, std::vector<Use>>
      driving;
};

inline Uses usesOf(const Reports& reports, const rail_planner::track::WorkshopConfig& w) {
  using Kind = rail_planner_adapters::RailPosition::Kind;
  Uses out;
  for (const auto& [robot, list] : reports) {
    for (std::size_t i = 0; i + 1 < list.size(); ++i) {
      const auto& a = list[i];
      const auto& b = list[i + 1];
      EXPECT_LE(a.time, b.time) << "robot " << robot << " reports out of order";
      const auto za = zonesOf(a, w);
      for (const auto z : zonesOf(b, w)) {
        if (za.count(z)) out.zones[z].push_back({robot, a.time, b.time});
      }
      if (a.position.kind == Kind::OnSegment && b.position.kind == Kind::OnSegment &&
          a.position.segment == b.position.segment && a.position.from == b.position.from) {
        out.driving[{a.position.segment, a.position.from}].push_back({robot, a.time, b.time});
      }
    }
  }
  return out;
}

/// How long two robots' reported uses of one zone may overlap and still
/// count as a hand-over. The plans hand a zone over back to back (one
/// robot's t_out is the next one's t_in, no clearance), and the agents
/// execute them on the wall clock in processes the OS schedules, so a
/// follower's front may enter a few milliseconds before the leader's rear is
/// out (8 ms seen under load). Well below one report period (50 ms at the
/// tests' 20 Hz) and far below a real shared zone (seconds).
constexpr double kHandOverJitterS = 0.02;

/// EXPECTs that no two robots were ever in one station zone (beyond a
/// hand-over's jitter), nor head-on on a segment.
/// @return how many pairs of robots used one zone (0: the scenario checks nothing)
inline int expectNoSharedZoneNorHeadOn(const Reports& reports, const rail_planner::track::WorkshopConfig& w) {
  const Uses uses = usesOf(reports, w);
  int zone_checks = 0;
  for (const auto& [zone, list] : uses.zones) {
    for (const auto& x : list) {
      for (const auto& y : list) {
        if (x.robot >= y.robot) continue;
        ++zone_checks;
        EXPECT_FALSE(x.begin < y.end - kHandOverJitterS && y.begin < x.end - kHandOverJitterS)
            << "robots " << x.robot << " and " << y.robot << " both in the zone of station "
            << w.track.station(zone).id << " during [" << std::max(x.begin, y.begin) << ", "
            << std::min(x.end, y.end) << "] s";
      }
    }
  }
  for (const auto& [key, list] : uses.driving) {
    const auto& s = w.track.segment(key.first);
    const auto opposite = uses.driving.find({key.first, key.second == s.a ? s.b : s.a});
    if (opposite == uses.driving.end()) continue;
    for (const auto& x : list) {
      for (const auto& y : opposite->second) {
        EXPECT_FALSE(x.robot != y.robot && x.begin < y.end && y.begin < x.end)
            << "robots " << x.robot << " and " << y.robot << " head-on on segment " << w.track.station(s.a).id
            << "-" << w.track.station(s.b).id;
      }
    }
  }
  return zone_checks;
}

}  // namespace rail_planner_lcm::test
