#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning {

/// How ConfigSpaceSolver::solve() ended (an outcome, not an error).
enum class ConfigSpaceStatus {
  Solved,       ///< every robot reaches its goal in the step plan
  NoSolution,   ///< proven: no sequence of legal steps gets everyone to the goals
                ///< (a goal unreachable, or the whole configuration space searched)
  StepLimit,    ///< PIBT alone (incomplete) reached its step limit short of the goals
  WorkLimit,    ///< the work budget (ConfigSpaceOptions::max_work) was spent first
  Timeout,      ///< the time limit was reached first
  Interrupted   ///< the interrupt flag was raised
};

/**
 * @param status a status
 * @return "solved", "no_solution", "step_limit", "work_limit", "timeout" or
 *         "interrupted"
 */
const char* toString(ConfigSpaceStatus status);

/// Which configuration-space search to run.
enum class ConfigSpaceAlgorithm {
  /// PIBT alone: one greedy step after the other (fast, incomplete: it can
  /// circle or stall where the track is a single lane).
  Pibt,
  /// LaCAM: a depth-first search over fleet configurations whose successors
  /// PIBT generates lazily under growing constraints; complete (finds a plan
  /// whenever one exists, given time; reports NoSolution when none exists).
  Lacam
};

/// Limits and the seed of ConfigSpaceSolver::solve().
///
/// Two limits: the work budget (max_work) ends a search at the same point on
/// every run and machine, whatever the load; the wall clock (time_limit_s)
/// does not, so where results must repeat (the coordinator's fallback, tests,
/// benchmarks) the budget should bind first and the clock only be a safety net.
struct ConfigSpaceOptions {
  ConfigSpaceAlgorithm algorithm = ConfigSpaceAlgorithm::Lacam;
  double time_limit_s = 10.0;                         ///< wall clock for the call
  /// The work budget, in robot placements: each configuration the generator
  /// (PIBT) builds costs the number of robots (its work grows with them), so
  /// a search of n robots stops with WorkLimit before its generator run that
  /// would take the work past max_work / n runs. Counted in
  /// ConfigSpaceResult::work; deterministic. 0: none.
  std::uint64_t max_work = 0;
  const std::atomic<bool>* interrupt_flag = nullptr;  ///< polled; true stops the search
  std::uint64_t seed = 1;                             ///< same seed, same plan
  /// Pibt only: steps before giving up with StepLimit (0: 4 × stations + 100).
  std::size_t max_steps = 0;
  /// PIBT's swap rule (LaCAM2, Okumura IJCAI 2023): a robot that meets
  /// another head-on in a single lane backs out, pulling it along, to the
  /// next branch where they pass. Without it LaCAM alone untangles lanes,
  /// far more slowly (fab20k, 1,000 robots: minutes instead of a second).
  bool swap = true;
  /// Shorten the plan found with removeReturns() (the first solution of
  /// LaCAM and PIBT's greedy steps hold many out-and-back moves).
  bool remove_returns = true;
};

/**
 * A plan in discrete steps: configurations[t][i] is robot i's station after
 * t steps (configurations[0] = the starts, the last = the goals). Between two
 * consecutive configurations each robot stays or moves to a neighbour.
 */
struct StepPlan {
  std::vector<std::vector<common::StationIndex>> configurations;

  /// @return the number of steps (configurations − 1; 0 when empty)
  std::size_t steps() const { return configurations.empty() ? 0 : configurations.size() - 1; }
  /**
   * @param robot a robot's index
   * @return its station in each configuration
   * @throw std::out_of_range on a robot index outside the plan
   */
  std::vector<common::StationIndex> path(std::size_t robot) const;
  /// @return Σ over robots of the step after which it stays at its goal for good
  std::size_t sumOfCosts() const;
};

/**
 * Shortens a step plan without touching anyone else's moves: where a robot
 * leaves a station and comes back to it with nobody there in between, it
 * stays instead (PIBT pushes robots out of the way and back). Keeps the step
 * rules; never lengthens a robot's route; drops trailing idle steps.
 *
 * @param plan a step plan keeping the step rules; changed in place
 * @param max_passes rounds (each removes returns that do not overlap in
 *        time; one removed can make another possible)
 * @return how many returns were removed
 */
std::size_t removeReturns(StepPlan& plan, std::size_t max_passes = 8);

/// The outcome of one solve.
struct ConfigSpaceResult {
  ConfigSpaceStatus status = ConfigSpaceStatus::NoSolution;
  StepPlan plan;               ///< on Solved; empty otherwise
  std::size_t nodes = 0;       ///< configurations generated (high-level nodes; PIBT: steps)
  std::size_t pibt_calls = 0;  ///< configuration generator runs
  std::uint64_t work = 0;      ///< pibt_calls × robots (the unit of ConfigSpaceOptions::max_work)
  double runtime_s = 0.0;
  std::string message;         ///< why, for anything but Solved

  explicit operator bool() const { return status == ConfigSpaceStatus::Solved; }
};

/**
 * A configuration-space solver for the track: PIBT (priority inheritance with
 * backtracking) inside LaCAM (a lazy search over fleet configurations).
 *
 * The step rules are the rail's, on the stations of the track graph (in MAPF
 * mode the grid cells): one robot per station after each step; no two robots
 * swap over one segment (head-on); a robot may follow another into the
 * station it leaves in the same step, but no closed ring of robots all
 * moving at once (a ring would need every one of them on open track at the
 * same instant, which the pass order of the timed plan cannot express).
 * Segment capacity holds trivially (one traversal per segment and step); the
 * timing (config_space_timing.hpp) keeps capacity and FIFO in continuous
 * time. Parked robots (the `parked` stations) hold their stations for the
 * whole plan: nobody passes them.
 *
 * PIBT: robots in priority order each take the free neighbour (or their
 * station) nearest their goal; one that wants a station where another stands
 * pushes it (the pushed robot inherits the priority and must move away, or
 * the pusher tries its next choice). LaCAM: each configuration keeps a queue
 * of constraints ("robot i goes to v") that it grows breadth-first one robot
 * at a time; each visit of a configuration takes the next constraint and lets
 * PIBT complete the rest, so a greedy step that fails is followed by the
 * others (Okumura, AAAI 2023). Priorities: robots not at their goal rise by
 * one per step (ties by initial distance).
 *
 * Deterministic for a seed. Not thread-safe; the map must outlive the solver.
 */
class ConfigSpaceSolver {
 public:
  /**
   * @param map the track (stations = vertices, segments = edges)
   * @param parked stations held by parked robots for the whole plan
   * @throw std::out_of_range on a parked station outside the map
   */
  explicit ConfigSpaceSolver(const track::TrackMap& map,
                             std::vector<common::StationIndex> parked = {});

  /**
   * Finds a step plan from the starts to the goals.
   * @param starts one station per robot, distinct
   * @param goals one station per robot, distinct
   * @param options algorithm, limits, seed
   * @return the step plan, or the status saying why there is none
   * @throw std::invalid_argument on different sizes, a station outside the map,
   *        shared starts or goals, or a start or goal on a parked station
   */
  ConfigSpaceResult solve(const std::vector<common::StationIndex>& starts,
                          const std::vector<common::StationIndex>& goals,
                          const ConfigSpaceOptions& options = {}) const;

  const track::TrackMap& map() const { return *map_; }

  /**
   * Closed track (e.g. a segment a faulted robot stands on): no robot drives
   * over these segments in any step. Stations are closed by passing them as
   * `parked` to the constructor. Replaces any set before.
   * @param segments segment indices
   * @throw std::out_of_range on a segment outside the map
   */
  void closeSegments(const std::vector<common::SegmentIndex>& segments);

 private:
  const track::TrackMap* map_;
  std::vector<std::uint8_t> parked_;  ///< per station: 1 when a parked robot holds it
  std::vector<std::uint8_t> closed_segments_;  ///< per segment: 1 when closed (empty: none)
};

}  // namespace rail_planner::planning
