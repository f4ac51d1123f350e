#include "rail_planner/sim/fault_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rail_planner::sim {

std::vector<std::string> FaultOptions::problems() const {
  std::vector<std::string> out;
  if (!(mtbf_s > 0.0)) out.push_back("mtbf_s must be > 0 (+inf: no breakdowns)");
  if (!(std::isfinite(mttr_s) && mttr_s > 0.0)) out.push_back("mttr_s must be finite and > 0");
  if (!(std::isfinite(delays_per_hour) && delays_per_hour >= 0.0)) out.push_back("delays_per_hour must be finite and >= 0");
  if (!(std::isfinite(delay_mean_s) && delay_mean_s > 0.0)) out.push_back("delay_mean_s must be finite and > 0");
  if (!(random_until_s >= 0.0)) out.push_back("random_until_s must be >= 0 (+inf: the whole run)");
  for (const ScriptedFault& f : scripted) {
    if (!(std::isfinite(f.at) && f.at >= 0.0) || !(f.repair_after_s > 0.0)) {
      out.push_back("scripted fault of robot " + std::to_string(f.robot) +
                    ": at must be finite and >= 0, repair_after_s > 0");
    }
  }
  return out;
}

FaultModel::FaultModel(FaultOptions options, std::uint64_t seed) : options_(std::move(options)), seed_(seed) {
  const auto problems = options_.problems();
  if (!problems.empty()) throw std::invalid_argument("[FaultModel] " + problems.front());
}

SimRandom& FaultModel::stream(common::RobotId robot) {
  auto it = streams_.find(robot);
  if (it == streams_.end()) {
    // splitmix64 of (seed, robot): independent streams per robot.
    std::uint64_t z = seed_ + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(robot + 1);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    it = streams_.emplace(robot, SimRandom(z ^ (z >> 31))).first;
  }
  return it->second;
}

common::Time FaultModel::nextFault(common::RobotId robot, common::Time now) {
  if (std::isinf(options_.mtbf_s)) return common::kInfiniteTime;
  // Drawn whether or not it is kept, so a robot's stream is the same for any cut-off.
  const common::Time at = now + stream(robot).exponential(options_.mtbf_s);
  return at < options_.random_until_s ? at : common::kInfiniteTime;
}

common::Duration FaultModel::repairDuration(common::RobotId robot) {
  return std::max(1.0, stream(robot).exponential(options_.mttr_s));
}

common::Time FaultModel::nextDelay(common::RobotId robot, common::Time now) {
  if (options_.delays_per_hour <= 0.0) return common::kInfiniteTime;
  const common::Time at = now + stream(robot).exponential(3600.0 / options_.delays_per_hour);
  return at < options_.random_until_s ? at : common::kInfiniteTime;
}

common::Duration FaultModel::delayDuration(common::RobotId robot) {
  return std::max(1.0, stream(robot).exponential(options_.delay_mean_s));
}

}  // namespace rail_planner::sim
