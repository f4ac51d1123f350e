#include "rail_planner/timing/conflict.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rail_planner::timing {

const char* toString(ConflictKind kind) {
  switch (kind) {
    case ConflictKind::Node: return "node";
    case ConflictKind::Occupying: return "occupying";
    case ConflictKind::OppositeDirection: return "opposite_direction";
    case ConflictKind::Capacity: return "capacity";
    case ConflictKind::Fifo: return "fifo";
    case ConflictKind::Closure: return "closure";
  }
  return "node";
}

bool Conflict::involves(common::RobotId robot) const {
  return std::find(robots.begin(), robots.end(), robot) != robots.end();
}

namespace {
std::string formatTime(common::Time t) {
  if (std::isinf(t)) return t > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", t);
  return buffer;
}
}  // namespace

std::string Conflict::describe(const track::TrackMap& map) const {
  std::string line = toString(kind);
  line += ": robot";
  if (robots.size() > 1) line += "s";
  for (std::size_t i = 0; i < robots.size(); ++i) {
    line += i == 0 ? " " : (i + 1 == robots.size() ? " and " : ", ");
    line += std::to_string(robots[i]);
  }
  if (atStation()) {
    line += " at station " + std::to_string(map.station(station).id);
  } else if (from != common::kNoStation && to != common::kNoStation) {
    line += " on segment " + std::to_string(map.station(from).id) + "-" +
            std::to_string(map.station(to).id);
  }
  line += " during [" + formatTime(t_begin) + ", " + formatTime(t_end) + "] s";
  return line;
}

std::vector<std::size_t> countByKind(const std::vector<Conflict>& conflicts) {
  std::vector<std::size_t> counts(kConflictKindCount, 0);
  for (const Conflict& conflict : conflicts) ++counts[static_cast<std::size_t>(conflict.kind)];
  return counts;
}

}  // namespace rail_planner::timing
