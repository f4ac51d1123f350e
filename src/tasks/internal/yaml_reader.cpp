#include "tasks/internal/yaml_reader.hpp"

#include <cmath>

namespace rail_planner::tasks::internal {

int lineOf(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }
int columnOf(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.column + 1; }

YAML::Mark Entry::valueMark() const {
  return value.IsNull() || value.Mark().is_null() ? key_mark : value.Mark();
}

const Entry* Fields::find(const std::string& key) const {
  for (const Entry& entry : entries_) {
    if (entry.key == key) return &entry;
  }
  return nullptr;
}

std::string Fields::pathOf(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

YAML::Mark Fields::markOf(const std::string& key) const {
  const Entry* entry = find(key);
  return entry != nullptr ? entry->valueMark() : mark_;
}

std::string printable(std::string text) {
  for (char& c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) c = '?';
  }
  if (text.size() > 40) text = text.substr(0, 40) + "...";
  return text;
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "\"" + printable(node.Scalar()) + "\"";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string indexed(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

void Reader::report(const std::string& path, const YAML::Mark& mark, std::string message) {
  problems_.add(path, lineOf(mark), columnOf(mark), std::move(message));
}

std::optional<Fields> Reader::fields(const YAML::Node& node, const YAML::Mark& fallback,
                                     const std::string& path,
                                     std::initializer_list<const char*> required,
                                     std::initializer_list<const char*> optional) {
  const YAML::Mark mark = node.Mark().is_null() || node.IsNull() ? fallback : node.Mark();
  if (!node.IsMap()) {
    report(path, mark, "expected a mapping, got " + describe(node));
    return std::nullopt;
  }
  Fields out(path, mark);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;  // copies: the pair is a temporary proxy
    const YAML::Node value = it->second;
    if (!key.IsScalar()) {
      report(path, key.Mark(), "a key must be a plain string, got " + describe(key));
      continue;
    }
    Entry entry{key.Scalar(), value, key.Mark()};
    if (const Entry* first = out.find(entry.key)) {
      report(out.pathOf(entry.key), entry.key_mark,
             "duplicate key (first on line " + std::to_string(lineOf(first->key_mark)) + ")");
      continue;
    }
    bool known = false;
    for (const char* k : required) known = known || entry.key == k;
    for (const char* k : optional) known = known || entry.key == k;
    if (!known) {
      std::string expected;
      for (const char* k : required) expected += (expected.empty() ? "" : ", ") + std::string(k);
      for (const char* k : optional) {
        expected += (expected.empty() ? "optional " : ", optional ") + std::string(k);
      }
      report(out.pathOf(printable(entry.key)), entry.key_mark,
             "unknown key (expected " + expected + ")");
      continue;
    }
    out.add(std::move(entry));
  }
  for (const char* k : required) {
    if (!out.has(k)) report(out.pathOf(k), mark, "missing required key");
  }
  return out;
}

std::optional<double> Reader::number(const Fields& fields, const char* key) {
  const Entry* entry = fields.find(key);
  if (entry == nullptr) return std::nullopt;
  double value = 0.0;
  if (!entry->value.IsScalar() || entry->value.Tag() == "!" ||
      !YAML::convert<double>::decode(entry->value, value)) {
    report(fields.pathOf(key), entry->valueMark(), "expected a number, got " + describe(entry->value));
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    report(fields.pathOf(key), entry->valueMark(),
           "expected a finite number, got " + describe(entry->value));
    return std::nullopt;
  }
  return value;
}

std::optional<long long> Reader::integer(const Fields& fields, const char* key) {
  const Entry* entry = fields.find(key);
  if (entry == nullptr) return std::nullopt;
  long long value = 0;
  if (!entry->value.IsScalar() || entry->value.Tag() == "!" ||
      !YAML::convert<long long>::decode(entry->value, value)) {
    report(fields.pathOf(key), entry->valueMark(),
           "expected an integer, got " + describe(entry->value));
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> Reader::string(const Fields& fields, const char* key) {
  const Entry* entry = fields.find(key);
  if (entry == nullptr) return std::nullopt;
  if (!entry->value.IsScalar() || entry->value.Scalar().empty()) {
    report(fields.pathOf(key), entry->valueMark(),
           "expected a non-empty string, got " + describe(entry->value));
    return std::nullopt;
  }
  return entry->value.Scalar();
}

std::optional<std::vector<YAML::Node>> Reader::list(const Fields& fields, const char* key) {
  const Entry* entry = fields.find(key);
  if (entry == nullptr) return std::nullopt;
  if (!entry->value.IsSequence()) {
    report(fields.pathOf(key), entry->valueMark(), "expected a list, got " + describe(entry->value));
    return std::nullopt;
  }
  std::vector<YAML::Node> items;
  for (auto it = entry->value.begin(); it != entry->value.end(); ++it) items.push_back(*it);
  return items;
}

std::optional<std::string> Reader::stringItem(const YAML::Node& item, const std::string& path) {
  if (!item.IsScalar() || item.Scalar().empty()) {
    report(path, item.Mark(), "expected a non-empty string, got " + describe(item));
    return std::nullopt;
  }
  return item.Scalar();
}

std::optional<YAML::Node> loadDocument(const std::string& yaml_text, Reader& reader) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    reader.report("", error.mark,
                  "YAML error: " + (error.msg.empty() ? std::string(error.what()) : error.msg));
  }
  return std::nullopt;
}

}  // namespace rail_planner::tasks::internal
