#include "rail_planner/sim/trace_writer.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace rail_planner::sim {

namespace {
std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3f", value);
  return buffer;
}
}  // namespace

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\u%04x", static_cast<unsigned>(c));
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

TraceLine::TraceLine(common::Time t, const std::string& type) {
  text_ = "{\"t\":" + number(t) + ",\"type\":" + jsonString(type);
}

TraceLine& TraceLine::add(const std::string& key, std::int64_t value) {
  text_ += "," + jsonString(key) + ":" + std::to_string(value);
  return *this;
}

TraceLine& TraceLine::add(const std::string& key, double value) {
  text_ += "," + jsonString(key) + ":" + number(value);
  return *this;
}

TraceLine& TraceLine::add(const std::string& key, const std::string& value) {
  text_ += "," + jsonString(key) + ":" + jsonString(value);
  return *this;
}

TraceLine& TraceLine::add(const std::string& key, const std::vector<std::int64_t>& values) {
  text_ += "," + jsonString(key) + ":[";
  for (std::size_t i = 0; i < values.size(); ++i) text_ += (i ? "," : "") + std::to_string(values[i]);
  text_ += "]";
  return *this;
}

const std::string& TraceLine::str() const {
  closed_ = text_ + "}";
  return closed_;
}

void TraceWriter::write(const TraceLine& line) {
  ++lines_;
  if (out_ != nullptr) *out_ << line.str() << '\n';
}

}  // namespace rail_planner::sim
