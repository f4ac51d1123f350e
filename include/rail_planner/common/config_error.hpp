#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rail_planner::common {

/// One problem found in a configuration file.
struct ConfigProblem {
  std::string key_path;  ///< e.g. "track.segments[3].length_m"; empty for the whole file
  int line = 0;          ///< 1-based line, 0 when unknown
  int column = 0;        ///< 1-based column, 0 when unknown
  std::string message;   ///< what is wrong, e.g. "duplicate station id 12"
};

/**
 * Thrown by the loaders, and only by them, when a file cannot be used.
 *
 * A loader collects every problem of a file before throwing, so one run
 * shows them all. what() reads, one problem a line:
 *   "config/demo.yaml:12:5: track.stations[3].id: duplicate station id 12"
 */
class ConfigError : public std::runtime_error {
 public:
  /// @param file the file the problems were found in
  /// @param problems at least one problem
  ConfigError(std::string file, std::vector<ConfigProblem> problems);

  /// Convenience for a single problem.
  ConfigError(std::string file, std::string key_path, int line, int column, std::string message);

  const std::string& file() const { return file_; }
  const std::vector<ConfigProblem>& problems() const { return problems_; }

  /// Formats one problem as "file:line:column: key: message".
  static std::string format(const std::string& file, const ConfigProblem& problem);

 private:
  std::string file_;
  std::vector<ConfigProblem> problems_;
};

}  // namespace rail_planner::common
