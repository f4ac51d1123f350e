#pragma once

#include <optional>
#include <string>

#include "rail_planner/coordination/coordinator.hpp"
#include "rail_planner/localization/rail_localizer.hpp"
#include "rail_planner/planning/plan_improver.hpp"
#include "rail_planner/session/execution_monitor.hpp"

namespace rail_planner::session {

/// How a session call ended (an outcome, never an exception).
enum class SessionStatus {
  Ok,                ///< done: the event applied, the roll made (or not due), the report assessed
  OutOfOrder,        ///< its time is before the last event's: nothing changed
  Rejected,          ///< the input is unusable (unknown robot or station, NaN, robot not
                     ///< underway, ...): nothing changed; the message says why
  DeadlineExceeded,  ///< applied, but the call ran past its budget: the searches were cut
                     ///< short and robots without a plan wait or hold (conflict-free)
  Interrupted        ///< applied, but interrupt() cut the searches short (as DeadlineExceeded)
};

/// "ok", "out_of_order", "rejected", "deadline_exceeded", "interrupted".
const char* toString(SessionStatus status);

/// What one session call did.
struct SessionResult {
  SessionStatus status = SessionStatus::Ok;
  std::string message;  ///< why, for anything but Ok
  /// What the coordinator changed (robots not listed keep their itineraries
  /// bit for bit); empty when it was not called.
  coordination::EventResult event;
  bool coordinated = false;  ///< the coordinator took an event or a roll
  /// Position reports: the execution monitor's finding.
  std::optional<ExecutionCheck> check;
  /// A late report: the event it became.
  std::optional<LateEvent> late;
  /// reportFix(): what the rail localizer did with the fix.
  std::optional<localization::FixUpdate> fix;

  /// Whether it took effect (Ok, DeadlineExceeded, Interrupted).
  bool applied() const {
    return status == SessionStatus::Ok || status == SessionStatus::DeadlineExceeded ||
           status == SessionStatus::Interrupted;
  }
  explicit operator bool() const { return applied(); }
};

/// What FleetSession::start() did.
struct StartResult {
  SessionStatus status = SessionStatus::Ok;
  std::string message;
  coordination::CoordinationReport report;  ///< before / after, conflicts, decisions
  /// SessionOptions::initial_improve_s > 0: the improver on the
  /// coordinator's plan (first and final Σ arrival); the session holds the
  /// improved plan when `improved` (report.after stays the coordinator's).
  planning::ImprovementStats improvement;
  bool improved = false;

  bool applied() const {
    return status == SessionStatus::Ok || status == SessionStatus::DeadlineExceeded ||
           status == SessionStatus::Interrupted;
  }
  explicit operator bool() const { return applied(); }
};

}  // namespace rail_planner::session
