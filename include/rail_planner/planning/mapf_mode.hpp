#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/plan_improver.hpp"
#include "rail_planner/planning/time_window_planner.hpp"
#include "rail_planner/timing/itinerary.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"

namespace rail_planner::planning {

/**
 * MAPF compatibility mode (issue 3 item 5): the kinematics that make the
 * time-window model a classic MAPF model on a grid of cells of side cell_m.
 *
 * L_a = 0, L_n = cell_m, v_s = v_g = cell_m per second, turn_angle_deg = 180
 * (no pass is a turn), so every move takes exactly one second: t_0 = t_e =
 * 0.5 s, t_s = 1 s, segmentGap = 0, and the capacity of a segment is
 * floor(L / L_n) = 1. An agent at a cell during timestep t holds the cell's
 * zone during [t − 0.5, t + 0.5] (the start from 0); following is allowed
 * (windows touch), a swap is two zero-length opposite occupancies of one
 * segment at the same instant, which conflict.
 *
 * @param cell_m the side of a cell, > 0
 * @return the kinematics
 */
track::Kinematics mapfKinematics(double cell_m = 1.0);

/// One entry of an agent's MAPF path, in integer timesteps (the JSON convention).
struct MapfPathEntry {
  track::GridCell cell;
  /// The timestep the agent arrives at the cell (0 for the start).
  std::int64_t t_in = 0;
  /// The last timestep it is there (it is at the next cell at t_out + 1);
  /// nullopt for the last entry: it stays at its goal.
  std::optional<std::int64_t> t_out;
};

/**
 * One request per scenario agent (robot id = the agent's index, priority 1,
 * released at 0), the MAPF instance every solver of this mode plans.
 *
 * @param map the grid
 * @param agents the scenario's agents
 * @return the requests, in agent order
 * @throw std::invalid_argument when an agent's start or goal is not a passable cell
 */
std::vector<Request> mapfRequests(const track::MovingAiMap& map,
                                  const std::vector<track::ScenarioAgent>& agents);

/**
 * Converts an itinerary planned in MAPF mode into the JSON convention: one
 * entry per visit, t_in = the timestep of arrival (the window [t − 0.5, ...]
 * starts half a step before it; 0 for the first visit), t_out = the last
 * timestep at the cell (the window ends at t_out + 0.5), the last t_out null.
 *
 * @param map the grid the itinerary was planned on
 * @param itinerary visits on that grid's stations, times on the MAPF grid
 * @return the path entries
 * @throw std::invalid_argument when a time is not on the half-step grid
 *        (the itinerary was not planned in MAPF mode) or a station is unknown
 */
std::vector<MapfPathEntry> toMapfPath(const track::MovingAiMap& map,
                                      const timing::Itinerary& itinerary);

/// Options of solveMapf().
struct MapfOptions {
  double time_limit_s = 60.0;   ///< wall clock for the whole solve
  /// Restarts of the fleet planner after failures (within the time limit).
  std::size_t max_restarts = 100;
  const std::atomic<bool>* interrupt_flag = nullptr;
  /// Classic prioritized MAPF (Lazy) by default; Held keeps unplanned agents
  /// as obstacles at their starts, as the rail fleet does.
  UnplannedStarts unplanned_starts = UnplannedStarts::Lazy;
  /// Seconds for PlanImprover after the first solution (within time_limit_s);
  /// 0 returns the first solution.
  double improve_time_s = 0.0;
  std::uint64_t seed = 1;  ///< the improver's (and the restarts') seed
  std::size_t neighbourhood_size = 8;  ///< agents the improver re-plans together
  std::size_t improve_iterations = 0;  ///< the improver's max_iterations (0: only the budget)
  /// The improver's priority-order moves (ImproverOptions::order_moves). Off
  /// in MAPF mode: on the dev maps and the single-lane ring they kept no
  /// neighbourhood and cost a third more time per iteration
  /// (docs/plan_improver.md).
  bool order_moves = false;
  /// The first solution's order (priorityOrder()): shortest first halves the
  /// excess over the sum of shortest paths of the id order on the dev maps
  /// (docs/plan_improver.md).
  OrderRule order_rule = OrderRule::ShortestFirst;
};

/**
 * The anytime improver's options for a MAPF plan, as both MAPF entry points
 * (solveMapf, solveMapfWith) use them: the improvement budget cut to what is
 * left of the overall time limit, the seed, neighbourhood size, iteration
 * cap and interrupt of `options`; order moves as asked; the delayed robot
 * first (it pays on MAPF grids).
 * @param options the MAPF options
 * @param first_runtime_s what the first solution took, s
 * @return the options; time_limit_s <= 0 means no time is left to improve
 */
ImproverOptions mapfImproverOptions(const MapfOptions& options, double first_runtime_s);

/// One agent of a MAPF solution.
struct MapfAgentResult {
  std::size_t id = 0;          ///< index in the scenario (0-based)
  track::GridCell start;
  track::GridCell goal;
  PlanStatus status = PlanStatus::NoPath;
  std::vector<MapfPathEntry> path;  ///< on failure: standing at the start
  std::int64_t arrival = -1;        ///< timestep it reaches its goal for good; -1 on failure
  std::int64_t shortest = -1;       ///< 4-connected shortest path length alone; -1 when none
};

/// A MAPF instance's solution and the field's figures.
struct MapfResult {
  bool solved = false;             ///< every agent has a path
  std::size_t failures = 0;
  std::int64_t soc = 0;            ///< Σ arrival timesteps (over the agents that succeeded)
  std::int64_t makespan = 0;       ///< max arrival timestep
  std::int64_t sum_of_shortest = 0;  ///< Σ individual shortest path lengths (all agents)
  double runtime_s = 0.0;
  std::size_t attempts = 0;
  std::vector<MapfAgentResult> agents;
  std::vector<timing::Itinerary> itineraries;  ///< one per agent, for validation::validate()
  /// The first solution's soc, failures and time (before the improver; equal
  /// to soc, failures and runtime_s when it did not run).
  std::int64_t first_soc = 0;
  std::size_t first_failures = 0;
  double first_runtime_s = 0.0;
  ImprovementStats improvement;  ///< what the improver did (iterations 0 when it did not run)

  /// soc / Σ individual shortest paths (1 when both are 0).
  double socRatio() const;
};

/**
 * Solves a MAPF instance with prioritized time-window planning in MAPF mode
 * (agents all of one priority, ordered by MapfOptions::order_rule with ties
 * in scenario order, with the FleetPlanner's failure policy and restarts),
 * then, for MapfOptions::improve_time_s, the PlanImprover.
 *
 * @param map the grid (its track; cell_m = 1 is usual)
 * @param agents the scenario's agents
 * @param options time limit and restarts
 * @return the solution
 * @throw std::invalid_argument when an agent's start or goal is not a
 *        passable cell, or two agents share a start
 */
MapfResult solveMapf(const track::MovingAiMap& map, const std::vector<track::ScenarioAgent>& agents,
                     const MapfOptions& options = {});

}  // namespace rail_planner::planning
