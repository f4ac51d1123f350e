#include "rail_planner/sim/safety_checker.hpp"

#include <algorithm>
#include <cstdio>
#include <unordered_map>

namespace rail_planner::sim {

namespace {
constexpr double kEdge_m = 1e-6;  // bodies that only touch do not overlap
}

const char* toString(SafetyKind kind) {
  switch (kind) {
    case SafetyKind::Zone: return "zone";
    case SafetyKind::HeadOn: return "head_on";
    case SafetyKind::Capacity: return "capacity";
  }
  return "?";
}

std::string SafetyViolation::describe(const track::TrackMap& map) const {
  std::string who;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    who += (i == 0 ? "" : i + 1 == robots.size() ? " and " : ", ") + std::to_string(robots[i]);
  }
  std::string where;
  if (station != common::kNoStation) {
    where = "at station " + std::to_string(map.station(station).id);
  } else {
    const auto& s = map.segment(segment);
    where = "on segment " + std::to_string(map.station(s.a).id) + "-" + std::to_string(map.station(s.b).id);
  }
  char when[96];
  std::snprintf(when, sizeof(when), "from %.3f s to %.3f s", first_seen, last_seen);
  return std::string(toString(kind)) + ": robots " + who + " " + where + " " + when;
}

SafetyChecker::SafetyChecker(const track::TrackMap& map, const track::Kinematics& kinematics)
    : map_(&map), kinematics_(kinematics) {}

void SafetyChecker::found(common::Time t, SafetyViolation v, std::map<Key, std::size_t>& now_active,
                          std::vector<SafetyViolation>& fresh) {
  std::sort(v.robots.begin(), v.robots.end());
  const std::size_t place = v.station != common::kNoStation ? v.station : map_->stationCount() + v.segment;
  Key key{static_cast<int>(v.kind), place, v.robots};
  if (now_active.count(key) != 0) return;
  const auto it = active_.find(key);
  if (it != active_.end()) {
    violations_[it->second].last_seen = t;
    now_active[key] = it->second;
    return;
  }
  v.first_seen = v.last_seen = t;
  now_active[key] = violations_.size();
  violations_.push_back(v);
  fresh.push_back(v);
}

std::array<common::StationIndex, 2> SafetyChecker::zonesOf(const TruePosition& p) const {
  std::array<common::StationIndex, 2> zones{common::kNoStation, common::kNoStation};
  if (p.station != common::kNoStation) {
    map_->station(p.station);  // range check
    zones[0] = p.station;
    return zones;
  }
  const double reach = 0.5 * (kinematics_.station_zone_m + kinematics_.robot_length_m) - kEdge_m;
  const double length = map_->segment(p.segment).length_m;
  if (p.offset_m < reach) zones[0] = p.from;
  if (length - p.offset_m < reach) zones[1] = p.to;
  return zones;
}

std::vector<SafetyViolation> SafetyChecker::check(common::Time t, const std::vector<TruePosition>& positions) {
  ++checks_;
  std::unordered_map<common::StationIndex, std::vector<common::RobotId>> in_zone;
  std::unordered_map<common::SegmentIndex, std::vector<const TruePosition*>> on_segment;
  for (const TruePosition& p : positions) {
    for (const common::StationIndex zone : zonesOf(p)) {
      if (zone != common::kNoStation) in_zone[zone].push_back(p.robot);
    }
    if (p.station == common::kNoStation) on_segment[p.segment].push_back(&p);
  }
  std::map<Key, std::size_t> now_active;
  std::vector<SafetyViolation> fresh;
  // Deterministic order: by station, then by segment.
  std::vector<common::StationIndex> stations;
  for (const auto& [s, robots] : in_zone) {
    if (robots.size() > 1) stations.push_back(s);
  }
  std::sort(stations.begin(), stations.end());
  for (const common::StationIndex s : stations) {
    SafetyViolation v;
    v.kind = SafetyKind::Zone;
    v.station = s;
    v.robots = in_zone[s];
    found(t, v, now_active, fresh);
  }
  std::vector<common::SegmentIndex> segments;
  for (const auto& [g, robots] : on_segment) {
    if (robots.size() > 1) segments.push_back(g);
  }
  std::sort(segments.begin(), segments.end());
  for (const common::SegmentIndex g : segments) {
    const auto& here = on_segment[g];
    for (std::size_t i = 0; i < here.size(); ++i) {
      for (std::size_t j = i + 1; j < here.size(); ++j) {
        if (here[i]->from == here[j]->from) continue;
        SafetyViolation v;
        v.kind = SafetyKind::HeadOn;
        v.segment = g;
        v.robots = {here[i]->robot, here[j]->robot};
        found(t, v, now_active, fresh);
      }
    }
    const int capacity = kinematics_.segmentCapacity(map_->segment(g).length_m);
    if (static_cast<int>(here.size()) > capacity) {
      SafetyViolation v;
      v.kind = SafetyKind::Capacity;
      v.segment = g;
      for (const TruePosition* p : here) v.robots.push_back(p->robot);
      found(t, v, now_active, fresh);
    }
  }
  active_ = std::move(now_active);
  return fresh;
}

}  // namespace rail_planner::sim
