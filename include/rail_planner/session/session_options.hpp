#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/localization/rail_localizer.hpp"
#include "rail_planner/track/session_settings.hpp"
#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::session {

/**
 * How a FleetSession runs its coordinator: the rolling horizon and its roll
 * period, the execution monitor's tolerances, the budget of one call and the
 * planner's limits. From the workshop file's optional `session:` section
 * (sessionOptions()) and the command line (`--horizon`, `--late-tolerance`,
 * `--ahead-tolerance`, `--call-deadline`).
 */
struct SessionOptions {
  /// Rolling-horizon window (CoordinatorOptions::horizon_s), s > 0; +inf: whole plans.
  double horizon_s = common::kInfiniteTime;
  /// How often tick() rolls the window on, s; 0: horizon_s / 2. Must be
  /// below horizon_s (the window must not run out between rolls).
  double roll_period_s = 0.0;
  /// A robot reported more than this behind its windows (s > 0) is late:
  /// the session plays a late event (Coordinator::robotLate).
  double late_tolerance_s = 2.0;
  /// A robot reported more than this ahead of its windows (s > 0) is ahead:
  /// reported, so the front end holds it back (the coordinator takes no event).
  double ahead_tolerance_s = 2.0;
  /// Wall-clock budget of one call that coordinates (an event, a roll, a
  /// late report), s > 0; +inf: none. Past it the planner searches end and
  /// the call finishes with waits and holds (SessionStatus::DeadlineExceeded).
  double call_deadline_s = common::kInfiniteTime;
  /// Wall-clock limit of one planner search, s > 0; +inf: none.
  double planner_time_limit_s = common::kInfiniteTime;
  /// Expansion cap of one planner search (0: none).
  std::size_t planner_max_expansions = 0;
  /// CoordinatorOptions::bound_replanning_by_delay_waiting (off for reports
  /// that show both strategies' figures, as `rail_planner plan` does).
  bool bound_replanning_by_delay_waiting = true;
  /// CoordinatorOptions::verify_whole_fleet.
  bool verify_whole_fleet = false;
  /// Wall clock for the anytime improver (planning::PlanImprover) on the
  /// first coordination's plan (start()), s >= 0; 0: none (the default, so
  /// that a node's start answers at once). Whole plans only (no horizon_s).
  /// The improved plan is validated and adopted as seed() adopts a plan;
  /// when it is no cheaper or not valid, the coordinator's plan stays.
  double initial_improve_s = 0.0;
  /// The rail localizers of reportFix().
  localization::RailLocalizerOptions localizer;

  /// @return the roll period in force: roll_period_s, or horizon_s / 2 when
  ///         it is 0 (+inf without a horizon)
  double rollPeriod() const;

  /// @return every value out of range, as "key: message" (empty when usable)
  std::vector<std::string> problems() const;

  /// @return the coordinator's options (its interrupt flag is the session's business)
  coordination::CoordinatorOptions coordinatorOptions() const;
};

/**
 * Applies a workshop file's `session:` settings over `defaults`: each value
 * the file gives replaces the default (horizon_s, roll_period_s,
 * late_tolerance_s, ahead_tolerance_s, call_deadline_s, planner_time_limit_s).
 *
 * @param settings the parsed section (track::WorkshopConfig::session)
 * @param defaults the options the file does not set
 * @return the options; not checked (see SessionOptions::problems())
 */
SessionOptions applySettings(const track::SessionSettings& settings, SessionOptions defaults = {});

/**
 * The session options of a workshop: `defaults`, then its `session:`
 * section, then `overrides` (what the command line sets: `--horizon`,
 * `--late-tolerance`, ...), checked together.
 *
 * @param config the workshop (its file name and the lines of its
 *        `session:` keys go into the errors)
 * @param defaults the options neither the file nor the overrides set
 * @param overrides values that replace the file's (their line_of is unused)
 * @return the options
 * @throw common::ConfigError naming the file and every key out of range,
 *        e.g. "workshop.yaml:14: session.roll_period_s: must be below
 *        horizon_s (20), or the window runs out between rolls; got 30"; a
 *        value from `overrides` has no line and says "(set on the command line)"
 */
SessionOptions sessionOptions(const track::WorkshopConfig& config, SessionOptions defaults = {},
                              const track::SessionSettings& overrides = {});

}  // namespace rail_planner::session
