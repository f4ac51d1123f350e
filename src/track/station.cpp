#include "rail_planner/track/station.hpp"

#include <stdexcept>

namespace rail_planner::track {

const char* toString(StationKind kind) {
  switch (kind) {
    case StationKind::MaterialStation: return "material_station";
    case StationKind::Workstation: return "workstation";
    case StationKind::Junction: return "junction";
  }
  return "junction";
}

std::optional<StationKind> stationKindFromString(const std::string& text) {
  if (text == "material_station") return StationKind::MaterialStation;
  if (text == "workstation") return StationKind::Workstation;
  if (text == "junction") return StationKind::Junction;
  return std::nullopt;
}

const char* toString(SegmentDirection direction) {
  return direction == SegmentDirection::Forward ? "forward" : "both";
}

std::optional<SegmentDirection> segmentDirectionFromString(const std::string& text) {
  if (text == "both") return SegmentDirection::Both;
  if (text == "forward") return SegmentDirection::Forward;
  return std::nullopt;
}

common::StationIndex Segment::otherEnd(common::StationIndex s) const {
  if (s == a) return b;
  if (s == b) return a;
  throw std::invalid_argument("[Segment::otherEnd] station " + std::to_string(s) +
                              " is not an end of this segment");
}

}  // namespace rail_planner::track
