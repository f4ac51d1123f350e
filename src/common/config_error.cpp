#include "rail_planner/common/config_error.hpp"

#include <sstream>
#include <utility>

namespace rail_planner::common {
namespace {

std::string formatAll(const std::string& file, const std::vector<ConfigProblem>& problems) {
  std::ostringstream out;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i > 0) out << '\n';
    out << ConfigError::format(file, problems[i]);
  }
  if (problems.empty()) out << file << ": invalid configuration";
  return out.str();
}

}  // namespace

ConfigError::ConfigError(std::string file, std::vector<ConfigProblem> problems)
    : std::runtime_error(formatAll(file, problems)),
      file_(std::move(file)),
      problems_(std::move(problems)) {}

ConfigError::ConfigError(std::string file, std::string key_path, int line, int column,
                         std::string message)
    : ConfigError(std::move(file),
                  std::vector<ConfigProblem>{{std::move(key_path), line, column, std::move(message)}}) {}

std::string ConfigError::format(const std::string& file, const ConfigProblem& problem) {
  std::ostringstream out;
  out << file;
  if (problem.line > 0) {
    out << ':' << problem.line;
    if (problem.column > 0) out << ':' << problem.column;
  }
  out << ": ";
  if (!problem.key_path.empty()) out << problem.key_path << ": ";
  out << problem.message;
  return out.str();
}

}  // namespace rail_planner::common
