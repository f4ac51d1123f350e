#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/reservation/reservation_table.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning {

/// Why a plan() call ended (OMPL PlannerStatus style: an outcome, not an error).
enum class PlanStatus {
  Success,           ///< an itinerary that ends parked at the goal
  NoPath,            ///< the track joins no route from the start to the goal
  GoalBlocked,       ///< a reservation holds the goal for ever (parked / standing robot, closure)
  StartBlocked,      ///< the start is held by someone else when the robot stands there,
                     ///< or taken again before the robot can leave it
  WindowInfeasible,  ///< routes exist, but none has conflict-free windows (before the deadline)
  Timeout,           ///< the time limit or the expansion limit was reached
  Interrupted        ///< the interrupt flag was raised
};

/// "success", "no_path", "goal_blocked", "start_blocked", "window_infeasible",
/// "timeout", "interrupted" (the plan.json spelling).
const char* toString(PlanStatus status);

/**
 * Weights of the objective. The objective is lexicographic: earliest arrival
 * first; then the tie-break cost distance_weight · (eq. 8 weighted distance) +
 * turn_weight · turns; then fewer turns. With the defaults (1, 0) this is
 * "earliest arrival, then weighted distance, then turns".
 */
struct PlannerWeights {
  /// f(V_i) of eq. (7) per station index (routing::NodeOccupancy::occupancies());
  /// empty means f = 0 everywhere (weighted distance = distance).
  std::vector<double> occupancy;
  double distance_weight = 1.0;  ///< >= 0
  double turn_weight = 0.0;      ///< >= 0, in the units of the weighted distance per turn
};

namespace internal {
struct SearchGraph;
}  // namespace internal

/**
 * The paper's improved Dijkstra as a safe-interval search over time (SIPP):
 * conflict-free timed routes against a ReservationTable.
 *
 * States are (station, arrival arc, pass class, safe interval of the
 * station). The arrival arc and the class (the pass through the station will
 * be straight, a turn, or the final pull-in at the goal) are part of the state
 * because the pass kind fixes the window length at the station and the body
 * lag L_a/v with which the incoming segment is released (ERRATA 6). Each state
 * keeps its earliest arrival t_in; a robot waits only inside station zones
 * (extending t_out), drives segments at constant speed (t_in_k = t_out_j +
 * segmentGap(L)), and every segment entry is checked against the table for
 * opposite directions, capacity, FIFO and closures. The search ends parked at
 * the goal: the goal's last safe interval must be open-ended.
 *
 * A* on the earliest arrival, with a lower bound per goal (see Heuristic;
 * cached, least recently used evicted) sharpened by the known pass class of
 * a state, and with a second bound: the robot parks in the goal's last safe
 * interval, so it cannot arrive before that interval starts (+ t_e). Without
 * it, a goal that another robot passes late would make the search try every
 * way of arriving earlier. When no pass can turn (MAPF mode), states are
 * keyed by station rather than by arrival arc.
 * Earliest arrival is exact. The tie-break criteria (weighted distance, then
 * turns) order labels of equal arrival and decide between labels reaching a
 * state at the same time; a later arrival at a state is never kept for a
 * lower tie-break cost, so they are exact when no waiting is needed (as for
 * the classic Dijkstra they generalise) and best-effort otherwise.
 *
 * The planner keeps search buffers and the goal cache between calls: not
 * thread-safe (one planner per thread; the Configuration may be shared).
 */
class TimeWindowPlanner {
 public:
  /// The A* lower bound, built once per goal and cached.
  enum class Heuristic {
    /// Per station: the least Σ (L / v_s + δ) to the goal (the values of
    /// routing::GoalDistanceTable; breadth-first on uniform tracks, so very
    /// cheap to build), sharpened by the pass class and, on 4-connected
    /// lattices, by the turns still geometrically needed.
    Stations,
    /// Per arrival arc: the free-track Table 1 time to the goal with every
    /// turn counted (exact when no one is in the way, so free-space queries
    /// touch little more than their route), at the price of a Dijkstra over
    /// the arcs per goal (about ten times the station table's build).
    Arcs
  };

  /// What the planner is for: immutable, cheap to copy (shares its precomputed graph).
  class Configuration {
   public:
    /**
     * @param map the track; referenced, must outlive the configuration
     * @param kinematics Table 1 parameters (same as the reservation tables')
     * @param weights the objective's weights
     * @param heuristic the A* lower bound (results are the same either way;
     *        only the work differs)
     * @throw std::invalid_argument on invalid kinematics, a segment shorter
     *        than L_a + L_n (ERRATA 5), an occupancy vector of the wrong size
     *        or with negative / non-finite entries, or negative weights
     */
    Configuration(const track::TrackMap& map, const track::Kinematics& kinematics,
                  PlannerWeights weights = {}, Heuristic heuristic = Heuristic::Stations);

    const track::TrackMap& map() const { return *map_; }
    const track::Kinematics& kinematics() const { return model_.kinematics(); }
    const timing::WindowModel& windowModel() const { return model_; }
    const PlannerWeights& weights() const { return weights_; }
    Heuristic heuristic() const { return heuristic_; }

   private:
    friend class TimeWindowPlanner;
    const track::TrackMap* map_;
    timing::WindowModel model_;
    PlannerWeights weights_;
    Heuristic heuristic_;
    std::shared_ptr<const internal::SearchGraph> graph_;
  };

  /// Per-call limits.
  struct Options {
    double time_limit_s = common::kInfiniteTime;          ///< wall clock for this call
    const std::atomic<bool>* interrupt_flag = nullptr;    ///< polled; true stops the search
    std::size_t max_expansions = 0;                       ///< 0: no limit
  };

  /// The outcome of one plan() call.
  struct Result {
    PlanStatus status = PlanStatus::NoPath;
    /// On Success: the visits (first t_in = standing_since, last t_out =
    /// kInfiniteTime) and the metrics. travel_time = arrival − release_time;
    /// waiting = time stopped in zones after release_time. Otherwise empty.
    timing::Itinerary itinerary;
    std::size_t expansions = 0;   ///< states taken from the open list
    std::size_t generated = 0;    ///< labels created
    std::string message;          ///< why, for anything but Success

    explicit operator bool() const { return status == PlanStatus::Success; }
    /// The status' name (see planning::toString()).
    const char* toString() const { return planning::toString(status); }
  };

  /// @param configuration the map, kinematics and weights
  /// @param goal_cache_capacity goal tables kept (>= 1); 0 picks a size from
  ///        the map (about 256 MB of tables)
  explicit TimeWindowPlanner(Configuration configuration, std::size_t goal_cache_capacity = 0);
  ~TimeWindowPlanner();
  TimeWindowPlanner(TimeWindowPlanner&&) noexcept;
  TimeWindowPlanner& operator=(TimeWindowPlanner&&) noexcept;
  TimeWindowPlanner(const TimeWindowPlanner&) = delete;
  TimeWindowPlanner& operator=(const TimeWindowPlanner&) = delete;

  const Configuration& configuration() const;

  /**
   * Plans one robot against the reservations of others. The table must not
   * hold the robot's own reservations or standing hold (release() them first).
   *
   * @param request start, goal, release time, deadline
   * @param reservations the others' windows, passages, holds and closures
   * @param options time limit, interrupt flag, expansion limit
   * @return the itinerary, or the status saying why there is none
   * @throw std::out_of_range on a start or goal outside the map
   * @throw std::invalid_argument on a non-finite release time, standing_since
   *        after release_time, a NaN deadline, or a table built for another
   *        map or other kinematics
   */
  Result plan(const Request& request, const reservation::ReservationTable& reservations,
              const Options& options);
  /// plan() with default options.
  Result plan(const Request& request, const reservation::ReservationTable& reservations);

  /**
   * The heuristic: a lower bound on the time from a robot's front entering
   * `station` to its arrival at `goal` (kInfiniteTime when unreachable).
   * @throw std::out_of_range on a bad index
   */
  common::Duration lowerBound(common::StationIndex station, common::StationIndex goal);

  /// Drops the cached goal tables (for cold-cache measurements).
  void clearGoalCache();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rail_planner::planning
