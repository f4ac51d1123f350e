#include "rail_planner/track/raster_loader.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/problem_collector.hpp"
#include "common/text_file.hpp"
#include "track/internal/raster_grid.hpp"

namespace rail_planner::track {

namespace {

void requireCellSize(double cell_m, const char* where) {
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    std::ostringstream message;
    message << "[" << where << "] cell_m must be finite and > 0, got " << cell_m;
    throw std::invalid_argument(message.str());
  }
}

}  // namespace

TrackMap parseRaster(const std::string& text, double cell_m, const std::string& file_name) {
  requireCellSize(cell_m, "parseRaster");
  common::ProblemCollector problems(file_name);
  // In a raster file, row r is line r + 1 and column c is column c + 1.
  const internal::RasterLocator locate = [](std::size_t row, std::size_t column) {
    return internal::TextLocation{static_cast<int>(row + 1), static_cast<int>(column + 1)};
  };
  std::optional<internal::GridTrack> grid =
      internal::parseRasterRows(common::splitLines(text), cell_m, "", locate, problems);
  problems.throwIfAny();
  return std::move(grid->track);
}

TrackMap loadRasterFile(const std::string& path, double cell_m) {
  requireCellSize(cell_m, "loadRasterFile");
  return parseRaster(common::readTextFile(path), cell_m, path);
}

}  // namespace rail_planner::track
