#pragma once

#include <optional>
#include <string>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"

namespace rail_planner::track {

/// What a station is for. Every rail cell is a station; most are junctions.
enum class StationKind { MaterialStation, Workstation, Junction };

/// "material_station", "workstation", "junction" (the YAML spelling).
const char* toString(StationKind kind);
/// Inverse of toString(); nullopt for an unknown spelling.
std::optional<StationKind> stationKindFromString(const std::string& text);

/// A station: a point on the rail with a zone of length L_n around it.
struct Station {
  common::StationId id = 0;       ///< the user's number (paper numbering)
  StationKind kind = StationKind::Junction;
  common::Point2 position_m{0.0, 0.0};
  std::string name;               ///< optional label, e.g. "M1"
};

/// Which ways a segment may be driven.
enum class SegmentDirection {
  Both,     ///< two-way (the default)
  Forward   ///< one-way, only from its first end `a` to its second end `b`
};

/// "both", "forward" (the YAML spelling of a segment's `direction`).
const char* toString(SegmentDirection direction);
/// Inverse of toString(); nullopt for an unknown spelling.
std::optional<SegmentDirection> segmentDirectionFromString(const std::string& text);

/// A single-lane rail segment between two stations, two-way unless `direction` says otherwise.
struct Segment {
  common::StationIndex a = common::kNoStation;
  common::StationIndex b = common::kNoStation;
  double length_m = 0.0;
  SegmentDirection direction = SegmentDirection::Both;

  /// True when a robot may drive this segment leaving from end `from` (an end of it).
  bool allowsFrom(common::StationIndex from) const {
    return direction == SegmentDirection::Both || from == a;
  }

  /// The end that is not `s`. @throw std::invalid_argument if s is neither end.
  common::StationIndex otherEnd(common::StationIndex s) const;
};

}  // namespace rail_planner::track
