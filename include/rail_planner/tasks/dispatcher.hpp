#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/tasks/assignment.hpp"
#include "rail_planner/tasks/task_config.hpp"
#include "rail_planner/tasks/travel_times.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::tasks {

/// How deliveries are assigned.
enum class Algorithm {
  /// Regret insertion, then local search (relocate, swap, 2-opt, 2-opt*)
  /// and ruin-and-recreate rounds within the budget.
  RegretLocalSearch,
  /// The baseline: in release order, each delivery to the nearest robot idle
  /// at its release (none idle: the one free first), appended to its queue;
  /// later events never move a delivery, except a faulted robot's.
  Greedy
};

/// Settings of a Dispatcher.
struct DispatchOptions {
  Objective objective = Objective::SumOfCompletions;
  Algorithm algorithm = Algorithm::RegretLocalSearch;
  /// Wall clock for the improvement of one call (the construction always
  /// finishes). When it binds, results depend on the machine: use
  /// max_evaluations for reproducible runs.
  double time_budget_s = 1.0;
  /// Improvement ends by then too (a session's per-call deadline).
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// Improvement ends while raised. Not owned; nullptr: none.
  const std::atomic<bool>* interrupt_flag = nullptr;
  /// Cap on route evaluations per call (0: none): deterministic.
  std::size_t max_evaluations = 0;
  /// Ruin-and-recreate rounds after the first local optimum.
  std::size_t max_rounds = 100;
  std::uint64_t seed = 1;  ///< for the search order and the ruins
  /// Adds weight · Σ lateness to the sum objective (0: lateness only reported).
  double tardiness_weight = 0.0;
  /// Regret-k of the construction (>= 2).
  int regret_k = 2;
  TravelTimeModel travel_times = TravelTimeModel::LowerBound;
};

/**
 * The MD-MTSP of the paper as an online dispatcher: which robot serves which
 * delivery, in which order.
 *
 * Model. A notification becomes one delivery, or several when it weighs more
 * than the largest payload (split into trips of as many units as fit). A
 * delivery is: set off no earlier than its release (and the robot being
 * free), drive to a depot that stocks the material (the one that makes the
 * trip shortest), load (dwell.load_s), drive to the workstation, unload
 * (dwell.unload_s): that is its completion time. Only a robot whose payload
 * holds the delivery's load may serve it. After its last delivery a robot
 * drives to its home depot (not counted). Travel times come from
 * TravelTimes (routing/), without the other robots: the Coordinator makes
 * the legs conflict-free afterwards and its arrivals are what happens.
 *
 * Online. Each call takes a time `now` (never going back). Deliveries a robot
 * set off for before `now` are started: fixed to their robot with their
 * times; the rest may be reassigned and reordered by every call. A faulted
 * robot's deliveries that are not complete by `now` (its load is stuck with
 * it) go to the others. A delivery no robot can serve is reported as
 * unassigned and tried again at every later call.
 *
 * Every call validates its input first and changes nothing when it throws.
 */
class Dispatcher {
 public:
  /**
   * @param map the track (referenced; must outlive the dispatcher)
   * @param kinematics the Table 1 parameters
   * @param setup materials, depots, robots, dwell
   * @param options objective, algorithm, budget
   * @throw std::invalid_argument on an invalid setup (no depot, a depot or
   *        robot station outside the map, unknown or duplicate materials,
   *        duplicate robots, a payload or unit mass <= 0, negative dwell, a
   *        regret_k < 2, a negative budget) or invalid kinematics
   */
  Dispatcher(const track::TrackMap& map, const track::Kinematics& kinematics, DeliverySetup setup,
             DispatchOptions options = {});
  ~Dispatcher();
  Dispatcher(const Dispatcher&);
  Dispatcher& operator=(const Dispatcher&);
  Dispatcher(Dispatcher&&) noexcept;
  Dispatcher& operator=(Dispatcher&&) noexcept;

  /**
   * Notifications arrive (the first call plans from scratch).
   * @param notifications ids unique (also against earlier calls); a
   *        workstation inside the map, a material some depot stocks, a
   *        quantity >= 1, a finite release >= 0 and a due not before it
   * @param now the time of the call (finite, not before the last call)
   * @return the new assignment
   * @throw std::invalid_argument on a bad notification or time
   */
  const Assignment& addNotifications(const std::vector<Notification>& notifications,
                                     common::Time now);

  /**
   * A robot breaks down at `now`: it takes no deliveries until robotRepaired();
   * its deliveries not complete by then are reassigned.
   * @throw std::invalid_argument on an unknown or already faulted robot, or a time going back
   */
  const Assignment& robotFaulted(common::RobotId robot, common::Time now);

  /**
   * A faulted robot is back, free at `now` at `where`.
   * @throw std::invalid_argument on an unknown robot or one not faulted, a
   *        station outside the map, or a time going back
   */
  const Assignment& robotRepaired(common::RobotId robot, common::StationIndex where,
                                  common::Time now);

  /// Re-optimises without an event (e.g. with more budget); fixes what started by `now`.
  /// @throw std::invalid_argument on a time going back
  const Assignment& reoptimize(common::Time now);

  /// The current assignment (empty before the first call).
  const Assignment& assignment() const;
  const DeliverySetup& setup() const;
  const DispatchOptions& options() const;
  /**
   * Changes the options for later calls (e.g. a smaller budget once running).
   * @param options the new options
   * @throw std::invalid_argument as the constructor, or when travel_times differs
   *        (the tables are built at construction)
   */
  void setOptions(const DispatchOptions& options);
  /// The travel times the dispatcher plans with.
  const TravelTimes& travelTimes() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace rail_planner::tasks
