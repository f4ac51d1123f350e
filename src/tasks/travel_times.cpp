#include "rail_planner/tasks/travel_times.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/routing/goal_distance_table.hpp"

namespace rail_planner::tasks {

TravelTimes::TravelTimes(const track::TrackMap& map, const track::Kinematics& kinematics,
                         std::vector<common::StationIndex> depots, TravelTimeModel model)
    : model_(model), depots_(std::move(depots)), stations_(map.stationCount()) {
  for (const common::StationIndex d : depots_) {
    if (d >= stations_) {
      throw std::out_of_range("[TravelTimes] depot index " + std::to_string(d) + " is not a station");
    }
  }
  if (model_ == TravelTimeModel::LowerBound) {
    routing::GoalDistanceBuilder builder(map, kinematics);
    for (const common::StationIndex d : depots_) times_.push_back(builder.build(d).values());
  } else {
    fastest_ = std::make_shared<routing::ClassicDijkstra>(map, kinematics);
    times_.assign(depots_.size(),
                  std::vector<common::Duration>(stations_, std::numeric_limits<double>::quiet_NaN()));
  }
}

common::Duration TravelTimes::time(std::size_t depot, common::StationIndex station) const {
  if (depot >= depots_.size() || station >= stations_) {
    throw std::out_of_range("[TravelTimes::time] depot slot " + std::to_string(depot) +
                            " or station " + std::to_string(station) + " out of range");
  }
  common::Duration& t = times_[depot][station];
  if (std::isnan(t)) {
    const routing::Route route = fastest_->fastest(depots_[depot], station);
    t = route.found ? route.travel_time_s : common::kInfiniteTime;
  }
  return t;
}

}  // namespace rail_planner::tasks
