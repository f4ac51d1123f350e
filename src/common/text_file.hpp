#pragma once

#include <string>
#include <vector>

// Library-private (src/, never installed): the config loaders' file access.
namespace rail_planner::common {

/**
 * Reads a whole file as bytes.
 * @param path the file
 * @return its contents
 * @throw ConfigError naming the file when it cannot be opened or read
 */
std::string readTextFile(const std::string& path);

/// Splits text into lines at '\n', dropping one trailing '\r' per line. A final
/// newline does not start another line.
std::vector<std::string> splitLines(const std::string& text);

}  // namespace rail_planner::common
