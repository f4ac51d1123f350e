#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/sim/sim_random.hpp"

namespace rail_planner::sim {

/// A breakdown the caller fixes (a test's robot that breaks down for good).
struct ScriptedFault {
  common::RobotId robot = 0;
  common::Time at = 0.0;
  /// How long until it is repaired; +inf: never.
  common::Duration repair_after_s = common::kInfiniteTime;
};

/// Breakdowns and delays: rates and means.
struct FaultOptions {
  /// Mean time between breakdowns of one robot, s (+inf: none). Exponential.
  common::Duration mtbf_s = common::kInfiniteTime;
  /// Mean time to repair, s (> 0). Exponential.
  common::Duration mttr_s = 300.0;
  /// Random delays per robot and hour (0: none): the robot is held at the
  /// station it is at (or comes to next) longer than planned.
  double delays_per_hour = 0.0;
  /// Mean length of a delay, s (> 0). Exponential, at least 1 s.
  common::Duration delay_mean_s = 20.0;
  /// Random breakdowns and delays begin only before this time, s (+inf: all
  /// run long). After it the faults clear: what broke down is repaired and
  /// the fleet can finish its work ("every delivery done once faults clear").
  common::Time random_until_s = common::kInfiniteTime;
  std::vector<ScriptedFault> scripted;

  /// @return the problems of the options ("mttr_s must be > 0", ...), empty when usable
  std::vector<std::string> problems() const;
};

/**
 * When robots break down, how long repairs and delays take. Each robot has
 * its own random stream (seeded from the simulation's seed and its id), so
 * its faults do not depend on what the rest of the fleet does: two runs with
 * the same seed but different dispatchers see the same breakdowns.
 */
class FaultModel {
 public:
  /**
   * @param options rates and means
   * @param seed the simulation's seed
   * @throw std::invalid_argument when options.problems() is not empty
   */
  FaultModel(FaultOptions options, std::uint64_t seed);

  /// @return the first (random) breakdown of a robot after `now` (+inf without MTBF)
  common::Time nextFault(common::RobotId robot, common::Time now);
  /// @return a repair time for one of the robot's random breakdowns
  common::Duration repairDuration(common::RobotId robot);
  /// @return the robot's next random delay after `now` (+inf without delays)
  common::Time nextDelay(common::RobotId robot, common::Time now);
  /// @return the length of one of the robot's delays
  common::Duration delayDuration(common::RobotId robot);

  const FaultOptions& options() const { return options_; }

 private:
  SimRandom& stream(common::RobotId robot);

  FaultOptions options_;
  std::uint64_t seed_;
  std::map<common::RobotId, SimRandom> streams_;
};

}  // namespace rail_planner::sim
