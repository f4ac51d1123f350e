#pragma once

#include <string>

#include "rail_planner/track/track_map.hpp"

namespace rail_planner::track {

/**
 * The paper's raster form (its Figure 8): an ASCII grid, one text line a row.
 *
 *   `.`       track cell: a junction station
 *   `M`       track cell: a material station (named M1, M2, ... in row-major order)
 *   `W`       track cell: a workstation (named W1, W2, ... in row-major order)
 *   `@`, `#`  blocked cell
 *
 * The cell in row r, column c (both 0-based) is numbered r * width + c + 1,
 * the paper's 1-based row-major cell number; a track cell becomes the station
 * with that id, at position (c * cell_m, r * cell_m). Every pair of track cells
 * that are 4-neighbours is joined by a segment of length cell_m. All rows must
 * have the same width; empty lines at the end are ignored, a trailing '\r' is
 * dropped.
 *
 * @param text the grid
 * @param cell_m the side of a cell in metres, finite and > 0
 * @param file_name the name ConfigError messages give as the file
 * @return the track; it has no kinematics check (use TrackMap::check)
 * @throw common::ConfigError listing every bad character (with line and
 *        column), ragged rows and an empty grid
 * @throw std::invalid_argument when cell_m is not finite and > 0
 */
TrackMap parseRaster(const std::string& text, double cell_m, const std::string& file_name);

/**
 * parseRaster() on the contents of a file.
 *
 * @param path the raster text file
 * @param cell_m the side of a cell in metres, finite and > 0
 * @return the track
 * @throw common::ConfigError when the file cannot be read or has any problem
 * @throw std::invalid_argument when cell_m is not finite and > 0
 */
TrackMap loadRasterFile(const std::string& path, double cell_m);

}  // namespace rail_planner::track
