// `rail_planner route`: the classic (untimed) Dijkstra route between two
// stations with its Table 1 windows, as a table and as JSON.
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/map_source.hpp"
#include "rail_planner/routing/classic_dijkstra.hpp"
#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::cli {
namespace {

struct RouteArgs {
  std::string config;
  common::StationId from = 0;
  common::StationId to = 0;
  std::string metric = "time";
  std::string format = "table";
  std::string out;
  double cell_m = 1.0;
};

common::StationIndex requireStation(const track::TrackMap& map, common::StationId id,
                                    const char* option) {
  const auto index = map.findStation(id);
  if (!index) {
    throw std::invalid_argument(std::string(option) + ": no station with id " +
                                std::to_string(id));
  }
  return *index;
}

nlohmann::json windowOut(common::Time t) {
  return t == common::kInfiniteTime ? nlohmann::json(nullptr) : nlohmann::json(t);
}

nlohmann::json toJson(const track::TrackMap& map, const timing::RouteTiming& timing,
                      const RouteArgs& args) {
  nlohmann::json visits = nlohmann::json::array();
  for (const auto& window : timing.stations) {
    visits.push_back({{"station", map.station(window.station).id},
                      {"pass", timing::toString(window.pass)},
                      {"t_in", window.t_in},
                      {"t_out", windowOut(window.t_out)}});
  }
  nlohmann::json segments = nlohmann::json::array();
  for (const auto& occupancy : timing.segments) {
    segments.push_back({{"from", map.station(occupancy.from).id},
                        {"to", map.station(occupancy.to).id},
                        {"t_enter", occupancy.t_enter},
                        {"t_exit", occupancy.t_exit}});
  }
  return {{"config", args.config},        {"from", args.from},
          {"to", args.to},                {"metric", args.metric},
          {"visits", visits},             {"segments", segments},
          {"distance", timing.distance_m}, {"time", timing.travel_time},
          {"turns", timing.turns}};
}

void printTable(const track::TrackMap& map, const timing::RouteTiming& timing) {
  std::cout << std::fixed << std::setprecision(2);
  std::cout << std::setw(8) << "station" << std::setw(10) << "pass" << std::setw(11) << "t_in [s]"
            << std::setw(11) << "t_out [s]" << '\n';
  for (const auto& window : timing.stations) {
    std::cout << std::setw(8) << map.station(window.station).id << std::setw(10)
              << timing::toString(window.pass) << std::setw(11) << window.t_in;
    if (window.t_out == common::kInfiniteTime) {
      std::cout << std::setw(11) << "parked";
    } else {
      std::cout << std::setw(11) << window.t_out;
    }
    std::cout << '\n';
  }
  std::cout << "distance " << timing.distance_m << " m, time " << timing.travel_time << " s, "
            << timing.turns << " turns\n";
  std::cout.unsetf(std::ios::floatfield);
}

void runRoute(const RouteArgs& args) {
  const LoadedMap loaded = loadAnyMap(args.config, args.cell_m);
  const auto& map = loaded.config.track;
  const auto from = requireStation(map, args.from, "--from");
  const auto to = requireStation(map, args.to, "--to");
  const routing::ClassicDijkstra dijkstra(map, loaded.config.kinematics);
  const routing::Route route =
      args.metric == "length" ? dijkstra.shortestByLength(from, to) : dijkstra.fastest(from, to);
  if (!route) {
    std::cerr << "no route from station " << args.from << " to station " << args.to << '\n';
    exitCode() = 1;
    return;
  }
  const auto timing = timing::computeRouteTiming(map, dijkstra.windowModel(), route.stations, 0.0);
  const nlohmann::json json = toJson(map, timing, args);
  if (args.format == "json") {
    std::cout << json.dump(2) << '\n';
  } else {
    std::cout << "classic Dijkstra (" << (args.metric == "length" ? "shortest" : "fastest")
              << ") route " << args.from << " -> " << args.to << ", " << route.stations.size()
              << " stations:\n";
    printTable(map, timing);
  }
  if (!args.out.empty()) {
    std::ofstream out(args.out);
    if (!out) throw std::runtime_error("cannot write " + args.out);
    out << json.dump(2) << '\n';
    if (args.format != "json") std::cout << "wrote " << args.out << '\n';
  }
}

}  // namespace

void registerRouteCommand(CLI::App& app) {
  auto args = std::make_shared<RouteArgs>();
  auto* route = app.add_subcommand("route", "Classic Dijkstra route with its time windows");
  route->add_option("--config", args->config, "map or workshop file")
      ->required()
      ->check(CLI::ExistingFile);
  route->add_option("--from", args->from, "start station id")->required();
  route->add_option("--to", args->to, "target station id")->required();
  route->add_option("--metric", args->metric, "time (with turn costs) or length")
      ->check(CLI::IsMember({"time", "length"}));
  route->add_option("--format", args->format, "table or json on stdout")
      ->check(CLI::IsMember({"table", "json"}));
  route->add_option("--out", args->out, "also write the JSON to this file");
  route->add_option("--cell-m", args->cell_m, "cell size for .map and raster files (m)")
      ->check(CLI::PositiveNumber);
  route->callback([args] { runRoute(*args); });
}

}  // namespace rail_planner::cli
