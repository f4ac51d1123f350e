#pragma once
// One simulation run: the state of the fleet, the dispatcher and the session
// between events, and what each event does (see sim::Simulator).

#include <chrono>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "rail_planner/session/fleet_session.hpp"
#include "rail_planner/sim/event_queue.hpp"
#include "rail_planner/sim/fault_model.hpp"
#include "rail_planner/sim/motion_model.hpp"
#include "rail_planner/sim/safety_checker.hpp"
#include "rail_planner/sim/simulator.hpp"
#include "rail_planner/sim/trace_writer.hpp"
#include "rail_planner/tasks/dispatcher.hpp"
#include "rail_planner/timing/pass_order.hpp"

namespace rail_planner::sim::internal {

class SimRun {
 public:
  SimRun(const SimScenario& scenario, const SimulatorOptions& options);
  SimResult run();

 private:
  enum class Phase { Idle, ToDepot, Loading, ToWorkstation, Unloading, Relocating };
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  struct Bot {
    tasks::DeliveryRobot spec;
    std::unique_ptr<MotionModel> model;
    Phase phase = Phase::Idle;
    common::StationIndex goal = common::kNoStation;  ///< of the leg it is on (or waits to start)
    bool leg_issued = true;
    std::size_t job = kNone;  ///< the dispatcher's delivery number it serves
    std::size_t key = kNone;  ///< the delivery it counts as (the original of a re-issue)
    common::StationIndex depot = common::kNoStation;
    common::StationIndex workstation = common::kNoStation;
    common::Time busy_until = -common::kInfiniteTime;  ///< end of its dwell
    bool faulted = false;
    /// Broken down: it stands where it stopped (its model stopped, on the
    /// plan it drove) until, repaired, the session plans it on from there
    /// (status Planned). Until then the session's plan for it ends with the
    /// last visit it had begun, and the closures hold where it really
    /// stands: a plan it cannot drive from its place (between stations, or
    /// in a zone it was leaving behind its plan).
    bool stopped = false;
    bool stopped_on_segment = false;  ///< of a breakdown between stations (for the metrics)
    common::Time locked_since = common::kInfiniteTime;
    double last_arc_m = 0.0;
    common::Duration pending_delay_s = 0.0;
    common::Time announced_at = -common::kInfiniteTime;  ///< its last announcement of its lag
    common::Duration announced_lag_s = 0.0;  ///< the lag it announced last (0: caught up since)
    /// The station zones its body is in (at its last sample), and when it last left each.
    std::set<common::StationIndex> zones;
    std::map<common::StationIndex, common::Time> left_at;
    bool holding = false;  ///< it stands at a pass-order stop line (counted)
    common::RobotId hold_behind = 0;  ///< the robot its stop line waits for
    /// When each plan it took started (for the window), and the plans that touch the window.
    std::vector<std::pair<common::Time, std::optional<timing::Itinerary>>> window_log;
  };

  // ---- setup
  void startFleet();
  void scheduleWork();
  // ---- events
  void onSample(common::Time t);
  void onNotifications(std::size_t first, common::Time t);
  void onFault(common::RobotId robot, common::Duration repair_after, common::Time t);
  void breakDown(Bot& b, common::Duration repair_after, common::Time t);
  void onRepair(common::RobotId robot, common::Time t);
  void onDelay(common::RobotId robot, common::Time t);
  void onRoll(common::Time t);
  // ---- a robot
  void stepRobot(Bot& b, common::Time t);
  bool atGoal(const Bot& b) const;
  bool issueLeg(Bot& b, common::Time t);
  void takeNextJob(Bot& b, common::Time t);
  void finishJob(Bot& b, common::Time t);
  void tryDelay(Bot& b, common::Time t);
  void account(Bot& b);
  void announceLag(Bot& b, common::Time t);
  // ---- the pass order (SimulatorOptions::pass_order)
  void trackZones(Bot& b, const TruePosition& where, common::Time t);
  void followPassOrder(Bot& b, common::Time t);
  /// Counts and traces a hold when b stands at its stop line and was not counted yet.
  void noteHeld(Bot& b, common::Time t);
  /// @return the robot ahead of b at visit k that has not left its zone yet (nullopt: clear)
  std::optional<std::size_t> aheadAt(const Bot& b, std::size_t bot_index, std::size_t k);
  // ---- the session and the dispatcher
  void took(const session::SessionResult& result, common::RobotId robot, common::Time t, double wall_ms,
            const char* what);
  void syncPlan(Bot& b, common::Time t);
  void dispatched(const tasks::Assignment& a, double wall_ms);
  void registerDeliveries(common::Time t);
  std::size_t keyOf(const tasks::PlannedDelivery& d) const;
  const tasks::RobotSchedule* scheduleOf(common::RobotId robot) const;
  void reissue(const tasks::PlannedDelivery& d, common::Time t);
  Bot& bot(common::RobotId robot) { return bots_[index_.at(robot)]; }
  void validatePlans();
  SimResult finish(double wall_s);

  const SimScenario& scenario_;
  const SimulatorOptions& options_;
  common::Time end_;
  /// How much later than now a leg is released (see issueLeg()).
  common::Duration leg_lead_s_ = 0.0;
  session::FleetSession session_;
  tasks::Dispatcher dispatcher_;
  FaultModel faults_;
  SafetyChecker safety_;
  TraceWriter trace_;
  EventQueue queue_;
  std::vector<Bot> bots_;
  std::map<common::RobotId, std::size_t> index_;
  std::vector<tasks::Notification> notifications_;  ///< every one to release, by release time
  std::int64_t next_notification_id_ = 1;

  std::size_t known_deliveries_ = 0;              ///< dispatcher delivery numbers registered
  std::map<std::size_t, common::Time> release_;   ///< key → release
  std::map<std::int64_t, std::size_t> reissued_;  ///< re-issued notification → the key it stands for
  std::set<std::size_t> superseded_;              ///< delivery numbers replaced by a re-issue
  std::map<std::size_t, common::RobotId> taken_;  ///< delivery number → the robot serving it
  std::set<std::size_t> done_;                    ///< keys delivered

  SimMetrics m_;
  std::vector<double> delivery_times_;
  std::vector<double> planning_ms_;
  std::vector<double> dispatch_ms_;
  std::vector<common::Time> completions_;
  std::vector<std::string> invalid_plans_;
  common::Time next_progress_ = 0.0;
  /// timing::stationPassOrder() of the session's plans (itinerary i: bots_[i]); stale when pass_order_dirty_.
  std::vector<std::vector<std::optional<timing::StationPredecessor>>> pass_order_;
  bool pass_order_dirty_ = true;
};

}  // namespace rail_planner::sim::internal
