#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "rail_planner/common/types.hpp"
#include "rail_planner/sim/motion_model.hpp"
#include "rail_planner/sim/uwb_tag.hpp"
#include "rail_planner/track/workshop_config.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"
#include "rail_planner_adapters/reserved_plan.hpp"
#include "rail_planner_lcm/reservation_t.hpp"
#include "rail_planner_lcm/robot_state_t.hpp"

namespace rail_planner_lcm {

/// How a simulated robot behaves (rail_planner_robot's options).
struct RobotAgentOptions {
  rail_planner::common::RobotId robot = 0;  ///< its id in the workshop's fleet
  double state_rate_hz = 10.0;              ///< robot_state_t heartbeats per second, > 0
  double tdoa_rate_hz = 2.0;                ///< tdoa_cycle_t per second; 0: none
  rail_planner::sim::MotionOptions motion;  ///< speed noise, seed, late tolerance
  /// Breaks down this many seconds after its first reservation arrived (nullopt: never).
  std::optional<double> fault_at_s;
  /// Or: breaks down this many seconds after it first sets off (the planned
  /// departure of its first reservation that leaves its station), so that
  /// where it stops does not depend on when its tasks came (nullopt: never).
  std::optional<double> fault_after_departure_s;
  /// Repaired this many seconds after it broke down (nullopt: never).
  std::optional<double> repair_after_s;
  /// Made late: stopped where it is this many seconds after it first sets
  /// off (as fault_after_departure_s; nullopt: never) ...
  std::optional<double> delay_after_departure_s;
  /// ... for this many seconds (> 0 with delay_after_departure_s).
  double delay_for_s = 0.0;
  /// Honour the pass order (the visits' after_robots): its front enters a
  /// station only once every robot named there has left that station's
  /// zone. False only to show what happens without it.
  bool follow_pass_order = true;
  /// Another robot's last state older than this (s, > 0) is stale: it may
  /// be anywhere, so a robot that waits for it keeps waiting (a broken-down
  /// robot is silent, but stays where its FAULT said it stands).
  double stale_after_s = 1.0;
  rail_planner::uwb::AnchorTable anchors;  ///< its UWB anchors (ids as the planner's table)
  double uwb_sigma_m = 0.1;                ///< σ of each anchor's range noise
  double tag_height_m = 0.3;               ///< its tag's height (3-D anchors)
};

/**
 * A simulated robot on LCM: it takes its reservations from
 * RAIL_PLANNER_RESERVATION_<id>, drives them with sim::MotionModel on the
 * wall clock and publishes robot_state_t on RAIL_PLANNER_STATE (OK with its
 * position at the state rate; LATE when behind its windows beyond the late
 * tolerance, again each time the delay grew by another tolerance (also
 * across a new plan that does not absorb it); FAULT the
 * moment it breaks down, then nothing until CLEARED when repaired) and
 * simulated tdoa_cycle_t on RAIL_PLANNER_TDOA while it is not broken down.
 * While it drives into the station a new plan starts at (the coordinator
 * plans a moving robot from there), its OK states say LOCATION_UNKNOWN (the
 * planner places it by that plan: its segment is not on the plan's route).
 *
 * Reservation times are absolute (utime), so the robot needs no planner
 * epoch: each message is read with an epoch no later than its own earliest
 * time and then moved to the robot's clock (plan time 0 = when it started).
 * A reservation for another robot, one older than the plan it drives (by
 * plan_id), one that does not convert, and one whose route does not pass
 * where the robot is are dropped with a warning on stderr; it keeps driving.
 *
 * The pass order: before its front enters the zone of a visit's station,
 * every robot the visit names in after_robots must have left that zone. It
 * judges that from the others' robot_state_t on RAIL_PLANNER_STATE (the
 * zones their bodies reach into) and from their reservations (it listens to
 * the channel of each robot it was told to wait for): robot X has left
 * station S for this visit when its last state (fresh, or its FAULT while
 * broken down) has it outside S's zone, and it was seen leaving S no earlier
 * than its own planned t_out there on the visit that holds S just before
 * this robot's (a robot is never ahead of its plan), or X's plan no longer
 * passes S before this robot's visit. Until then its front stops at the
 * zone's edge (sim::MotionModel::holdBefore), it says why on stderr (once
 * per reason: no state yet, a stale state, its reservation unknown, still in
 * the zone, not passed yet), and it drives on when the reason is gone. A
 * robot it started hearing only after that planned t_out (it missed the
 * exit) counts as gone once its state has it outside the zone (said once).
 */
class RobotAgent {
 public:
  /// Seconds since the Unix epoch, now.
  using Clock = std::function<double()>;

  /**
   * Subscribes to its reservation channel on `lcm`.
   * @param workshop the track, kinematics and fleet (referenced; must outlive the agent)
   * @param options its options (the robot must be in the fleet)
   * @param lcm the LCM instance (referenced; the caller runs handle())
   * @param clock the wall clock (injectable for tests)
   * @throw std::invalid_argument on a robot that is not in the fleet, a rate
   *        that is not finite and > 0 (TDOA: >= 0), a fault or repair time
   *        that is not finite and >= 0, or bad motion or UWB options
   */
  RobotAgent(const rail_planner::track::WorkshopConfig& workshop, RobotAgentOptions options, lcm::LCM& lcm,
             Clock clock);

  /**
   * Drives to the clock's now, breaks down or is repaired when due, and
   * publishes what is due (call it at least at the state rate).
   * @return the time of the next publication, seconds since the Unix epoch
   */
  double step();

  /// @return the motion state at the last step
  rail_planner::sim::MotionState state() const { return model_.state(); }
  /// @return the plan id it drives (nullopt before its first reservation)
  std::optional<std::int64_t> planId() const { return plan_id_; }
  /// @return reservations taken, and dropped (with a warning) so far
  int reservationsTaken() const { return taken_; }
  int reservationsDropped() const { return dropped_; }

  /// @return the visit its front waits before for the pass order (nullopt: none)
  std::optional<std::size_t> waitingBefore() const { return model_.heldBefore(); }
  /// @return how many times it had to stop for the pass order so far
  int passOrderWaits() const { return waits_; }

  /// The LCM handler of its reservation channel.
  void onReservation(const lcm::ReceiveBuffer* buffer, const std::string& channel, const reservation_t* msg);
  /// The LCM handler of the others' states (the pass order).
  void onState(const lcm::ReceiveBuffer* buffer, const std::string& channel, const robot_state_t* msg);
  /// The LCM handler of the reservations of the robots it waits for.
  void onPeerReservation(const lcm::ReceiveBuffer* buffer, const std::string& channel, const reservation_t* msg);

 private:
  double planNow() const { return clock_() - epoch_unix_s_; }
  void drop(const std::string& why);
  void publishState(int condition, double delay_s);
  void publishTdoa();
  /// The reservation in the robot's clock (plan time 0 = when it started), or why not.
  rail_planner_adapters::Expected<rail_planner_adapters::ReservedPlan> ownClock(const reservation_t& msg) const;
  /// Sets the stop line of the pass order for now and subscribes to the
  /// reservations of the robots it names.
  void followPassOrder(double now);
  /// Whether every robot visit k names has left its station; else why not.
  bool passClear(std::size_t k, double now, std::string& why);

  /// What it knows of another robot.
  struct Peer {
    std::optional<rail_planner::timing::Itinerary> plan;  ///< its latest reservation (our clock)
    std::int64_t plan_id = -1;
    bool subscribed = false;    ///< to its reservation channel
    double first_heard = 0.0;   ///< plan time of its first state
    double last_heard = 0.0;    ///< and of its last (our clock)
    bool heard = false;
    bool faulted = false;       ///< its last state said FAULT
    bool placed = false;        ///< its last state stated a position
    std::set<rail_planner::common::StationIndex> zones;            ///< its body reaches into, last known
    std::map<rail_planner::common::StationIndex, double> left_at;  ///< when it was last seen leaving each zone
  };

  const rail_planner::track::WorkshopConfig* workshop_;
  RobotAgentOptions options_;
  lcm::LCM* lcm_;
  Clock clock_;
  double epoch_unix_s_;  ///< plan time 0 of the robot's clock: when it started, whole seconds
  rail_planner::sim::MotionModel model_;
  std::optional<rail_planner::sim::UwbTag> tag_;

  std::optional<std::int64_t> plan_id_;
  std::optional<std::int64_t> refused_id_;  ///< the last plan it could not take (warned once)
  std::optional<double> first_plan_at_;      ///< plan time its first reservation arrived
  std::optional<double> departs_at_;         ///< plan time it first sets off (its first moving reservation)
  std::optional<double> faulted_at_;
  bool repaired_ = false;
  bool was_late_ = false;
  double late_reported_s_ = 0.0;             ///< the delay of the last LATE it published
  double next_state_ = 0.0;                  ///< plan times of the next publications
  double next_tdoa_ = 0.0;
  int taken_ = 0;
  int dropped_ = 0;

  std::optional<double> delayed_at_;
  std::vector<std::vector<rail_planner::common::RobotId>> pass_after_;  ///< of the plan it drives
  std::map<rail_planner::common::RobotId, Peer> peers_;
  std::string waiting_for_;        ///< the last reason it said it waits (empty: not waiting)
  std::set<std::string> assumed_;  ///< the "missed its exit" notes said already
  int waits_ = 0;
};

}  // namespace rail_planner_lcm
