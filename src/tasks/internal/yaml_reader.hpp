#pragma once

// The strict YAML reading the tasks loader needs, in one place: when the
// track loader's reader becomes a shared one, this file is what goes.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "track/internal/problem_collector.hpp"

namespace rail_planner::tasks::internal {

/// 1-based line / column of a yaml-cpp mark; 0 when unknown.
int lineOf(const YAML::Mark& mark);
int columnOf(const YAML::Mark& mark);

/// One key of a mapping, with where it and its value are.
struct Entry {
  std::string key;
  YAML::Node value;
  YAML::Mark key_mark;
  /// Where to point at the value (a null value has no mark of its own).
  YAML::Mark valueMark() const;
};

/// The checked keys of one mapping.
class Fields {
 public:
  Fields(std::string path, YAML::Mark mark) : path_(std::move(path)), mark_(mark) {}
  const Entry* find(const std::string& key) const;
  bool has(const std::string& key) const { return find(key) != nullptr; }
  /// "path.key" (or "key" at the top).
  std::string pathOf(const std::string& key) const;
  /// Where to point at key's value, or at the mapping when the key is absent.
  YAML::Mark markOf(const std::string& key) const;
  const YAML::Mark& mark() const { return mark_; }
  void add(Entry entry) { entries_.push_back(std::move(entry)); }

 private:
  std::string path_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;
};

/// Reads typed values, reporting every problem to a collector.
class Reader {
 public:
  explicit Reader(track::internal::ProblemCollector& problems) : problems_(problems) {}

  void report(const std::string& path, const YAML::Mark& mark, std::string message);
  std::size_t problemCount() const { return problems_.size(); }

  /// A mapping's keys: reports a non-mapping, unknown, duplicate and missing
  /// keys. nullopt when `node` is no mapping.
  std::optional<Fields> fields(const YAML::Node& node, const YAML::Mark& fallback,
                               const std::string& path, std::initializer_list<const char*> required,
                               std::initializer_list<const char*> optional);
  /// A finite number (absent key: nullopt, nothing reported).
  std::optional<double> number(const Fields& fields, const char* key);
  /// An integer (quoted scalars are strings, never numbers).
  std::optional<long long> integer(const Fields& fields, const char* key);
  /// A non-empty string.
  std::optional<std::string> string(const Fields& fields, const char* key);
  /// The items of a list.
  std::optional<std::vector<YAML::Node>> list(const Fields& fields, const char* key);
  /// A string item of a list.
  std::optional<std::string> stringItem(const YAML::Node& item, const std::string& path);

 private:
  track::internal::ProblemCollector& problems_;
};

/// "path[index]".
std::string indexed(const std::string& path, std::size_t index);

/// Text with control characters replaced and cut at 40 characters, for messages.
std::string printable(std::string text);

/// A scalar or a node's type in words, shortened and printable, for messages.
std::string describe(const YAML::Node& node);

/**
 * The one document of a YAML text; a null node for an empty text. Syntax
 * errors are reported (with the line) and give nullopt.
 */
std::optional<YAML::Node> loadDocument(const std::string& yaml_text, Reader& reader);

}  // namespace rail_planner::tasks::internal
