// An outside program that links rail_planner::core from an install tree: it
// loads a workshop file (exercising the core's private yaml-cpp dependency),
// times a route through the Table 1 model, and fails loudly on a broken export.
#include <cstdlib>
#include <iostream>

#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/track/workshop_loader.hpp"

int main(int argc, char** argv) {
  using namespace rail_planner;
  if (argc != 2) {
    std::cerr << "usage: consumer WORKSHOP.yaml\n";
    return EXIT_FAILURE;
  }
  const track::WorkshopConfig config = track::loadWorkshopConfig(argv[1]);
  const auto& map = config.track;
  if (map.stationCount() < 2 || map.neighbours(0).empty()) return EXIT_FAILURE;
  const std::vector<common::StationIndex> route{0, map.neighbours(0).front().station};
  const timing::WindowModel model(config.kinematics);
  const auto timing = timing::computeRouteTiming(map, model, route, 0.0);
  std::cout << "consumer: " << config.name << " has " << map.stationCount()
            << " stations; one segment takes " << timing.travel_time << " s\n";
  const double expected = map.routeLength(route) / config.kinematics.straight_speed_mps;
  return std::abs(timing.travel_time - expected) < 1e-9 ? EXIT_SUCCESS : EXIT_FAILURE;
}
