#include "rail_planner/routing/occupancy_weights.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rail_planner::routing {

using common::StationIndex;

namespace {

[[noreturn]] void throwBadStation(const char* method, StationIndex station, std::size_t count) {
  throw std::out_of_range(std::string("[") + method + "] station index " +
                          std::to_string(station) + " out of range (" + std::to_string(count) +
                          " stations)");
}

}  // namespace

NodeOccupancy::NodeOccupancy(std::size_t station_count) : counts_(station_count, 0) {}

NodeOccupancy NodeOccupancy::fromRoutes(std::size_t station_count,
                                        const std::vector<std::vector<StationIndex>>& routes) {
  NodeOccupancy occupancy(station_count);
  for (const auto& route : routes) occupancy.addRoute(route);
  return occupancy;
}

std::vector<StationIndex> NodeOccupancy::distinctStations(
    const char* method, const std::vector<StationIndex>& route) const {
  std::vector<StationIndex> stations(route);
  for (const StationIndex s : stations) {
    if (s >= counts_.size()) throwBadStation(method, s, counts_.size());
  }
  std::sort(stations.begin(), stations.end());
  stations.erase(std::unique(stations.begin(), stations.end()), stations.end());
  return stations;
}

void NodeOccupancy::addRoute(const std::vector<StationIndex>& route) {
  for (const StationIndex s : distinctStations("NodeOccupancy::addRoute", route)) {
    ++counts_[s];
    ++total_;
  }
  ++route_count_;
}

void NodeOccupancy::removeRoute(const std::vector<StationIndex>& route) {
  const auto stations = distinctStations("NodeOccupancy::removeRoute", route);
  if (route_count_ == 0) {
    throw std::invalid_argument("[NodeOccupancy::removeRoute] no route is counted");
  }
  for (const StationIndex s : stations) {
    if (counts_[s] == 0) {
      throw std::invalid_argument("[NodeOccupancy::removeRoute] station index " +
                                  std::to_string(s) + " is not counted: route was never added");
    }
  }
  for (const StationIndex s : stations) {
    --counts_[s];
    --total_;
  }
  --route_count_;
}

std::uint32_t NodeOccupancy::count(StationIndex station) const {
  if (station >= counts_.size()) throwBadStation("NodeOccupancy::count", station, counts_.size());
  return counts_[station];
}

double NodeOccupancy::occupancy(StationIndex station) const {
  if (station >= counts_.size()) {
    throwBadStation("NodeOccupancy::occupancy", station, counts_.size());
  }
  if (total_ == 0) return 0.0;
  return static_cast<double>(counts_[station]) / static_cast<double>(total_);
}

std::vector<double> NodeOccupancy::occupancies() const {
  std::vector<double> f(counts_.size(), 0.0);
  if (total_ == 0) return f;
  const double total = static_cast<double>(total_);
  for (std::size_t i = 0; i < counts_.size(); ++i) f[i] = counts_[i] / total;
  return f;
}

double occupancyEdgeWeight(const NodeOccupancy& occupancy, StationIndex to, double length_m) {
  return (1.0 + occupancy.occupancy(to)) * length_m;
}

double weightedLength(const track::TrackMap& map, const std::vector<StationIndex>& route,
                      const NodeOccupancy& occupancy) {
  if (occupancy.stationCount() != map.stationCount()) {
    throw std::invalid_argument("[weightedLength] occupancy has " +
                                std::to_string(occupancy.stationCount()) +
                                " stations, the map " + std::to_string(map.stationCount()));
  }
  for (const StationIndex s : route) {
    if (s >= map.stationCount()) throwBadStation("weightedLength", s, map.stationCount());
  }
  double sum = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const auto segment = map.findSegment(route[i - 1], route[i]);
    if (!segment) {
      throw std::invalid_argument("[weightedLength] stations " +
                                  std::to_string(map.station(route[i - 1]).id) + " and " +
                                  std::to_string(map.station(route[i]).id) + " are not joined");
    }
    sum += occupancyEdgeWeight(occupancy, route[i], map.segment(*segment).length_m);
  }
  return sum;
}

OccupancyWeighting::OccupancyWeighting(const NodeOccupancy& occupancy)
    : occupancy_(occupancy.occupancies()) {}

double OccupancyWeighting::operator()(const ArcView& arc) const {
  if (arc.to >= occupancy_.size()) {
    throwBadStation("OccupancyWeighting::operator()", arc.to, occupancy_.size());
  }
  return (1.0 + occupancy_[arc.to]) * arc.length_m;
}

}  // namespace rail_planner::routing
