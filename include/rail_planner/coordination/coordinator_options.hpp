#pragma once

// The settings of a Coordinator: planner limits, the interrupt flag, the
// replanning bound, whole-fleet verification and the rolling horizon.
// Included by coordinator.hpp.
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "rail_planner/common/types.hpp"

namespace rail_planner::coordination {

/// Settings of a Coordinator.
struct CoordinatorOptions {
  /// Planner time limit per call (the planner's own default: none).
  double planner_time_limit_s = common::kInfiniteTime;
  /// Planner expansion cap per call (0: none).
  std::size_t planner_max_expansions = 0;
  /// Goal tables the planner caches (0: the planner's default for the map).
  std::size_t goal_cache_capacity = 0;
  /// Polled by every planner search the coordinator runs
  /// (TimeWindowPlanner::Options::interrupt_flag). While it is raised the
  /// searches end at once (PlanStatus::Interrupted), so a call finishes with
  /// what needs no search: delay waiting on the robot's route, else a hold
  /// where it stands (the cascade queues the robots that meet it, as after
  /// any failed search). Not owned: it must outlive the coordinator and its
  /// copies. nullptr: none.
  const std::atomic<bool>* interrupt_flag = nullptr;
  /// Replanning searches only for routes that arrive no later than delay
  /// waiting (the planner's deadline = delay waiting's arrival): the decision
  /// is the same (the rule takes the earlier, ties the shorter), the search
  /// far smaller. The price: when delay waiting wins, replanning's figures are
  /// not known (reported as "no route arrives earlier"). Off for reports that
  /// show both figures (the `plan` command's Table 7).
  bool bound_replanning_by_delay_waiting = true;
  /// After every event, run the full ConflictDetector on the whole fleet into
  /// EventResult::conflicts_after (O(fleet); off for real-time use, where
  /// conflicts_after covers the changed robots only).
  bool verify_whole_fleet = false;
  /// Rolling-horizon resolution (windowed, as in WHCA* / RHCR): conflicts are
  /// resolved for what the plans come into up to horizonEnd() = the last
  /// advanceHorizon() time + horizon_s; each robot plans against the others'
  /// plans up to there and the free track beyond. The caller moves the window
  /// on with advanceHorizon(now), more often than horizon_s minus the notice
  /// a robot needs (the tests and the benchmark: every horizon_s / 2).
  /// Searches and the cascade of an event then scale with the window, not the
  /// plans' length; the price is that plans beyond the window may still
  /// conflict (they are resolved when the window reaches them) and arrivals
  /// are estimates. +inf (the default): whole plans are conflict-free after
  /// every call, and advanceHorizon() does nothing.
  double horizon_s = common::kInfiniteTime;
  /// The config-space fallback (issue 15): after a call, robots still held
  /// (no plan fits around the others) are planned jointly by the
  /// config-space solver (LaCAM), together with the robots standing in their
  /// way; every other robot keeps its plan bit for bit (see Coordinator).
  bool joint_fallback = true;
  /// Work budget of each config-space search of the fallback, in robot
  /// placements (planning::ConfigSpaceOptions::max_work: a search of n robots
  /// generates at most joint_max_work / n configurations). The primary limit:
  /// it ends a search at the same point on every run, so rolls, tests and
  /// figures repeat whatever the machine's load. 0: none. The default is
  /// about what 2 s of one core generates (the former wall-clock limit, on
  /// an idle machine; thread CPU time, Release): 10-20 robots on small
  /// lattices place about 13 million robots a second, 1,000 robots on the
  /// 20,000-station fabs about 6 million (plus the distance tables, which
  /// the budget does not count: one search per robot over the track).
  std::uint64_t joint_max_work = 16'000'000;
  /// Wall-clock limit of each config-space search of the fallback: only a
  /// safety net far above what the work budget takes (a search that reaches
  /// it ends where the machine's load says, and results no longer repeat).
  double joint_time_limit_s = 60.0;
  /// robotLate() (issue 15 item 4): besides the rule (the robots in conflict
  /// with the late plan wait or replan), the late robot's delay carried along
  /// the pass order of the plans (timing::retimeAlongPassOrder(): the robots
  /// behind it wait longer, nobody replans); the earlier by LateChoice's rule
  /// is taken. Off: the rule alone, as the paper does.
  bool follow_pass_order_on_late = true;
  /// The joint set grows by the robots whose plans the joint plan meets, up
  /// to this many searches per call; then the robots stay held.
  std::size_t joint_max_searches = 8;
};

}  // namespace rail_planner::coordination
