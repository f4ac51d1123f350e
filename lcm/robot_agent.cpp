// A simulated robot on LCM: reservations in, states and TDOA cycles out.
#include "robot_agent.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <utility>

#include "lcm_channels.hpp"
#include "lcm_conversions.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner_adapters/wire_codes.hpp"

namespace rail_planner_lcm {
namespace {

namespace wire = rail_planner_adapters::wire;
using rail_planner::common::kInfiniteTime;

const rail_planner::track::RobotSpec& specOf(const rail_planner::track::WorkshopConfig& workshop,
                                             rail_planner::common::RobotId robot) {
  for (const auto& spec : workshop.fleet) {
    if (spec.id == robot) return spec;
  }
  throw std::invalid_argument("[RobotAgent] robot " + std::to_string(robot) + " is not in the fleet of " +
                              workshop.name);
}

rail_planner::common::StationIndex homeOf(const rail_planner::track::WorkshopConfig& workshop,
                                          rail_planner::common::RobotId robot) {
  return workshop.track.indexOf(specOf(workshop, robot).home);
}

void checkNonNegative(const std::optional<double>& value, const char* what) {
  if (value && !(std::isfinite(*value) && *value >= 0.0)) {
    throw std::invalid_argument(std::string("[RobotAgent] ") + what + " must be finite and >= 0");
  }
}

/// The station zones a reported body reaches into (centre ± L_a / 2 against
/// zones of L_n centred on the stations); nullopt for a report without a position.
std::optional<std::set<rail_planner::common::StationIndex>> zonesOf(const rail_planner_adapters::RobotReport& r,
                                                                    const rail_planner::track::WorkshopConfig& w) {
  using Kind = rail_planner_adapters::RailPosition::Kind;
  if (r.position.kind == Kind::AtStation) return std::set<rail_planner::common::StationIndex>{r.position.station};
  if (r.position.kind != Kind::OnSegment) return std::nullopt;
  std::set<rail_planner::common::StationIndex> zones;
  const double half_body = 0.5 * w.kinematics.robot_length_m;
  const double half_zone = 0.5 * w.kinematics.station_zone_m;
  const double length = w.track.segment(r.position.segment).length_m;
  if (r.position.offset_m - half_body < half_zone) zones.insert(r.position.from);
  if (r.position.offset_m + half_body > length - half_zone) zones.insert(r.position.to);
  return zones;
}

/// Times the robot compares that are this close are the same (LCM keeps microseconds).
constexpr double kSameTimeS = 1e-3;

/// The earliest time a reservation names, in whole seconds since the Unix epoch (0 at the least).
double earliestSeconds(const reservation_t& msg) {
  std::int64_t earliest = msg.utime;
  for (const auto& visit : msg.visits) earliest = std::min(earliest, visit.t_in_utime);
  return std::max(0.0, std::floor(static_cast<double>(earliest) * 1e-6));
}

}  // namespace

RobotAgent::RobotAgent(const rail_planner::track::WorkshopConfig& workshop, RobotAgentOptions options,
                       lcm::LCM& lcm, Clock clock)
    : workshop_(&workshop),
      options_(std::move(options)),
      lcm_(&lcm),
      clock_(std::move(clock)),
      epoch_unix_s_(std::floor(clock_())),
      model_(workshop.track, workshop.kinematics, homeOf(workshop, options_.robot), planNow(), options_.motion) {
  if (!(std::isfinite(options_.state_rate_hz) && options_.state_rate_hz > 0.0)) {
    throw std::invalid_argument("[RobotAgent] the state rate must be finite and > 0");
  }
  if (!(std::isfinite(options_.tdoa_rate_hz) && options_.tdoa_rate_hz >= 0.0)) {
    throw std::invalid_argument("[RobotAgent] the TDOA rate must be finite and >= 0");
  }
  checkNonNegative(options_.fault_at_s, "the fault time");
  checkNonNegative(options_.fault_after_departure_s, "the fault time after departure");
  if (options_.fault_at_s && options_.fault_after_departure_s) {
    throw std::invalid_argument("[RobotAgent] a fault time after the first reservation or after departure, not both");
  }
  checkNonNegative(options_.repair_after_s, "the repair time");
  checkNonNegative(options_.delay_after_departure_s, "the delay time after departure");
  if (options_.delay_after_departure_s && !(std::isfinite(options_.delay_for_s) && options_.delay_for_s > 0.0)) {
    throw std::invalid_argument("[RobotAgent] a delay must last a finite time > 0");
  }
  if (!(std::isfinite(options_.stale_after_s) && options_.stale_after_s > 0.0)) {
    throw std::invalid_argument("[RobotAgent] the stale age must be finite and > 0");
  }
  if (options_.tdoa_rate_hz > 0.0) {
    tag_.emplace(options_.anchors, options_.uwb_sigma_m, options_.tag_height_m,
                 options_.motion.seed ^ 0x9e3779b97f4a7c15ULL);
  }
  next_state_ = next_tdoa_ = model_.time();
  lcm.subscribe(reservationChannel(options_.robot), &RobotAgent::onReservation, this);
  if (options_.follow_pass_order) lcm.subscribe(kRobotStateChannel, &RobotAgent::onState, this);
}

void RobotAgent::drop(const std::string& why) {
  ++dropped_;
  std::cerr << "[robot " << options_.robot << "] reservation dropped: " << why << "\n";
}

void RobotAgent::onReservation(const lcm::ReceiveBuffer* /*buffer*/, const std::string& /*channel*/,
                               const reservation_t* msg) {
  if (msg->robot_id != options_.robot) {
    drop("it is for robot " + std::to_string(msg->robot_id));
    return;
  }
  const auto plan = ownClock(*msg);
  if (!plan) {
    drop(plan.error());
    return;
  }
  const auto plan_id = static_cast<std::int64_t>(plan->plan_id);
  if (plan_id_ && plan_id == *plan_id_) return;  // the same plan again (republished with the others)
  if (plan_id_ && plan_id < *plan_id_) {
    drop("plan " + std::to_string(plan_id) + " is older than plan " + std::to_string(*plan_id_) + " it drives");
    return;
  }
  const rail_planner::timing::Itinerary& itinerary = plan->itinerary;
  const double now = std::max(planNow(), model_.time());
  if (const auto refused = model_.setReservation(itinerary, now)) {
    if (refused_id_ == plan_id) {  // the same plan again: warned already
      ++dropped_;
      return;
    }
    refused_id_ = plan_id;
    drop("plan " + std::to_string(plan_id) + ": " + *refused);
    return;
  }
  plan_id_ = plan_id;
  pass_after_ = plan->pass_after;
  if (!pass_after_.empty()) pass_after_.resize(itinerary.visits.size());
  waiting_for_.clear();
  ++taken_;
  if (!first_plan_at_) first_plan_at_ = now;
  if (!departs_at_ && itinerary.visits.size() > 1) {
    // Its centre starts to move t_0 before its rear leaves the first zone.
    const rail_planner::timing::WindowModel model(workshop_->kinematics);
    departs_at_ = std::max(now, itinerary.visits.front().t_out - model.startExit());
  }
  // Late against the new plan too: the planner knows that delay already (it
  // planned from our last report); report again only when it grows by
  // another tolerance, not once per plan (that would replan in a loop).
  const auto s = model_.state();
  was_late_ = s.late;
  late_reported_s_ = s.late ? s.delay_s : 0.0;
  std::cerr << "[robot " << options_.robot << "] drives plan " << plan_id << " (" << itinerary.visits.size()
            << " visits)\n";
}

rail_planner_adapters::Expected<rail_planner_adapters::ReservedPlan> RobotAgent::ownClock(
    const reservation_t& msg) const {
  // Read it with an epoch no later than its earliest time, then move it to our clock.
  const double msg_epoch = std::min(epoch_unix_s_, earliestSeconds(msg));
  auto converted = fromLcm(msg, workshop_->track, msg_epoch);
  if (!converted) return converted;
  rail_planner_adapters::ReservedPlan plan = std::move(converted).value();
  rail_planner::timing::Itinerary& itinerary = plan.itinerary;
  const double shift = msg_epoch - epoch_unix_s_;
  const auto move = [shift](double t) { return std::isinf(t) ? t : t + shift; };
  for (auto& visit : itinerary.visits) {
    visit.t_in = move(visit.t_in);
    visit.t_out = move(visit.t_out);
  }
  itinerary.departure = move(itinerary.departure);
  itinerary.arrival = move(itinerary.arrival);
  return plan;
}

void RobotAgent::onState(const lcm::ReceiveBuffer* /*buffer*/, const std::string& /*channel*/,
                         const robot_state_t* msg) {
  if (msg->robot_id == options_.robot) return;  // our own
  const double msg_epoch = std::min(epoch_unix_s_, std::max(0.0, std::floor(static_cast<double>(msg->utime) * 1e-6)));
  const auto report = fromLcm(*msg, workshop_->track, msg_epoch);
  if (!report) return;  // the planner warns about bad states; a robot only needs good ones
  const double t = report->time + (msg_epoch - epoch_unix_s_);
  Peer& peer = peers_[report->robot];
  if (peer.heard && t < peer.last_heard) return;  // out of order
  if (!peer.heard) peer.first_heard = t;
  peer.heard = true;
  peer.last_heard = t;
  peer.faulted = report->condition == rail_planner_adapters::RobotCondition::Fault;
  const auto zones = zonesOf(*report, *workshop_);
  peer.placed = zones.has_value();
  if (!zones) return;  // driving into its plan's start: where, it does not say
  for (const auto station : peer.zones) {
    if (!zones->count(station)) peer.left_at[station] = t;
  }
  peer.zones = *zones;
}

void RobotAgent::onPeerReservation(const lcm::ReceiveBuffer* /*buffer*/, const std::string& /*channel*/,
                                   const reservation_t* msg) {
  const auto found = peers_.find(msg->robot_id);
  if (found == peers_.end() || msg->robot_id == options_.robot || msg->plan_id < found->second.plan_id) return;
  const auto plan = ownClock(*msg);
  if (!plan) return;  // its robot warns about it
  found->second.plan = plan->itinerary;
  found->second.plan_id = msg->plan_id;
}

bool RobotAgent::passClear(std::size_t k, double now, std::string& why) {
  const auto& itinerary = *model_.reservation();
  const auto station = itinerary.visits[k].station;
  const auto id = [&](rail_planner::common::StationIndex i) { return std::to_string(workshop_->track.station(i).id); };
  const std::string where = "station " + id(station) + " (visit " + std::to_string(k) + ")";
  for (const auto other : pass_after_[k]) {
    if (other == options_.robot) continue;
    const std::string who = "robot " + std::to_string(other);
    Peer& peer = peers_[other];
    if (!peer.heard) {
      why = where + ": no state of " + who + " heard yet";
      return false;
    }
    if (!peer.faulted && now - peer.last_heard > options_.stale_after_s) {
      why = where + ": the last state of " + who + " is stale (nothing heard for over " +
            std::to_string(options_.stale_after_s) + " s)";
      return false;
    }
    if (!peer.placed) {
      why = where + ": " + who + " does not say where it is";
      return false;
    }
    if (peer.zones.count(station)) {
      why = where + ": " + who + " is in its zone";
      return false;
    }
    if (!peer.plan) {
      why = where + ": the reservation of " + who + " is not heard yet";
      return false;
    }
    // Its visit of the station just before ours (by t_in), the one the planner ordered us after.
    const rail_planner::timing::Visit* before = nullptr;
    for (const auto& visit : peer.plan->visits) {
      if (visit.station == station && visit.t_in <= itinerary.visits[k].t_in + kSameTimeS &&
          (!before || visit.t_in >= before->t_in)) {
        before = &visit;
      }
    }
    if (!before) continue;  // its plan no longer passes the station before us, and it is not there
    if (std::isinf(before->t_out)) {
      why = where + ": " + who + " holds it until further notice";
      return false;
    }
    const auto left = peer.left_at.find(station);
    if (left != peer.left_at.end() && left->second >= before->t_out - kSameTimeS) continue;
    if (peer.first_heard > before->t_out) {  // we were not listening when it was to leave
      const std::string note = who + " at " + where;
      if (assumed_.insert(note).second) {
        std::cerr << "[robot " << options_.robot << "] pass order: " << who << " was heard first after it was to leave "
                  << where << "; it is outside the zone now, so taken as gone\n";
      }
      continue;
    }
    why = where + ": " + who + " has not passed it yet";
    return false;
  }
  return true;
}

void RobotAgent::followPassOrder(double now) {
  if (pass_after_.empty() || !model_.reservation()) {
    model_.holdBefore(std::nullopt);
    return;
  }
  for (const auto& after : pass_after_) {
    for (const auto other : after) {
      if (other == options_.robot) continue;
      Peer& peer = peers_[other];
      if (!peer.subscribed) {
        lcm_->subscribe(reservationChannel(other), &RobotAgent::onPeerReservation, this);
        peer.subscribed = true;
      }
    }
  }
  std::optional<std::size_t> line;
  std::string why;
  if (const auto next = model_.nextEntry()) {
    for (std::size_t k = *next; k < pass_after_.size(); ++k) {
      if (!pass_after_[k].empty() && !passClear(k, now, why)) {
        line = k;
        break;
      }
    }
  }
  model_.holdBefore(line);
  // Said when it stands at the line (a line far ahead stops nothing yet).
  if (!line || !model_.atStopLine()) {
    if (!waiting_for_.empty()) {
      std::cerr << "[robot " << options_.robot << "] pass order: drives on, no longer waiting before " << waiting_for_
                << "\n";
      waiting_for_.clear();
    }
    return;
  }
  if (why != waiting_for_) {
    if (waiting_for_.empty()) ++waits_;
    std::cerr << "[robot " << options_.robot << "] pass order: waits before " << why << "\n";
    waiting_for_ = why;
  }
}

void RobotAgent::publishState(int condition, double delay_s) {
  const auto s = model_.state();
  rail_planner_adapters::RobotReport report;
  report.robot = options_.robot;
  report.condition = condition == wire::kConditionFault     ? rail_planner_adapters::RobotCondition::Fault
                     : condition == wire::kConditionCleared ? rail_planner_adapters::RobotCondition::Cleared
                     : condition == wire::kConditionLate    ? rail_planner_adapters::RobotCondition::Late
                                                            : rail_planner_adapters::RobotCondition::Ok;
  if (!s.on_route && condition == wire::kConditionOk) {
    // Driving into the station its plan starts at: the planner places it by
    // that plan (a segment off the plan's route would be refused).
    report.position.kind = rail_planner_adapters::RailPosition::Kind::Unknown;
  } else if (s.station != rail_planner::common::kNoStation) {
    report.position.kind = rail_planner_adapters::RailPosition::Kind::AtStation;
    report.position.station = s.station;
  } else {
    report.position.kind = rail_planner_adapters::RailPosition::Kind::OnSegment;
    report.position.segment = s.segment;
    report.position.from = s.from;
    report.position.to = s.to;
    report.position.offset_m = s.offset_m;
  }
  report.speed_mps = s.speed_mps;
  report.delay_s = condition == wire::kConditionLate ? delay_s : 0.0;
  report.time = s.time;
  const auto msg = toLcm(report, workshop_->track, epoch_unix_s_);
  if (!msg) {
    std::cerr << "[robot " << options_.robot << "] state not sent: " << msg.error() << "\n";
    return;
  }
  lcm_->publish(kRobotStateChannel, &*msg);
}

void RobotAgent::publishTdoa() {
  rail_planner_adapters::RobotTdoaCycle cycle;
  cycle.robot = options_.robot;
  cycle.time = model_.time();
  cycle.measurement = tag_->measure(model_.state().point_m);
  const auto msg = toLcm(cycle, tag_->anchors(), epoch_unix_s_);
  if (!msg) {
    std::cerr << "[robot " << options_.robot << "] TDOA cycle not sent: " << msg.error() << "\n";
    return;
  }
  lcm_->publish(kTdoaChannel, &*msg);
}

double RobotAgent::step() {
  const double now = std::max(planNow(), model_.time());
  double due = kInfiniteTime;  // the next fault or repair
  std::optional<double> fault_due;
  if (first_plan_at_ && options_.fault_at_s) fault_due = *first_plan_at_ + *options_.fault_at_s;
  if (departs_at_ && options_.fault_after_departure_s) fault_due = *departs_at_ + *options_.fault_after_departure_s;
  if (fault_due && !faulted_at_) {
    const double at = *fault_due;
    if (now >= at) {
      model_.fault(now);
      faulted_at_ = now;
      publishState(wire::kConditionFault, 0.0);
      std::cerr << "[robot " << options_.robot << "] broke down\n";
    } else {
      due = at;
    }
  }
  if (faulted_at_ && !repaired_ && options_.repair_after_s) {
    const double at = *faulted_at_ + *options_.repair_after_s;
    if (now >= at) {
      model_.repair(now);
      repaired_ = true;
      publishState(wire::kConditionCleared, 0.0);
      next_state_ = now + 1.0 / options_.state_rate_hz;
      std::cerr << "[robot " << options_.robot << "] repaired\n";
    } else {
      due = std::min(due, at);
    }
  }
  if (departs_at_ && options_.delay_after_departure_s && !delayed_at_) {
    const double at = *departs_at_ + *options_.delay_after_departure_s;
    if (now >= at) {
      model_.delay(now, options_.delay_for_s);
      delayed_at_ = now;
      std::cerr << "[robot " << options_.robot << "] delayed for " << options_.delay_for_s << " s\n";
    } else {
      due = std::min(due, at);
    }
  }
  if (options_.follow_pass_order) followPassOrder(now);
  model_.advanceTo(now);
  if (model_.faulted()) return epoch_unix_s_ + due;  // silent until repaired

  if (now >= next_state_) {
    const auto s = model_.state();
    const double tolerance = options_.motion.late_tolerance_s;
    if (s.late && s.on_route && (!was_late_ || s.delay_s >= late_reported_s_ + tolerance)) {
      publishState(wire::kConditionLate, s.delay_s);
      late_reported_s_ = s.delay_s;
      std::cerr << "[robot " << options_.robot << "] late by " << s.delay_s << " s\n";
    } else {
      publishState(wire::kConditionOk, 0.0);
    }
    if (!s.late) late_reported_s_ = 0.0;
    was_late_ = s.late;
    next_state_ = std::max(next_state_ + 1.0 / options_.state_rate_hz, now);
  }
  double next = std::min(due, next_state_);
  if (tag_) {
    if (now >= next_tdoa_) {
      publishTdoa();
      next_tdoa_ = std::max(next_tdoa_ + 1.0 / options_.tdoa_rate_hz, now);
    }
    next = std::min(next, next_tdoa_);
  }
  return epoch_unix_s_ + next;
}

}  // namespace rail_planner_lcm
