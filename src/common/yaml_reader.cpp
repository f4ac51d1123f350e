#include "common/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <sstream>
#include <utility>

namespace rail_planner::common::yaml {
namespace {

std::string join(std::initializer_list<const char*> keys) {
  std::string out;
  for (const char* key : keys) {
    if (!out.empty()) out += ", ";
    out += key;
  }
  return out;
}

/// Records where each document starts; ignores everything else.
class DocumentStartRecorder : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    start_ = mark;
    started_ = true;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  /// Forgets the last start; returns whether a document started since the last reset.
  bool reset() {
    const bool was = started_;
    started_ = false;
    return was;
  }
  const YAML::Mark& start() const { return start_; }

 private:
  YAML::Mark start_;
  bool started_ = false;
};

/// How many documents a YAML text holds, found without YAML::LoadAll.
struct DocumentScan {
  int documents = 0;
  bool stuck = false;  ///< a document started where the previous one did
  YAML::Mark stuck_mark;
  YAML::Mark second_start;
};

/// @throw YAML::Exception on a syntax error
DocumentScan scanDocuments(const std::string& yaml_text) {
  std::istringstream in(yaml_text);
  YAML::Parser parser(in);
  DocumentStartRecorder recorder;
  DocumentScan scan;
  std::optional<int> previous_pos;
  for (int i = 0; i < 3; ++i) {
    recorder.reset();
    if (!parser.HandleNextDocument(recorder)) break;
    if (!recorder.reset()) break;
    const YAML::Mark start = recorder.start();
    if (previous_pos && *previous_pos == start.pos) {
      scan.stuck = true;
      scan.stuck_mark = start;
      return scan;
    }
    previous_pos = start.pos;
    if (++scan.documents == 2) scan.second_start = start;
  }
  return scan;
}

/// "','" or "byte N" for the character at a mark, for messages.
std::string describeTokenAt(const std::string& text, const YAML::Mark& mark) {
  if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text.size()) return "token";
  const char c = text[static_cast<std::size_t>(mark.pos)];
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x21 && byte < 0x7f) return std::string("'") + c + "'";
  return "byte " + std::to_string(byte);
}

}  // namespace

int lineOf(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.line + 1; }
int columnOf(const YAML::Mark& mark) { return mark.is_null() ? 0 : mark.column + 1; }

std::string shortened(std::string text) {
  constexpr std::size_t kShown = 40;
  for (char& c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) c = '?';
  }
  if (text.size() > kShown) text = text.substr(0, kShown) + "...";
  return text;
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Scalar: return "\"" + shortened(node.Scalar()) + "\"";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string indexed(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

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
  return entry == nullptr ? mark_ : entry->valueMark();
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
    // Copies: the iterator's pair is a temporary proxy.
    const YAML::Node key_node = it->first;
    const YAML::Node value_node = it->second;
    if (!key_node.IsScalar()) {
      report(path, key_node.Mark(), "a key must be a plain string, got " + describe(key_node));
      continue;
    }
    Entry entry{key_node.Scalar(), value_node, key_node.Mark()};
    if (const Entry* first = out.find(entry.key)) {
      report(out.pathOf(entry.key), entry.key_mark,
             "duplicate key (first on line " + std::to_string(lineOf(first->key_mark)) + ")");
      continue;
    }
    bool known = false;
    for (const char* k : required) known = known || entry.key == k;
    for (const char* k : optional) known = known || entry.key == k;
    if (!known) {
      std::string expected = join(required);
      if (optional.size() > 0) {
        expected += (expected.empty() ? "optional " : "; optional ") + join(optional);
      }
      report(out.pathOf(shortened(entry.key)), entry.key_mark,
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
  const std::optional<double> value = scalar<double>(*entry, fields.pathOf(key), "a number");
  if (value && !std::isfinite(*value)) {
    report(fields.pathOf(key), entry->valueMark(),
           "expected a finite number, got " + shortened(entry->value.Scalar()));
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> Reader::string(const Fields& fields, const char* key) {
  const Entry* entry = fields.find(key);
  if (entry == nullptr) return std::nullopt;
  if (!entry->value.IsScalar()) {
    report(fields.pathOf(key), entry->valueMark(), "expected a string, got " + describe(entry->value));
    return std::nullopt;
  }
  return entry->value.Scalar();
}

std::optional<std::string> Reader::nonEmptyString(const Fields& fields, const char* key) {
  const Entry* entry = fields.find(key);
  if (entry == nullptr) return std::nullopt;
  if (!entry->value.IsScalar() || entry->value.Scalar().empty()) {
    report(fields.pathOf(key), entry->valueMark(),
           "expected a non-empty string, got " + describe(entry->value));
    return std::nullopt;
  }
  return entry->value.Scalar();
}

std::optional<std::string> Reader::stringItem(const YAML::Node& item, const std::string& path) {
  if (!item.IsScalar() || item.Scalar().empty()) {
    report(path, item.Mark(), "expected a non-empty string, got " + describe(item));
    return std::nullopt;
  }
  return item.Scalar();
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

std::optional<YAML::Node> parseDocument(const std::string& yaml_text, ProblemCollector& problems) {
  try {
    const DocumentScan scan = scanDocuments(yaml_text);
    if (scan.stuck) {
      problems.add("", lineOf(scan.stuck_mark), columnOf(scan.stuck_mark),
                   "YAML error: unexpected " + describeTokenAt(yaml_text, scan.stuck_mark) +
                       " outside a flow collection");
    } else if (scan.documents > 1) {
      problems.add("", lineOf(scan.second_start), columnOf(scan.second_start),
                   "a second YAML document starts here; expected one document");
    } else {
      return scan.documents == 0 ? YAML::Node() : YAML::Load(yaml_text);
    }
  } catch (const YAML::Exception& error) {
    // Syntax errors, and (defensively) anything else yaml-cpp throws.
    problems.add("", lineOf(error.mark), columnOf(error.mark),
                 "YAML error: " + (error.msg.empty() ? std::string(error.what()) : error.msg));
  }
  return std::nullopt;
}

}  // namespace rail_planner::common::yaml
