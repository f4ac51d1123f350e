// `rail_planner map info` and `rail_planner render`.
#include <array>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/map_source.hpp"
#include "rail_planner/io/track_svg.hpp"

namespace rail_planner::cli {
namespace {

struct MapInfoArgs {
  std::string file;
  double cell_m = 1.0;
};

struct RenderArgs {
  std::string config;
  std::string out = "map.svg";
  double cell_m = 1.0;
  bool label_all = false;
};

void printKinematics(const track::Kinematics& k) {
  std::cout << "kinematics: v_s " << k.straight_speed_mps << " m/s, v_g " << k.turn_speed_mps
            << " m/s, L_n " << k.station_zone_m << " m, L_a " << k.robot_length_m
            << " m, max_robots_per_segment " << k.max_robots_per_segment << ", turn_angle_deg "
            << k.turn_angle_deg << '\n';
}

void runMapInfo(const MapInfoArgs& args) {
  const LoadedMap loaded = loadAnyMap(args.file, args.cell_m);
  const auto& track = loaded.config.track;
  std::cout << track.stationCount() << " stations, " << track.segmentCount() << " segments\n";
  std::array<std::size_t, 3> kinds{0, 0, 0};
  for (const auto& station : track.stations()) ++kinds[static_cast<std::size_t>(station.kind)];
  std::cout << "format: " << toString(loaded.format) << " (" << args.file << ")\n";
  std::cout << "stations: " << kinds[0] << " material stations, " << kinds[1]
            << " workstations, " << kinds[2] << " junctions\n";
  if (loaded.format != MapFormat::WorkshopYaml) std::cout << "(default kinematics) ";
  printKinematics(loaded.config.kinematics);
  if (!loaded.config.fleet.empty()) std::cout << "fleet: " << loaded.config.fleet.size() << " robots\n";
  const auto issues = track.check(loaded.config.kinematics);
  bool has_error = false;
  for (const auto& issue : issues) {
    const bool error = issue.severity == track::TrackIssue::Severity::Error;
    has_error = has_error || error;
    std::cout << (error ? "error: " : "warning: ") << issue.message << '\n';
  }
  if (issues.empty()) std::cout << "no warnings\n";
  if (has_error) exitCode() = 1;
}

void runRender(const RenderArgs& args) {
  const LoadedMap loaded = loadAnyMap(args.config, args.cell_m);
  io::TrackSvgOptions options;
  options.label_all_stations = args.label_all;
  options.title = loaded.config.name + ": " + std::to_string(loaded.config.track.stationCount()) +
                  " stations, " + std::to_string(loaded.config.track.segmentCount()) + " segments";
  std::ofstream out(args.out);
  if (!out) throw std::runtime_error("cannot write " + args.out);
  out << io::renderTrackSvg(loaded.config.track, options);
  std::cout << "wrote " << args.out << '\n';
}

}  // namespace

void registerMapCommands(CLI::App& app) {
  auto* map = app.add_subcommand("map", "Inspect a track map");
  map->require_subcommand(1);
  auto info_args = std::make_shared<MapInfoArgs>();
  auto* info = map->add_subcommand("info", "Counts, station kinds, kinematics and warnings");
  info->add_option("file", info_args->file, "workshop .yaml, Moving AI .map or raster grid")
      ->required()
      ->check(CLI::ExistingFile);
  info->add_option("--cell-m", info_args->cell_m, "cell size for .map and raster files (m)")
      ->check(CLI::PositiveNumber);
  info->callback([info_args] { runMapInfo(*info_args); });

  auto render_args = std::make_shared<RenderArgs>();
  auto* render = app.add_subcommand("render", "Draw the track as SVG");
  render->add_option("--config", render_args->config, "map or workshop file")
      ->required()
      ->check(CLI::ExistingFile);
  render->add_option("--out", render_args->out, "output SVG file");
  render->add_option("--cell-m", render_args->cell_m, "cell size for .map and raster files (m)")
      ->check(CLI::PositiveNumber);
  render->add_flag("--label-all", render_args->label_all, "label every station with its number");
  render->callback([render_args] { runRender(*render_args); });
}

}  // namespace rail_planner::cli
