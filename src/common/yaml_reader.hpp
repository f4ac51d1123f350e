#pragma once

// Library-private (src/, never installed: yaml-cpp stays out of the public
// headers, STYLE.md 4). The one strict YAML reader of every config loader
// (workshop, requests, scenarios): typed fields with key path, line and column
// in every problem, unknown and duplicate keys rejected, integers only where
// integers are meant.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/problem_collector.hpp"

namespace rail_planner::common::yaml {

/// 1-based line of a yaml-cpp mark (0-based); 0 for a null mark ("unknown").
int lineOf(const YAML::Mark& mark);
/// 1-based column of a yaml-cpp mark; 0 for a null mark.
int columnOf(const YAML::Mark& mark);

/// What a node is, for messages: "nothing", "a list", "a mapping" or the
/// quoted scalar (shortened()).
std::string describe(const YAML::Node& node);

/// Text fit for a message: control bytes as '?', at most 40 characters and "...".
std::string shortened(std::string text);

/// "path[index]".
std::string indexed(const std::string& path, std::size_t index);

/// One key of a mapping, with where it and its value are.
struct Entry {
  std::string key;
  YAML::Node value;
  YAML::Mark key_mark;
  /// Where to point at the value: a null value's own mark is the next token's.
  YAML::Mark valueMark() const;
};

/// The checked keys of one mapping (Reader::fields()).
class Fields {
 public:
  /// @param path the mapping's key path ("" for the document)
  /// @param mark where the mapping is
  Fields(std::string path, YAML::Mark mark) : path_(std::move(path)), mark_(mark) {}

  /// @return the entry of `key`, nullptr when the mapping has none
  const Entry* find(const std::string& key) const;
  /// @return whether the mapping has `key`
  bool has(const std::string& key) const { return find(key) != nullptr; }
  /// @return the key path of `key` in this mapping ("path.key")
  std::string pathOf(const std::string& key) const;
  /// @return where `key`'s value is, or the mapping's mark when it is absent
  YAML::Mark markOf(const std::string& key) const;
  const std::string& path() const { return path_; }
  const YAML::Mark& mark() const { return mark_; }
  /// Adds a checked entry (Reader::fields()).
  void add(Entry entry) { entries_.push_back(std::move(entry)); }

 private:
  std::string path_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;
};

/**
 * Reads typed values out of a YAML tree into a ProblemCollector: every
 * problem is recorded (key path, line, column) and reading goes on, so one
 * run shows them all. Quoted scalars are strings, never numbers.
 */
class Reader {
 public:
  /// @param problems receives every problem (it throws past its maximum)
  explicit Reader(ProblemCollector& problems) : problems_(problems) {}

  /// Records a problem at `mark`.
  void report(const std::string& path, const YAML::Mark& mark, std::string message);

  /**
   * The keys of a mapping, checked: reports a non-mapping, non-string keys,
   * duplicate keys, unknown keys (naming the expected ones) and missing
   * required keys; unknown and duplicate keys are left out of the result.
   *
   * @param node the mapping
   * @param fallback where to point when `node` has no mark of its own (null)
   * @param path its key path
   * @param required the keys it must have
   * @param optional the keys it may have
   * @return the fields; nullopt (reported) when `node` is no mapping
   */
  std::optional<Fields> fields(const YAML::Node& node, const YAML::Mark& fallback,
                               const std::string& path,
                               std::initializer_list<const char*> required,
                               std::initializer_list<const char*> optional);

  /// A finite number at `key`; nullopt when absent, or bad (reported).
  std::optional<double> number(const Fields& fields, const char* key);

  /// A whole number at `key` ("4.5" and "4" quoted are not); nullopt when
  /// absent, or bad (reported as "expected <what>, got ...").
  template <typename Int>
  std::optional<Int> integer(const Fields& fields, const char* key,
                             const char* what = "an integer") {
    const Entry* entry = fields.find(key);
    if (entry == nullptr) return std::nullopt;
    return scalar<Int>(*entry, fields.pathOf(key), what);
  }

  /// A string (any plain or quoted scalar) at `key`; nullopt when absent or bad.
  std::optional<std::string> string(const Fields& fields, const char* key);

  /// A non-empty string at `key` (names, material ids); nullopt when absent or bad.
  std::optional<std::string> nonEmptyString(const Fields& fields, const char* key);

  /// A non-empty string item of a list, at `path`; nullopt (reported) when bad.
  std::optional<std::string> stringItem(const YAML::Node& item, const std::string& path);

  /// The items of a list at `key`; nullopt when absent, or not a list (reported).
  std::optional<std::vector<YAML::Node>> list(const Fields& fields, const char* key);

  /// @return how many problems the collector holds (compare before and after a part)
  std::size_t problemCount() const { return problems_.size(); }

 private:
  template <typename T>
  std::optional<T> scalar(const Entry& entry, const std::string& path, const char* what) {
    const YAML::Node& node = entry.value;
    T value{};
    if (!node.IsScalar() || node.Tag() == "!" || !YAML::convert<T>::decode(node, value)) {
      report(path, entry.valueMark(), std::string("expected ") + what + ", got " + describe(node));
      return std::nullopt;
    }
    return value;
  }

  ProblemCollector& problems_;
};

/**
 * Parses a config file's text as exactly one YAML document.
 *
 * yaml-cpp 0.7.0's Load/LoadAll never return on a stray ',' outside a flow
 * collection (jbeder/yaml-cpp#1040, fixed upstream in #1319): the parser
 * then yields a null document without consuming the token, again and again.
 * The documents are therefore counted by driving the parser (at most three)
 * before the text is loaded.
 *
 * @param yaml_text the file's text
 * @param problems receives a syntax error, a stuck parser or a second document
 * @return the document (a null node for an empty text); nullopt when a
 *         problem was recorded
 */
std::optional<YAML::Node> parseDocument(const std::string& yaml_text, ProblemCollector& problems);

}  // namespace rail_planner::common::yaml
