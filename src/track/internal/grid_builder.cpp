#include "track/internal/grid_builder.hpp"

#include <stdexcept>
#include <string>

namespace rail_planner::track::internal {

using common::StationIndex;

GridTrack buildGridTrack(std::size_t width, std::size_t height,
                         const std::vector<std::optional<StationKind>>& cells, double cell_m) {
  if (cells.size() != width * height) {
    throw std::invalid_argument("[buildGridTrack] " + std::to_string(cells.size()) +
                                " cells for a " + std::to_string(width) + " x " +
                                std::to_string(height) + " grid");
  }
  GridTrack grid;
  grid.station_of_cell.assign(cells.size(), common::kNoStation);
  int material_count = 0;
  int workstation_count = 0;
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      const std::size_t cell = y * width + x;
      if (!cells[cell]) continue;
      Station station;
      station.id = static_cast<common::StationId>(cell) + 1;
      station.kind = *cells[cell];
      station.position_m = {static_cast<double>(x) * cell_m, static_cast<double>(y) * cell_m};
      if (station.kind == StationKind::MaterialStation) {
        station.name = "M" + std::to_string(++material_count);
      } else if (station.kind == StationKind::Workstation) {
        station.name = "W" + std::to_string(++workstation_count);
      }
      grid.station_of_cell[cell] = grid.track.addStation(station);
      grid.cell_of_station.push_back({static_cast<int>(x), static_cast<int>(y)});
    }
  }
  // Row-major, right neighbour before lower neighbour: segment order is stable.
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      const StationIndex here = grid.station_of_cell[y * width + x];
      if (here == common::kNoStation) continue;
      if (x + 1 < width) {
        const StationIndex right = grid.station_of_cell[y * width + x + 1];
        if (right != common::kNoStation) grid.track.addSegment(here, right, cell_m);
      }
      if (y + 1 < height) {
        const StationIndex below = grid.station_of_cell[(y + 1) * width + x];
        if (below != common::kNoStation) grid.track.addSegment(here, below, cell_m);
      }
    }
  }
  return grid;
}

}  // namespace rail_planner::track::internal
