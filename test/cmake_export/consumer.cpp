// Links rail_planner::core from an install tree and uses it: builds a small
// track and checks a route length, so a broken export fails loudly.
#include <cstdlib>
#include <iostream>

#include "rail_planner/track/track_map.hpp"

int main() {
  using namespace rail_planner::track;
  TrackMap map;
  map.addStation({1, StationKind::MaterialStation, {0.0, 0.0}, "M1"});
  map.addStation({2, StationKind::Workstation, {3.0, 4.0}, "W2"});
  map.addSegment(0, 1);
  const double length = map.routeLength({0, 1});
  std::cout << "consumer: " << map.stationCount() << " stations, route length " << length << " m\n";
  return length == 5.0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
