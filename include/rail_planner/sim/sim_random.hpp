#pragma once

#include <cstdint>
#include <random>

namespace rail_planner::sim {

/**
 * The simulator's random numbers: one std::mt19937_64 (its output is fixed by
 * the standard) and draws computed here, not by the standard library's
 * distributions (whose algorithms differ between libraries), so a seed gives
 * the same run everywhere.
 */
class SimRandom {
 public:
  /// @param seed the seed (the same seed gives the same draws)
  explicit SimRandom(std::uint64_t seed) : engine_(seed) {}

  /// @return a uniform draw in [0, 1)
  double uniform();
  /// @param mean the mean, > 0 (+inf: never)
  /// @return an exponential draw with that mean (+inf for an infinite mean)
  double exponential(double mean);
  /// @param n the number of values, > 0
  /// @return a uniform index in [0, n)
  std::uint64_t index(std::uint64_t n);
  /// @return a standard normal draw (Box–Muller)
  double normal();
  /// @return a fresh seed for another generator (e.g. a robot's speed noise)
  std::uint64_t seed() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace rail_planner::sim
