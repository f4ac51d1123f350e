#pragma once

#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace rail_planner_adapters {

/// Why an input could not be converted: one line for a log (ROS_WARN) or a
/// service reply, naming the message, the field and the value.
struct ConversionError {
  std::string message;
};

/// A ConversionError whose message is the arguments streamed one after another.
template <typename... Parts>
ConversionError conversionError(const Parts&... parts) {
  std::ostringstream text;
  (text << ... << parts);
  return {text.str()};
}

/**
 * The outcome of converting untrusted input (a message from a robot or a
 * user): a value, or the reason there is none. Bad input is an expected
 * outcome (STYLE.md section 3), so the conversions return this instead of
 * throwing; the caller logs the reason and carries on.
 */
template <typename T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design, as std::optional
  Expected(ConversionError error) : error_(std::move(error.message)) {}  // NOLINT

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }

  /// @throw std::logic_error (with the conversion's reason) when there is no value
  const T& value() const& {
    check();
    return *value_;
  }
  /// @throw std::logic_error (with the conversion's reason) when there is no value
  T&& value() && {
    check();
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  /// The reason there is no value; empty when ok().
  const std::string& error() const { return error_; }

 private:
  void check() const {
    if (!value_) throw std::logic_error("[Expected::value] no value: " + error_);
  }

  std::optional<T> value_;
  std::string error_;
};

}  // namespace rail_planner_adapters
