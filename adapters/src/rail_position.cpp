#include "rail_planner_adapters/rail_position.hpp"

#include <algorithm>
#include <cmath>

#include "internal/checks.hpp"

namespace rail_planner_adapters {

namespace {

using rail_planner::common::StationIndex;
using rail_planner::track::TrackMap;

/// An offset this close outside [0, length] is rounding, not an error.
constexpr double kOffsetSlack_m = 1e-6;

/// "339-387": a segment named by its station ids, for messages.
std::string segmentName(const TrackMap& map, StationIndex from, StationIndex to) {
  return std::to_string(map.station(from).id) + "-" + std::to_string(map.station(to).id);
}

/// The offset clamped into [0, length], or an error when it is too far outside.
Expected<double> checkedOffset(const TrackMap& map, StationIndex from, StationIndex to,
                               rail_planner::common::SegmentIndex segment, double offset_m) {
  const double length_m = map.segment(segment).length_m;
  if (!std::isfinite(offset_m) || offset_m < -kOffsetSlack_m || offset_m > length_m + kOffsetSlack_m) {
    return conversionError("offset_m ", offset_m, " is outside segment ", segmentName(map, from, to),
                           " [0, ", length_m, "] m");
  }
  return std::clamp(offset_m, 0.0, length_m);
}

}  // namespace

bool RailPosition::operator==(const RailPosition& other) const {
  return kind == other.kind && station == other.station && segment == other.segment &&
         from == other.from && to == other.to && offset_m == other.offset_m;
}

Expected<RailPosition> toRailPosition(const RailPositionFields& fields, const TrackMap& map) {
  RailPosition position;
  switch (fields.location) {
    case wire::kLocationUnknown:
      return position;
    case wire::kLocationAtStation: {
      const auto station = internal::stationIndex(map, fields.station, "station");
      if (!station) return ConversionError{station.error()};
      position.kind = RailPosition::Kind::AtStation;
      position.station = *station;
      return position;
    }
    case wire::kLocationOnSegment: {
      const auto from = internal::stationIndex(map, fields.segment_from, "segment_from");
      if (!from) return ConversionError{from.error()};
      const auto to = internal::stationIndex(map, fields.segment_to, "segment_to");
      if (!to) return ConversionError{to.error()};
      const auto segment = *from == *to ? std::nullopt : map.findSegment(*from, *to);
      if (!segment) {
        return conversionError("no segment joins stations ", fields.segment_from, " and ", fields.segment_to);
      }
      const auto offset = checkedOffset(map, *from, *to, *segment, fields.offset_m);
      if (!offset) return ConversionError{offset.error()};
      position.kind = RailPosition::Kind::OnSegment;
      position.segment = *segment;
      position.from = *from;
      position.to = *to;
      position.offset_m = *offset;
      return position;
    }
    default:
      return conversionError("location ", fields.location, " is not a location code (0 unknown, 1 at a station, ",
                             "2 on a segment)");
  }
}

Expected<RailPositionFields> toFields(const RailPosition& position, const TrackMap& map) {
  RailPositionFields fields;
  switch (position.kind) {
    case RailPosition::Kind::Unknown:
      return fields;
    case RailPosition::Kind::AtStation: {
      const auto id = internal::stationId(map, position.station, "position");
      if (!id) return ConversionError{id.error()};
      fields.location = wire::kLocationAtStation;
      fields.station = *id;
      return fields;
    }
    case RailPosition::Kind::OnSegment: {
      const auto from = internal::stationId(map, position.from, "position.from");
      if (!from) return ConversionError{from.error()};
      const auto to = internal::stationId(map, position.to, "position.to");
      if (!to) return ConversionError{to.error()};
      if (position.segment >= map.segmentCount() ||
          map.findSegment(position.from, position.to) != position.segment) {
        return conversionError("position: segment index ", position.segment, " does not join stations ", *from,
                               " and ", *to);
      }
      const auto offset = checkedOffset(map, position.from, position.to, position.segment, position.offset_m);
      if (!offset) return ConversionError{offset.error()};
      fields.location = wire::kLocationOnSegment;
      fields.segment_from = *from;
      fields.segment_to = *to;
      fields.offset_m = *offset;
      return fields;
    }
  }
  return conversionError("position: unknown kind");
}

std::optional<rail_planner::common::Point2> pointOf(const RailPosition& position, const TrackMap& map) {
  switch (position.kind) {
    case RailPosition::Kind::Unknown:
      return std::nullopt;
    case RailPosition::Kind::AtStation:
      if (position.station >= map.stationCount()) return std::nullopt;
      return map.station(position.station).position_m;
    case RailPosition::Kind::OnSegment: {
      if (position.from >= map.stationCount() || position.to >= map.stationCount() ||
          position.segment >= map.segmentCount()) {
        return std::nullopt;
      }
      const double length_m = map.segment(position.segment).length_m;
      const double fraction = length_m > 0.0 ? std::clamp(position.offset_m / length_m, 0.0, 1.0) : 0.0;
      const auto& a = map.station(position.from).position_m;
      const auto& b = map.station(position.to).position_m;
      return rail_planner::common::Point2(a + fraction * (b - a));
    }
  }
  return std::nullopt;
}

}  // namespace rail_planner_adapters
