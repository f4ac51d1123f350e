#pragma once

// Number formatting shared by the validator's messages (never installed).

#include <cmath>
#include <cstdio>
#include <string>

#include "rail_planner/common/types.hpp"

namespace rail_planner::validation::internal {

/// A time or duration with up to 6 decimals, trailing zeros dropped: "12.5",
/// "0.000001", "inf", "nan".
inline std::string time(double t) {
  if (std::isnan(t)) return "nan";
  if (std::isinf(t)) return t > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", t);
  std::string text(buffer);
  const auto dot = text.find('.');
  if (dot != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

/// "[a, b]", or "[a, b)" for a half-open interval (closures).
inline std::string span(double a, double b, bool half_open = false) {
  return "[" + time(a) + ", " + time(b) + (half_open ? ")" : "]");
}

}  // namespace rail_planner::validation::internal
