// Names and human-readable lines for validation results.
#include <sstream>

#include "rail_planner/validation/validator.hpp"
#include "validation/internal/format.hpp"

namespace rail_planner::validation {
namespace {

std::string stationLabel(const track::TrackMap& map, common::StationIndex index,
                         common::StationId id) {
  std::string label = std::to_string(id);
  if (index < map.stationCount() && !map.station(index).name.empty()) {
    label += " (" + map.station(index).name + ")";
  }
  return label;
}

}  // namespace

const char* toString(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::Node: return "node";
    case ViolationKind::Occupying: return "occupying";
    case ViolationKind::OppositeDirection: return "opposite_direction";
    case ViolationKind::Capacity: return "capacity";
    case ViolationKind::Fifo: return "fifo";
    case ViolationKind::Closure: return "closure";
    case ViolationKind::Kinematic: return "kinematic";
    case ViolationKind::WrongWay: return "wrong_way";
  }
  return "unknown";
}

std::string Violation::describe(const track::TrackMap& map) const {
  std::ostringstream out;
  out << toString(kind) << ": robot" << (robots.size() == 1 ? " " : "s ");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (i > 0) out << ", ";
    out << robots[i];
  }
  if (atStation()) {
    out << " at station " << stationLabel(map, station, station_id);
  } else if (segment != common::kNoSegment) {
    out << " on segment " << stationLabel(map, from, from_id) << " -> "
        << stationLabel(map, to, to_id);
  } else if (from != common::kNoStation) {
    out << " between stations " << stationLabel(map, from, from_id) << " and "
        << stationLabel(map, to, to_id);
  }
  out << " during " << internal::span(t_begin, t_end) << " s";
  if (!detail.empty()) out << ": " << detail;
  return out.str();
}

std::string ValidationReport::summary() const {
  std::ostringstream out;
  if (ok()) {
    out << "conflict-free";
  } else {
    out << violations.size() << (violations.size() == 1 ? " violation (" : " violations (");
    bool first = true;
    for (std::size_t k = 0; k < kViolationKindCount; ++k) {
      if (counts[k] == 0) continue;
      if (!first) out << ", ";
      first = false;
      out << counts[k] << ' ' << toString(static_cast<ViolationKind>(k));
    }
    out << ')';
  }
  out << ": " << robots_checked << " robots, " << visits_checked << " visits, "
      << occupancies_checked << " segment occupancies";
  return out.str();
}

}  // namespace rail_planner::validation
