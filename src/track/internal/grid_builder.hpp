#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/station.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::track::internal {

/// A grid's track and the two-way mapping between its cells and stations.
struct GridTrack {
  TrackMap track;
  std::vector<common::StationIndex> station_of_cell;  ///< y * width + x -> station or kNoStation
  std::vector<GridCell> cell_of_station;
};

/**
 * Turns a grid into a track: a station on every passable cell (nullopt =
 * blocked), id = y * width + x + 1, position (x * cell_m, y * cell_m), and a
 * segment of length cell_m between passable 4-neighbours. Material stations
 * and workstations are named M1, M2, ... and W1, W2, ... in row-major order.
 *
 * @param width, height the grid size; cells.size() == width * height
 * @param cells row-major cell kinds
 * @param cell_m side of a cell, finite and > 0 (checked by the callers)
 */
GridTrack buildGridTrack(std::size_t width, std::size_t height,
                         const std::vector<std::optional<StationKind>>& cells, double cell_m);

}  // namespace rail_planner::track::internal
