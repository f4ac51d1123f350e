#include "rail_planner/sim/sim_random.hpp"

#include <cmath>
#include <limits>

namespace rail_planner::sim {

double SimRandom::uniform() {
  // The top 53 bits: every double in [0, 1) on a 2^-53 grid.
  return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
}

double SimRandom::exponential(double mean) {
  if (std::isinf(mean)) return std::numeric_limits<double>::infinity();
  return -mean * std::log1p(-uniform());
}

std::uint64_t SimRandom::index(std::uint64_t n) { return n <= 1 ? 0 : engine_() % n; }

double SimRandom::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace rail_planner::sim
