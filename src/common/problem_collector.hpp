#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "rail_planner/common/config_error.hpp"

namespace rail_planner::common {

/**
 * Library-private (src/, never installed): shared by every config loader.
 *
 * Gathers the problems of one file so that a loader can report them all at
 * once. A garbage file can yield a problem per byte (or, through YAML aliases,
 * far more), so collection stops at kMaxProblems: the error then says so.
 */
class ProblemCollector {
 public:
  static constexpr std::size_t kMaxProblems = 100;

  explicit ProblemCollector(std::string file) : file_(std::move(file)) {}

  /// Records a problem. @throw ConfigError once kMaxProblems are recorded
  void add(std::string key_path, int line, int column, std::string message) {
    problems_.push_back({std::move(key_path), line, column, std::move(message)});
    if (problems_.size() >= kMaxProblems) {
      problems_.push_back({"", 0, 0,
                           "too many problems, stopped after " + std::to_string(kMaxProblems)});
      throw ConfigError(file_, problems_);
    }
  }

  bool empty() const { return problems_.empty(); }
  std::size_t size() const { return problems_.size(); }
  const std::string& file() const { return file_; }

  /// @throw ConfigError when any problem was recorded
  void throwIfAny() const {
    if (!problems_.empty()) throw ConfigError(file_, problems_);
  }

 private:
  std::string file_;
  std::vector<ConfigProblem> problems_;
};

}  // namespace rail_planner::common
