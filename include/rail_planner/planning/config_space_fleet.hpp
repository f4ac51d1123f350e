#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rail_planner/planning/config_space_solver.hpp"
#include "rail_planner/planning/fleet_planner.hpp"
#include "rail_planner/planning/mapf_mode.hpp"
#include "rail_planner/planning/request.hpp"
#include "rail_planner/track/kinematics.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning {

/// Which solver plans a fleet or a MAPF instance (`--solver`).
enum class FleetSolver {
  Prioritized,  ///< FleetPlanner (time-window SIPP per robot, in priority order)
  Pibt,         ///< ConfigSpaceSolver with PIBT alone, then timed
  Lacam,        ///< ConfigSpaceSolver with LaCAM, then timed
  Auto          ///< prioritized first (half the time); if it leaves a robot unplanned, LaCAM on the whole instance
};

/**
 * @param solver a solver
 * @return "prioritized", "pibt", "lacam" or "auto"
 */
const char* toString(FleetSolver solver);
/**
 * @param name a solver's name, as toString() spells it
 * @return the solver; nullopt for any other name
 */
std::optional<FleetSolver> parseFleetSolver(const std::string& name);

/**
 * Plans a fleet in configuration space (ConfigSpaceSolver) and times the step
 * plan (timeStepPlan): a FleetPlan like FleetPlanner's, every robot standing
 * at its start from the epoch (the earliest release time, or 0 if later).
 * When the search ends without a plan every robot stays standing, with the
 * status (no_path when a goal cannot be reached, window_infeasible when no
 * plan exists or PIBT stalls, timeout, interrupted) and the search's message.
 *
 * @param map the track
 * @param kinematics the Table 1 parameters
 * @param requests one per robot: ids unique, starts distinct, goals distinct,
 *        no deadlines (the step search does not know time)
 * @param options algorithm, time limit, interrupt flag, seed
 * @param search when not null, receives the search's own result
 * @return the timed plan
 * @throw std::invalid_argument on duplicate ids, starts or goals, a station
 *        outside the map, a non-finite release time, a finite deadline, or
 *        invalid kinematics
 */
FleetPlan planFleetInConfigSpace(const track::TrackMap& map, const track::Kinematics& kinematics,
                                 const std::vector<Request>& requests, const ConfigSpaceOptions& options,
                                 ConfigSpaceResult* search = nullptr);

/**
 * Plans a fleet with the chosen solver. Auto: FleetPlanner with `options`
 * within half the time limit (all of it when a request has a deadline); if a
 * robot is left unplanned, no request has a deadline and the goals are
 * distinct, LaCAM on the whole instance within the time left, kept when it
 * plans everyone (the step search cannot keep the prioritized robots' timed
 * plans fixed, so it replans them too).
 *
 * @param planner the prioritized planner (its configuration gives map and kinematics)
 * @param requests one per robot
 * @param options limits (time limit, interrupt flag and seed are also the
 *        config-space solver's)
 * @param solver which solver
 * @return the plan
 * @throw std::invalid_argument as FleetPlanner::plan() or planFleetInConfigSpace()
 */
FleetPlan planFleetWith(FleetPlanner& planner, const std::vector<Request>& requests,
                        const FleetOptions& options, FleetSolver solver);

/**
 * solveMapf() with the chosen solver (MAPF mode: unit cells, one second per
 * step). Auto: prioritized within half the time limit, then LaCAM on the
 * whole instance within the time left when agents remain unplanned.
 *
 * @param map the grid
 * @param agents the scenario's agents (distinct starts and goals)
 * @param options time limit, restarts (prioritized), interrupt flag
 * @param solver which solver
 * @param seed the config-space solver's seed
 * @return the solution
 * @throw std::invalid_argument as solveMapf()
 */
MapfResult solveMapfWith(const track::MovingAiMap& map, const std::vector<track::ScenarioAgent>& agents,
                         const MapfOptions& options, FleetSolver solver, std::uint64_t seed = 1);

}  // namespace rail_planner::planning
