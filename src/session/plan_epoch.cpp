// The plan's epoch: wall clocks to plan seconds and back.
#include "rail_planner/session/plan_epoch.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rail_planner::session {
namespace {

constexpr double kNanosecondsPerSecond = 1e9;
constexpr std::int64_t kNanosecondsPerSecondInt = 1000000000;

/// Rounds a count of nanoseconds held as a double to int64, refusing what does not fit.
std::int64_t roundedNanoseconds(double ns, const char* method) {
  // 2^63 is exactly representable; anything at or above it overflows.
  constexpr double kLimit = 9223372036854775808.0;
  if (!std::isfinite(ns) || !(std::abs(ns) < kLimit)) {
    throw std::invalid_argument(std::string("[PlanEpoch::") + method +
                                "] time is not finite or outside the int64 nanosecond range");
  }
  return std::llround(ns);
}

}  // namespace

PlanEpoch PlanEpoch::atUnixSeconds(double seconds) {
  // Whole seconds and the fraction apart: seconds · 10^9 as one double would
  // lose the nanoseconds of a present-day time (about 2^60 ns).
  const double whole = std::floor(seconds);
  const std::int64_t whole_ns = roundedNanoseconds(whole * kNanosecondsPerSecond, "atUnixSeconds");
  return PlanEpoch(whole_ns + std::llround((seconds - whole) * kNanosecondsPerSecond));
}

PlanEpoch PlanEpoch::now() {
  const auto since = std::chrono::system_clock::now().time_since_epoch();
  return PlanEpoch(std::chrono::duration_cast<std::chrono::nanoseconds>(since).count());
}

double PlanEpoch::originUnixSeconds() const {
  return static_cast<double>(origin_ns_) / kNanosecondsPerSecond;
}

common::Time PlanEpoch::fromUnixNanoseconds(std::int64_t unix_ns) const {
  // The difference is exact in integers; one division rounds it correctly.
  return static_cast<double>(unix_ns - origin_ns_) / kNanosecondsPerSecond;
}

common::Time PlanEpoch::fromUnixMicroseconds(std::int64_t unix_us) const {
  return fromUnixNanoseconds(unix_us * 1000);
}

common::Time PlanEpoch::fromStamp(const UnixStamp& stamp) const {
  if (stamp.nanoseconds >= kNanosecondsPerSecondInt) {
    throw std::invalid_argument("[PlanEpoch::fromStamp] nanoseconds must be < 10^9, got " +
                                std::to_string(stamp.nanoseconds));
  }
  // Seconds and nanoseconds relative to the origin separately, so that a
  // stamp far from the Unix epoch keeps its nanoseconds.
  const std::int64_t origin_s = origin_ns_ / kNanosecondsPerSecondInt;
  const std::int64_t origin_sub = origin_ns_ % kNanosecondsPerSecondInt;
  const std::int64_t ns = (stamp.seconds - origin_s) * kNanosecondsPerSecondInt +
                          (static_cast<std::int64_t>(stamp.nanoseconds) - origin_sub);
  return static_cast<double>(ns) / kNanosecondsPerSecond;
}

common::Time PlanEpoch::fromUnixSeconds(double unix_s) const {
  return unix_s - originUnixSeconds();
}

std::int64_t PlanEpoch::toUnixNanoseconds(common::Time plan_t) const {
  const std::int64_t offset = roundedNanoseconds(plan_t * kNanosecondsPerSecond, "toUnixNanoseconds");
  if ((offset > 0 && origin_ns_ > std::numeric_limits<std::int64_t>::max() - offset) ||
      (offset < 0 && origin_ns_ < std::numeric_limits<std::int64_t>::min() - offset)) {
    throw std::invalid_argument("[PlanEpoch::toUnixNanoseconds] time outside the int64 nanosecond range");
  }
  return origin_ns_ + offset;
}

std::int64_t PlanEpoch::toUnixMicroseconds(common::Time plan_t) const {
  const std::int64_t ns = toUnixNanoseconds(plan_t);
  // Round half away from zero, like llround.
  const std::int64_t q = ns / 1000;
  const std::int64_t r = ns % 1000;
  if (r >= 500) return q + 1;
  if (r <= -500) return q - 1;
  return q;
}

UnixStamp PlanEpoch::toStamp(common::Time plan_t) const {
  const std::int64_t ns = toUnixNanoseconds(plan_t);
  std::int64_t seconds = ns / kNanosecondsPerSecondInt;
  std::int64_t rest = ns % kNanosecondsPerSecondInt;
  if (rest < 0) {  // before the Unix epoch: nanoseconds stay in [0, 10^9)
    rest += kNanosecondsPerSecondInt;
    seconds -= 1;
  }
  return UnixStamp{seconds, static_cast<std::uint32_t>(rest)};
}

double PlanEpoch::toUnixSeconds(common::Time plan_t) const { return originUnixSeconds() + plan_t; }

}  // namespace rail_planner::session
