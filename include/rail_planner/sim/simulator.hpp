#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/sim/fault_model.hpp"
#include "rail_planner/sim/safety_checker.hpp"
#include "rail_planner/sim/sim_metrics.hpp"
#include "rail_planner/sim/sim_scenario.hpp"
#include "rail_planner/tasks/dispatcher.hpp"
#include "rail_planner/timing/itinerary.hpp"

namespace rail_planner::sim {

/// How a simulation runs.
struct SimulatorOptions {
  double hours = 1.0;                ///< simulated time, > 0
  std::uint64_t seed = 1;            ///< the same seed gives the same trace, byte for byte
  double sample_period_s = 1.0;      ///< robots report and the safety check runs this often, > 0
  double speed_noise = 0.0;          ///< MotionOptions::speed_noise of every robot, [0, 0.5]
  FaultOptions faults;               ///< breakdowns (MTBF, MTTR) and delays
  tasks::Algorithm dispatcher = tasks::Algorithm::RegretLocalSearch;  ///< or the greedy baseline
  tasks::TravelTimeModel travel_times = tasks::TravelTimeModel::LowerBound;
  /// The dispatcher's search per call is capped by evaluations and rounds,
  /// never by the wall clock, so runs are reproducible.
  std::size_t dispatch_max_evaluations = 20000;
  std::size_t dispatch_max_rounds = 10;
  /// Rolling horizon of the session (overrides the workshop's session: section); unset: the file's.
  std::optional<double> horizon_s;
  /// The session's late tolerance (overrides the file's); unset: the file's (2 s by default).
  std::optional<double> late_tolerance_s;
  /// The Poisson stream releases notifications before this time only (+inf: to the end).
  common::Time stream_until_s = common::kInfiniteTime;
  /// A leg into a station another robot's plan ends at waits up to this long, then goes anyway.
  double lock_patience_s = 120.0;
  /// The robots keep the station pass order of the session's current plan
  /// (timing::stationPassOrder(), as the LCM robot agent does): a robot's
  /// front enters a station zone only once the robot planned there before it
  /// has left (from the true positions); until then it holds at the zone's
  /// edge (MotionModel::holdBefore) and is late by the hold. false: robots
  /// drive their plans blind (the safety checker sees what a lag does).
  bool pass_order = true;
  /// Every plan the session produces goes through validation::validate() (for tests: O(fleet) per event).
  bool validate_plans = false;
  /// The trace (JSON lines) goes here; nullptr: none.
  std::ostream* trace = nullptr;
  /// Called every progress_every_s simulated seconds with (now, end).
  std::function<void(common::Time, common::Time)> progress;
  double progress_every_s = 60.0;
  /// The window whose driven plans SimResult keeps for a space–time diagram.
  common::Time window_from_s = 0.0;
  common::Time window_to_s = 600.0;

  /// @return the problems ("hours must be > 0", ...), empty when usable
  std::vector<std::string> problems() const;
};

/// What a simulation gave.
struct SimResult {
  SimMetrics metrics;
  std::vector<SafetyViolation> violations;  ///< the safety checker's, in order
  std::vector<std::string> invalid_plans;   ///< the validator's summary of the first few rejected plans
  std::vector<common::Time> completions;    ///< when each delivery was done, ascending
  /// The plans the robots drove during the window, cut to it (one per piece), and their labels.
  std::vector<timing::Itinerary> window_plans;
  std::vector<std::string> window_labels;
  std::size_t trace_lines = 0;
};

/**
 * The fleet simulator: discrete-event, deterministic for a seed (its own
 * random numbers; the wall clock goes into the planning-time figures only,
 * never into the trace or the course of the run).
 *
 * It drives a session::FleetSession (rolling horizon when the session has
 * one) as a ROS node would, and a tasks::Dispatcher online:
 *  - **Work.** Notifications are released at their release time (a tasks
 *    file's, and a Poisson stream): the dispatcher assigns them. A robot that
 *    is free (parked at the end of its leg, its dwell over) takes the first
 *    delivery of its schedule that no robot has served or taken: a leg to
 *    the depot (FleetSession::addRequest), load, a leg to the workstation,
 *    unload; with none left it goes home. A leg into a station another
 *    robot's plan ends at waits its turn (at most lock_patience_s).
 *  - **Motion.** Each robot drives its plan with a sim::MotionModel (the one
 *    motion model, shared with the LCM robot agent), with speed noise; every
 *    sample it reports its position (FleetSession::reportPosition: late
 *    beyond the tolerance becomes a late event). With
 *    SimulatorOptions::pass_order it keeps the plan's station pass order:
 *    re-checked at every sample and new plan, it holds at a zone's edge
 *    while the robot planned there before it has not left that zone.
 *  - **Faults.** A breakdown stops the robot (robotFault: its track closed,
 *    the others routed around) and goes to the dispatcher (robotFaulted);
 *    the delivery it carried, and any of its deliveries no one else has now,
 *    is given to the dispatcher again. A repair clears it (faultCleared,
 *    robotRepaired). A random delay holds a robot at the station it is at,
 *    announced to the session (robotLate) when it starts.
 *  - **Safety.** A SafetyChecker on the true positions at every sample,
 *    independent of the reservations.
 */
class Simulator {
 public:
  /**
   * @param scenario workshop, delivery setup (its robots are the fleet), notifications, stream rate
   * @param options duration, seed, noise, faults, dispatcher
   * @throw std::invalid_argument on options with problems(), a fleet without
   *        robots, a negative stream rate, or a setup the dispatcher refuses
   * @throw common::ConfigError on the workshop's session: section out of range
   */
  Simulator(SimScenario scenario, SimulatorOptions options);

  /**
   * Runs the simulation from 0 to options.hours.
   * @return metrics, violations, completions, the window's plans
   * @throw std::invalid_argument when the session refuses the fleet's start
   */
  SimResult run() const;

  const SimScenario& scenario() const { return scenario_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  SimScenario scenario_;
  SimulatorOptions options_;
};

}  // namespace rail_planner::sim
