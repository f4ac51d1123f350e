#include "rail_planner/track/track_map.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rail_planner::track {

using common::SegmentIndex;
using common::StationIndex;

StationIndex TrackMap::addStation(const Station& station) {
  if (!station.position_m.allFinite()) {
    throw std::invalid_argument("[TrackMap::addStation] station " + std::to_string(station.id) +
                                " has a non-finite position");
  }
  if (index_of_id_.count(station.id) != 0) {
    throw std::invalid_argument("[TrackMap::addStation] duplicate station id " +
                                std::to_string(station.id));
  }
  const auto index = static_cast<StationIndex>(stations_.size());
  stations_.push_back(station);
  adjacency_.emplace_back();
  index_of_id_.emplace(station.id, index);
  return index;
}

SegmentIndex TrackMap::addSegment(StationIndex a, StationIndex b, std::optional<double> length_m,
                                  SegmentDirection direction) {
  if (a >= stations_.size() || b >= stations_.size()) {
    throw std::out_of_range("[TrackMap::addSegment] station index out of range");
  }
  if (a == b) {
    throw std::invalid_argument("[TrackMap::addSegment] segment from station " +
                                std::to_string(stations_[a].id) + " to itself");
  }
  if (findSegment(a, b)) {
    throw std::invalid_argument("[TrackMap::addSegment] duplicate segment " +
                                std::to_string(stations_[a].id) + "-" +
                                std::to_string(stations_[b].id));
  }
  const double length =
      length_m ? *length_m : (stations_[a].position_m - stations_[b].position_m).norm();
  if (!std::isfinite(length) || length <= 0.0) {
    std::ostringstream message;
    message << "[TrackMap::addSegment] segment " << stations_[a].id << "-" << stations_[b].id
            << " has non-positive length " << length;
    throw std::invalid_argument(message.str());
  }
  const auto index = static_cast<SegmentIndex>(segments_.size());
  const bool two_way = direction == SegmentDirection::Both;
  segments_.push_back(Segment{a, b, length, direction});
  adjacency_[a].push_back(Adjacent{index, b, true});
  adjacency_[b].push_back(Adjacent{index, a, two_way});
  if (!two_way) ++one_way_count_;
  return index;
}

const Station& TrackMap::station(StationIndex index) const {
  if (index >= stations_.size()) {
    throw std::out_of_range("[TrackMap::station] index " + std::to_string(index) +
                            " out of range");
  }
  return stations_[index];
}

const Segment& TrackMap::segment(SegmentIndex index) const {
  if (index >= segments_.size()) {
    throw std::out_of_range("[TrackMap::segment] index " + std::to_string(index) +
                            " out of range");
  }
  return segments_[index];
}

std::optional<StationIndex> TrackMap::findStation(common::StationId id) const {
  const auto it = index_of_id_.find(id);
  if (it == index_of_id_.end()) return std::nullopt;
  return it->second;
}

StationIndex TrackMap::indexOf(common::StationId id) const {
  const auto found = findStation(id);
  if (!found) throw std::out_of_range("[TrackMap::indexOf] no station " + std::to_string(id));
  return *found;
}

std::optional<SegmentIndex> TrackMap::findSegment(StationIndex a, StationIndex b) const {
  if (a >= adjacency_.size()) return std::nullopt;
  for (const Adjacent& adjacent : adjacency_[a]) {
    if (adjacent.station == b) return adjacent.segment;
  }
  return std::nullopt;
}

bool TrackMap::canDrive(StationIndex from, StationIndex to) const {
  if (from >= adjacency_.size()) return false;
  for (const Adjacent& adjacent : adjacency_[from]) {
    if (adjacent.station == to) return adjacent.drivable;
  }
  return false;
}

double TrackMap::headingChangeDeg(StationIndex prev, StationIndex via, StationIndex next) const {
  return common::headingChangeDeg(station(prev).position_m, station(via).position_m,
                                  station(next).position_m);
}

int TrackMap::countTurns(const std::vector<StationIndex>& route, double turn_angle_deg) const {
  int turns = 0;
  for (std::size_t i = 1; i + 1 < route.size(); ++i) {
    if (isTurn(route[i - 1], route[i], route[i + 1], turn_angle_deg)) ++turns;
  }
  return turns;
}

double TrackMap::routeLength(const std::vector<StationIndex>& route) const {
  double length = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const auto segment_index = findSegment(route[i - 1], route[i]);
    if (!segment_index) {
      throw std::invalid_argument("[TrackMap::routeLength] stations " +
                                  std::to_string(station(route[i - 1]).id) + " and " +
                                  std::to_string(station(route[i]).id) + " are not joined");
    }
    length += segments_[*segment_index].length_m;
  }
  return length;
}

std::size_t TrackMap::componentCount() const {
  std::vector<char> seen(stations_.size(), 0);
  std::vector<StationIndex> stack;
  std::size_t components = 0;
  for (StationIndex start = 0; start < stations_.size(); ++start) {
    if (seen[start]) continue;
    ++components;
    seen[start] = 1;
    stack.push_back(start);
    while (!stack.empty()) {
      const StationIndex s = stack.back();
      stack.pop_back();
      for (const Adjacent& adjacent : adjacency_[s]) {
        if (!seen[adjacent.station]) {
          seen[adjacent.station] = 1;
          stack.push_back(adjacent.station);
        }
      }
    }
  }
  return components;
}

std::vector<TrackIssue> TrackMap::check(const Kinematics& kinematics) const {
  std::vector<TrackIssue> issues;
  const double minimum = kinematics.minimumSegmentLength();
  for (const Segment& segment : segments_) {
    if (segment.length_m < minimum) {
      std::ostringstream message;
      message << "segment " << stations_[segment.a].id << "-" << stations_[segment.b].id
              << " is " << segment.length_m << " m long, shorter than L_a + L_n = " << minimum
              << " m: it cannot be driven under the time-window model";
      issues.push_back({TrackIssue::Severity::Error, message.str()});
    }
  }
  std::size_t isolated = 0;
  for (const auto& neighbours : adjacency_) isolated += neighbours.empty() ? 1 : 0;
  if (isolated > 0 && stations_.size() > 1) {
    issues.push_back({TrackIssue::Severity::Warning,
                      std::to_string(isolated) + " station(s) have no segment"});
  }
  const std::size_t components = componentCount();
  if (components > 1) {
    issues.push_back({TrackIssue::Severity::Warning,
                      "the track is not connected: " + std::to_string(components) +
                          " separate parts"});
  }
  return issues;
}

}  // namespace rail_planner::track
