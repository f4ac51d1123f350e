#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"

namespace rail_planner::sim {

/**
 * One line of a simulation trace: a JSON object `{"t": <time>, "type": <type>, ...}`
 * with its fields in the order added. Numbers are written with a fixed
 * number of decimals (times and lengths to the millisecond / millimetre), so
 * the same run gives the same bytes; a non-finite number is written as null.
 */
class TraceLine {
 public:
  /// @param t simulated time, s
  /// @param type what happened ("notification", "leg", "delivered", ...)
  TraceLine(common::Time t, const std::string& type);
  TraceLine& add(const std::string& key, std::int64_t value);
  TraceLine& add(const std::string& key, double value);
  TraceLine& add(const std::string& key, const std::string& value);
  TraceLine& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
  TraceLine& add(const std::string& key, const std::vector<std::int64_t>& values);
  /// @return the line, without a newline
  const std::string& str() const;

 private:
  std::string text_;
  mutable std::string closed_;
};

/// @return `text` as a JSON string literal (quotes, backslashes and control characters escaped)
std::string jsonString(const std::string& text);

/// Writes trace lines (JSON lines: one object per line) to a stream, or counts them only.
class TraceWriter {
 public:
  /// @param out where the lines go; nullptr: nowhere (they are only counted)
  explicit TraceWriter(std::ostream* out = nullptr) : out_(out) {}
  void write(const TraceLine& line);
  std::size_t lines() const { return lines_; }

 private:
  std::ostream* out_;
  std::size_t lines_ = 0;
};

}  // namespace rail_planner::sim
