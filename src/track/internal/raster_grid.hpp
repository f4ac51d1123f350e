#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "track/internal/grid_builder.hpp"
#include "common/problem_collector.hpp"

namespace rail_planner::track::internal {

/// Where a raster cell is in its file (1-based line and column).
struct TextLocation {
  int line = 0;
  int column = 0;
};
/// Maps (row, column) of the raster, both 0-based, to its place in the file.
using RasterLocator = std::function<TextLocation(std::size_t row, std::size_t column)>;

/**
 * The shared core of parseRaster() and the YAML raster form: checks the rows
 * (see raster_loader.hpp for the characters) and builds the grid track.
 *
 * @param rows the raster rows; empty rows at the end are ignored
 * @param cell_m side of a cell, finite and > 0 (checked by the callers)
 * @param key_path key path for the problems ("" for a raster file)
 * @param locate where each cell is in the file
 * @param problems receives every problem found
 * @return the grid track when the rows had no problem
 */
std::optional<GridTrack> parseRasterRows(std::vector<std::string> rows, double cell_m,
                                         const std::string& key_path,
                                         const RasterLocator& locate,
                                         common::ProblemCollector& problems);

}  // namespace rail_planner::track::internal
