#include "rail_planner/uwb/tdoa_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>

#include "rail_planner/common/config_error.hpp"

namespace rail_planner::uwb {
namespace {

using common::ConfigError;

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t\r\n");
  return text.substr(begin, end - begin + 1);
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string::size_type start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

/// A CSV file's header and rows, with line numbers for messages.
struct CsvTable {
  std::map<std::string, std::size_t> columns;
  std::vector<std::pair<int, std::vector<std::string>>> rows;

  std::optional<std::size_t> column(std::initializer_list<const char*> names) const {
    for (const char* name : names) {
      const auto it = columns.find(name);
      if (it != columns.end()) return it->second;
    }
    return std::nullopt;
  }
};

CsvTable readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", 0, 0, "cannot open the file");
  CsvTable table;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> fields = splitCsv(line);
    if (!have_header) {
      for (std::size_t i = 0; i < fields.size(); ++i) table.columns.emplace(fields[i], i);
      have_header = true;
      continue;
    }
    table.rows.emplace_back(line_number, std::move(fields));
  }
  if (!have_header) throw ConfigError(path, "", 0, 0, "empty file: no header");
  return table;
}

double parseNumber(const std::string& path, int line, const std::string& column, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    throw ConfigError(path, column, line, 0, "'" + text + "' is not a number");
  }
  return value;
}

int parseId(const std::string& path, int line, const std::string& column, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    throw ConfigError(path, column, line, 0, "'" + text + "' is not an integer anchor id");
  }
  return static_cast<int>(value);
}

const std::string& field(const std::string& path, int line, const std::vector<std::string>& fields,
                         std::size_t index, const std::string& column) {
  if (index >= fields.size()) throw ConfigError(path, column, line, 0, "row has too few columns");
  return fields[index];
}

}  // namespace

std::optional<int> AnchorTable::indexOf(int id) const {
  const auto it = std::find(ids.begin(), ids.end(), id);
  if (it == ids.end()) return std::nullopt;
  return static_cast<int>(it - ids.begin());
}

AnchorTable loadAnchorsCsv(const std::string& path) {
  const CsvTable table = readCsv(path);
  const auto id_col = table.column({"id"});
  const auto x_col = table.column({"x"});
  const auto y_col = table.column({"y"});
  const auto z_col = table.column({"z"});
  if (!id_col || !x_col || !y_col) {
    throw ConfigError(path, "", 1, 0, "header must name id, x, y (and z for 3-D anchors)");
  }
  if (table.rows.empty()) throw ConfigError(path, "", 0, 0, "no anchors");
  AnchorTable anchors;
  const int dims = z_col ? 3 : 2;
  anchors.positions_m.resize(dims, static_cast<Eigen::Index>(table.rows.size()));
  std::set<int> seen;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& [line, fields] = table.rows[i];
    const int id = parseId(path, line, "id", field(path, line, fields, *id_col, "id"));
    if (!seen.insert(id).second) throw ConfigError(path, "id", line, 0, "duplicate anchor id " + std::to_string(id));
    anchors.ids.push_back(id);
    const auto col = static_cast<Eigen::Index>(i);
    anchors.positions_m(0, col) = parseNumber(path, line, "x", field(path, line, fields, *x_col, "x"));
    anchors.positions_m(1, col) = parseNumber(path, line, "y", field(path, line, fields, *y_col, "y"));
    if (z_col) anchors.positions_m(2, col) = parseNumber(path, line, "z", field(path, line, fields, *z_col, "z"));
  }
  return anchors;
}

std::vector<TdoaRecord> loadTdoaCsv(const std::string& path) {
  const CsvTable table = readCsv(path);
  const auto t_col = table.column({"t", "t_tdoa"});
  const auto a_col = table.column({"idA"});
  const auto b_col = table.column({"idB"});
  const auto value_col = table.column({"range_diff", "tdoa_meas"});
  if (!t_col || !a_col || !b_col || !value_col) {
    throw ConfigError(path, "", 1, 0,
                      "header must name t,idA,idB,range_diff (or t_tdoa,idA,idB,tdoa_meas)");
  }
  const auto gx = table.column({"tag_gt_x", "gt_x"});
  const auto gy = table.column({"tag_gt_y", "gt_y"});
  const auto gz = table.column({"tag_gt_z", "gt_z"});
  const bool truth = gx && gy && gz;
  std::vector<TdoaRecord> records;
  records.reserve(table.rows.size());
  for (const auto& [line, fields] : table.rows) {
    TdoaRecord record;
    record.t_s = parseNumber(path, line, "t", field(path, line, fields, *t_col, "t"));
    record.id_a = parseId(path, line, "idA", field(path, line, fields, *a_col, "idA"));
    record.id_b = parseId(path, line, "idB", field(path, line, fields, *b_col, "idB"));
    record.range_diff_m = parseNumber(path, line, "range_diff", field(path, line, fields, *value_col, "range_diff"));
    if (truth) {
      record.truth_m = Eigen::Vector3d(parseNumber(path, line, "gt_x", field(path, line, fields, *gx, "gt_x")),
                                       parseNumber(path, line, "gt_y", field(path, line, fields, *gy, "gt_y")),
                                       parseNumber(path, line, "gt_z", field(path, line, fields, *gz, "gt_z")));
    }
    records.push_back(record);
  }
  std::stable_sort(records.begin(), records.end(),
                   [](const TdoaRecord& a, const TdoaRecord& b) { return a.t_s < b.t_s; });
  return records;
}

}  // namespace rail_planner::uwb
