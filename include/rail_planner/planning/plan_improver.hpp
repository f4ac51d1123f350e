#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/planning/time_window_planner.hpp"

namespace rail_planner::planning {

/// How PlanImprover picks the robots it re-plans together.
enum class NeighbourhoodKind : std::uint8_t {
  /// A much-delayed robot and the robots that stand in the way of its
  /// free-track route at the times it would be there (then theirs, in turn).
  DelayedPath,
  /// The robots that visit a junction (a station with three or more
  /// neighbours) and the junctions nearest to it: where routes cross.
  Intersection,
  /// Robots drawn at random.
  Random,
  /// A change of the priority order (prioritized LNS): a delayed robot and
  /// its convoy (the robots whose solo routes drive part of its solo route
  /// the same way and none of it the other way) move above the highest-ranked
  /// robot that drives part of it the other way (without one: the robot
  /// alone, to just before a higher-ranked robot in its way), and everyone
  /// from that rank on is re-planned in the new order (up to
  /// ImproverOptions::order_suffix robots). The only kind that can change
  /// the order in which robots pass each other where the others' fixed
  /// windows leave no way around (single lanes).
  PriorityOrder
};

inline constexpr std::size_t kNeighbourhoodKindCount = 4;

/// "delayed_path", "intersection", "random", "priority_order".
const char* toString(NeighbourhoodKind kind);

/// Limits and tuning of PlanImprover::improve().
struct ImproverOptions {
  /// Wall clock for the improvement, from the call (the best plan so far is
  /// returned when it runs out).
  double time_limit_s = 1.0;
  const std::atomic<bool>* interrupt_flag = nullptr;  ///< polled; true stops with the best so far
  std::uint64_t seed = 1;                             ///< all choices; same seed, same iterations, same plan
  /// Robots re-planned together (at most the fleet's size).
  std::size_t neighbourhood_size = 8;
  /// Stop after this many neighbourhoods (0: only the time limit and the
  /// interrupt stop it). With a limit and time to spare the result is the
  /// same on every run.
  std::size_t max_iterations = 0;
  /// ALNS reaction factor in (0, 1]: how fast a neighbourhood kind's weight
  /// follows the improvement per robot it brought.
  double reaction = 0.1;
  std::size_t max_expansions_per_robot = 0;  ///< 0: no limit
  /// The neighbourhood kinds drawn, by NeighbourhoodKind (at least one):
  /// all by default. MAPF mode leaves PriorityOrder out (MapfOptions::order_moves).
  std::array<bool, kNeighbourhoodKindCount> kinds{{true, true, true, true}};
  /// Re-plan a delayed_path neighbourhood's delayed robot first, the others
  /// in a random order (false: all in a random order). On in MAPF mode: on
  /// random-32-32-10 200 and warehouse 400 it lowered the soc after 400
  /// neighbourhoods in each of 3 seeds; in the rail model (fab_small) it
  /// raised Σ arrival in each (docs/plan_improver.md).
  bool delayed_first = false;
  /// Robots a priority-order move re-plans at most (the moved robot and the
  /// ranks from its new one on; >= 2). Below the fleet's size, the robots
  /// ranked after the cap keep their routes.
  std::size_t order_suffix = 32;
  /// Raised by improve() after every neighbourhood (for observers: a test
  /// raising the interrupt mid-search, a progress display). May be null.
  std::atomic<std::size_t>* progress = nullptr;
};

/// What an improve() call did.
struct ImprovementStats {
  std::size_t first_failures = 0;  ///< robots without a route in the plan given
  std::size_t final_failures = 0;
  common::Time first_cost = 0.0;   ///< Σ arrival over the robots with a route, in the plan given
  common::Time final_cost = 0.0;
  std::size_t iterations = 0;      ///< neighbourhoods re-planned
  std::size_t improvements = 0;    ///< neighbourhoods kept
  std::size_t incomplete = 0;      ///< neighbourhoods dropped because a robot found no route
  std::size_t cut = 0;             ///< neighbourhoods dropped early: they could not beat the old cost
  double last_improvement_s = 0.0; ///< since the call, when the last kept one was found (0: none)
  double runtime_s = 0.0;
  bool interrupted = false;        ///< the interrupt flag stopped it
  std::array<std::size_t, kNeighbourhoodKindCount> tried{};     ///< per NeighbourhoodKind
  std::array<std::size_t, kNeighbourhoodKindCount> improved{};  ///< per NeighbourhoodKind
  std::array<double, kNeighbourhoodKindCount> weights{};        ///< the final ALNS weights

  /// "cost 812.000 -> 790.000 (-2.71 %), failures 0 -> 0, 14 of 230 neighbourhoods kept,
  /// last at 0.410 s, 1.002 s".
  std::string summary() const;
};

/**
 * An anytime improver for a valid fleet plan: large neighbourhood search
 * (Li et al., "Anytime Multi-Agent Path Finding via Large Neighborhood
 * Search", IJCAI 2021) on the time-window model.
 *
 * Each iteration chooses a neighbourhood kind by adaptive weights (ALNS: a
 * kind's weight moves towards the cost it removed per robot, so the kinds
 * that pay off on this instance are drawn more often), collects up to
 * neighbourhood_size robots of that kind, releases their reservations, and
 * re-plans them one by one in a random order with the TimeWindowPlanner
 * against everyone else's reservations (Lazy starts among them, as in
 * UnplannedStarts::Lazy). It keeps the new routes only when every one of
 * them succeeds and the neighbourhood's cost falls: fewer robots without a
 * route, else a lower Σ arrival. Otherwise the old routes are put back.
 *
 * Every robot is always planned against all reservations of the others
 * (closures and robots of the initial table included), so the plan stays as
 * conflict-free as the planner's single-robot plans: the table is the one
 * source of truth, and the plan's reservations stay in step with its
 * itineraries. Release times, deadlines and each robot's standing time (its
 * first visit's t_in) are kept; priorities are not an order here (the cost is
 * the fleet's total).
 */
class PlanImprover {
 public:
  /// @param planner the single-robot planner (its goal tables are reused);
  ///        referenced, must outlive the improver
  explicit PlanImprover(TimeWindowPlanner& planner);

  /**
   * Improves a plan in place: plan.robots, plan.reservations and the plan's
   * figures (sum of arrivals, makespan, ...) change together; the plan's
   * cost never rises.
   *
   * @param requests the requests the plan was made for, in plan.robots' order
   * @param plan a plan of the planner's map and kinematics (FleetPlanner's output)
   * @param options limits, seed, neighbourhood size
   * @return what was done, the first and the final cost
   * @throw std::invalid_argument when requests and plan.robots differ in size
   *        or robot ids, a robot's itinerary is empty, or options are invalid
   *        (neighbourhood_size 0, order_suffix below 2, no kind, reaction
   *        outside (0, 1], NaN time limit)
   */
  ImprovementStats improve(const std::vector<Request>& requests, FleetPlan& plan,
                           const ImproverOptions& options = {});

 private:
  TimeWindowPlanner* planner_;
};

}  // namespace rail_planner::planning
