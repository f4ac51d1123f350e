#include "track/internal/raster_grid.hpp"

#include <cstdio>

namespace rail_planner::track::internal {
namespace {

std::optional<StationKind> kindOf(char c, bool& valid) {
  valid = true;
  switch (c) {
    case '.': return StationKind::Junction;
    case 'M': return StationKind::MaterialStation;
    case 'W': return StationKind::Workstation;
    case '@':
    case '#': return std::nullopt;
    default: valid = false; return std::nullopt;
  }
}

std::string describe(char c) {
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x21 && byte < 0x7f) return std::string("'") + c + "'";
  char hex[16];
  std::snprintf(hex, sizeof hex, "byte 0x%02x", byte);
  return hex;
}

}  // namespace

std::optional<GridTrack> parseRasterRows(std::vector<std::string> rows, double cell_m,
                                         const std::string& key_path,
                                         const RasterLocator& locate,
                                         common::ProblemCollector& problems) {
  while (!rows.empty() && rows.back().empty()) rows.pop_back();
  if (rows.empty()) {
    const TextLocation at = locate(0, 0);
    problems.add(key_path, at.line, at.column, "the raster has no rows");
    return std::nullopt;
  }
  const std::size_t before = problems.size();
  const std::size_t width = rows.front().size();
  bool ragged = false;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() == width) continue;
    ragged = true;
    const TextLocation at = locate(r, 0);
    problems.add(key_path, at.line, at.column,
                 "raster row " + std::to_string(r + 1) + " has " +
                     std::to_string(rows[r].size()) + " cells, row 1 has " +
                     std::to_string(width) + ": all rows must have the same width");
  }
  // Allocate only for a rectangular grid: its size is then bounded by the text.
  std::vector<std::optional<StationKind>> cells(ragged ? 0 : width * rows.size());
  bool any_track = false;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string& row = rows[r];
    for (std::size_t c = 0; c < row.size(); ++c) {
      bool valid = false;
      const std::optional<StationKind> kind = kindOf(row[c], valid);
      if (!valid) {
        const TextLocation at = locate(r, c);
        problems.add(key_path, at.line, at.column,
                     "unknown raster character " + describe(row[c]) +
                         " (expected '.' track, 'M' material station, 'W' workstation, "
                         "'@' or '#' blocked)");
        continue;
      }
      if (!ragged) cells[r * width + c] = kind;
      any_track = any_track || kind.has_value();
    }
  }
  if (problems.size() != before) return std::nullopt;
  if (!any_track) {
    const TextLocation at = locate(0, 0);
    problems.add(key_path, at.line, at.column, "the raster has no track cell");
    return std::nullopt;
  }
  return buildGridTrack(width, rows.size(), cells, cell_m);
}

}  // namespace rail_planner::track::internal
