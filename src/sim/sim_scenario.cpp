#include "rail_planner/sim/sim_scenario.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

namespace rail_planner::sim {

tasks::DeliverySetup workshopDeliverySetup(const track::WorkshopConfig& workshop) {
  tasks::DeliverySetup setup;
  setup.materials.push_back({"part", 1.0});
  const track::TrackMap& map = workshop.track;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.station(s).kind == track::StationKind::MaterialStation) setup.depots.push_back({s, {"part"}});
  }
  if (setup.depots.empty()) {
    throw std::invalid_argument("[workshopDeliverySetup] " + workshop.name + " has no material station");
  }
  setup.dwell = {20.0, 15.0};
  return setup;
}

tasks::DeliverySetup withFleet(const track::WorkshopConfig& workshop, tasks::DeliverySetup setup,
                               std::size_t robots) {
  if (robots == 0) throw std::invalid_argument("[withFleet] a fleet needs at least one robot");
  if (setup.robots.size() > robots) setup.robots.resize(robots);
  const track::TrackMap& map = workshop.track;
  double payload = 0.0;
  common::RobotId next_id = 1;
  std::set<common::StationIndex> taken;
  for (const tasks::DeliveryRobot& r : setup.robots) {
    payload = std::max(payload, r.payload_kg);
    next_id = std::max(next_id, r.id + 1);
    taken.insert(r.start);
    taken.insert(r.home);
  }
  for (const track::RobotSpec& r : workshop.fleet) payload = std::max(payload, r.payload_kg);
  if (payload <= 0.0) payload = 40.0;
  if (setup.robots.size() == robots) return setup;
  std::set<common::StationIndex> near_depot;
  for (const tasks::Depot& d : setup.depots) {
    near_depot.insert(d.station);
    for (const track::Adjacent& a : map.neighbours(d.station)) near_depot.insert(a.station);
  }
  // Junctions of two segments first (spread evenly), then the other junctions.
  std::vector<common::StationIndex> free, more;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (map.station(s).kind != track::StationKind::Junction) continue;
    if (near_depot.count(s) != 0 || taken.count(s) != 0) continue;
    (map.neighbours(s).size() == 2 ? free : more).push_back(s);
  }
  const std::size_t needed = robots - setup.robots.size();
  if (free.size() < needed) {
    for (std::size_t i = 0; free.size() < needed && i < more.size(); ++i) free.push_back(more[i]);
    std::sort(free.begin(), free.end());
  }
  if (free.size() < needed) {
    throw std::invalid_argument("[withFleet] " + workshop.name + " has " + std::to_string(free.size()) +
                                " free junctions to park " + std::to_string(needed) + " more robots on");
  }
  for (std::size_t i = 0; i < needed; ++i) {
    const common::StationIndex s = free[i * free.size() / needed];
    tasks::DeliveryRobot r;
    r.id = next_id++;
    r.priority = 1 + static_cast<int>(r.id % 10);
    r.start = r.home = s;
    r.payload_kg = payload;
    r.name = "r" + std::to_string(r.id);
    setup.robots.push_back(r);
  }
  return setup;
}

}  // namespace rail_planner::sim
