#include "sim/internal/sim_run.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "rail_planner/session/session_options.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/validation/validator.hpp"

namespace rail_planner::sim::internal {

namespace {

using Clock = std::chrono::steady_clock;
/// A new plan's lag the robot announces at once (s).
constexpr double kLagToAnnounce_s = 0.5;
/// A delay whose lag is no more than this (s) is absorbed by the plan's wait (rounding).
constexpr double kAbsorbed_s = 1e-6;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

session::SessionOptions optionsFor(const SimScenario& scenario, const SimulatorOptions& options) {
  track::SessionSettings overrides;
  if (options.horizon_s) overrides.horizon_s = *options.horizon_s;
  if (options.late_tolerance_s) overrides.late_tolerance_s = *options.late_tolerance_s;
  return session::sessionOptions(scenario.workshop, {}, overrides);
}

tasks::DispatchOptions dispatchOptions(const SimulatorOptions& options) {
  tasks::DispatchOptions d;
  d.algorithm = options.dispatcher;
  d.travel_times = options.travel_times;
  d.time_budget_s = 1e7;  // the caps below bind, never the wall clock
  d.max_evaluations = options.dispatch_max_evaluations;
  d.max_rounds = options.dispatch_max_rounds;
  d.seed = options.seed;
  return d;
}

}  // namespace

SimRun::SimRun(const SimScenario& scenario, const SimulatorOptions& options)
    : scenario_(scenario),
      options_(options),
      end_(options.hours * 3600.0),
      session_(scenario.workshop, optionsFor(scenario, options)),
      dispatcher_(session_.map(), scenario.workshop.kinematics, scenario.delivery, dispatchOptions(options)),
      faults_(options.faults, options.seed),
      safety_(session_.map(), scenario.workshop.kinematics),
      trace_(options.trace) {
  // A parked robot's plan is continued: the station it stood at becomes a
  // visit of the new leg whose window ends at the release (its rear leaves
  // then), and the motion model leaves it as a pass, its centre setting off
  // pass/2 before (a turn's 4.1 s on the demo when it reverses). Released
  // now, it would be behind its plan at once, for the whole leg.
  const timing::WindowModel w(scenario.workshop.kinematics);
  leg_lead_s_ = 0.5 * std::max(w.straightPass(), w.turnPass());
}

// ------------------------------------------------------------------ setup --

void SimRun::startFleet() {
  std::vector<tasks::DeliveryRobot> robots = scenario_.delivery.robots;
  std::sort(robots.begin(), robots.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  std::vector<planning::Request> stand;
  SimRandom seeds(options_.seed ^ 0x5eed5eed5eedULL);
  for (const tasks::DeliveryRobot& r : robots) {
    planning::Request q;
    q.robot = r.id;
    q.priority = r.priority;
    q.start = q.goal = r.start;
    q.release_time = 0.0;
    q.name = r.name;
    stand.push_back(q);
    Bot b;
    b.spec = r;
    MotionOptions motion;
    motion.speed_noise = options_.speed_noise;
    motion.seed = seeds.seed();
    motion.late_tolerance_s = session_.options().late_tolerance_s;
    b.model = std::make_unique<MotionModel>(session_.map(), scenario_.workshop.kinematics, r.start, 0.0, motion);
    index_[r.id] = bots_.size();
    bots_.push_back(std::move(b));
  }
  const session::StartResult started = session_.start(stand);
  if (!started.applied()) throw std::invalid_argument("[Simulator] the session refused the fleet: " + started.message);
  for (Bot& b : bots_) syncPlan(b, 0.0);
  m_.robots = bots_.size();
}

void SimRun::scheduleWork() {
  notifications_ = scenario_.notifications;
  for (const tasks::Notification& n : notifications_) next_notification_id_ = std::max(next_notification_id_, n.id + 1);
  if (scenario_.rate_per_hour > 0.0) {
    std::vector<common::StationIndex> targets = scenario_.workstations;
    const track::TrackMap& map = session_.map();
    if (targets.empty()) {
      for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
        if (map.station(s).kind == track::StationKind::Workstation) targets.push_back(s);
      }
    }
    if (targets.empty()) throw std::invalid_argument("[Simulator] a notification stream needs workstations");
    SimRandom stream(options_.seed ^ 0x707015500ULL);
    const common::Time until = std::min(end_, options_.stream_until_s);
    const double mean_gap = 3600.0 / scenario_.rate_per_hour;
    for (common::Time t = stream.exponential(mean_gap); t < until; t += stream.exponential(mean_gap)) {
      tasks::Notification n;
      n.id = next_notification_id_++;
      n.workstation = targets[stream.index(targets.size())];
      n.material = scenario_.delivery.materials[stream.index(scenario_.delivery.materials.size())].name;
      n.quantity = 1 + static_cast<int>(stream.index(3));
      n.release_s = std::round(t * 1000.0) / 1000.0;
      notifications_.push_back(n);
    }
  }
  std::stable_sort(notifications_.begin(), notifications_.end(),
                   [](const auto& a, const auto& b) { return a.release_s < b.release_s; });
  next_notification_id_ = std::max<std::int64_t>(next_notification_id_, 1000000000);
  for (std::size_t i = 0; i < notifications_.size(); ++i) {
    const common::Time t = notifications_[i].release_s;
    if (t >= end_) break;
    if (i == 0 || t != notifications_[i - 1].release_s) queue_.schedule({std::max(0.0, t), EventKind::Notification, 0, i});
  }
  for (const Bot& b : bots_) {
    const common::Time fault = faults_.nextFault(b.spec.id, 0.0);
    if (fault < end_) queue_.schedule({fault, EventKind::Fault, b.spec.id, 0});
    const common::Time delay = faults_.nextDelay(b.spec.id, 0.0);
    if (delay < end_) queue_.schedule({delay, EventKind::Delay, b.spec.id, 0});
  }
  for (std::size_t i = 0; i < options_.faults.scripted.size(); ++i) {
    const ScriptedFault& f = options_.faults.scripted[i];
    if (index_.count(f.robot) == 0) throw std::invalid_argument("[Simulator] scripted fault of unknown robot " + std::to_string(f.robot));
    if (f.at < end_) queue_.schedule({f.at, EventKind::Fault, f.robot, i + 1});
  }
  if (std::isfinite(session_.options().horizon_s) && session_.nextRoll() < end_) {
    queue_.schedule({session_.nextRoll(), EventKind::Roll, 0, 0});
  }
  queue_.schedule({0.0, EventKind::Sample, 0, 0});
}

SimResult SimRun::run() {
  const auto wall_start = Clock::now();
  startFleet();
  scheduleWork();
  while (!queue_.empty() && queue_.nextTime() <= end_) {
    const SimEvent e = queue_.pop();
    switch (e.kind) {
      case EventKind::Sample: onSample(e.time); break;
      case EventKind::Notification: onNotifications(e.index, e.time); break;
      case EventKind::Roll: onRoll(e.time); break;
      case EventKind::Fault: {
        const common::Duration repair = e.index > 0 ? options_.faults.scripted[e.index - 1].repair_after_s
                                                    : faults_.repairDuration(e.robot);
        onFault(e.robot, repair, e.time);
        break;
      }
      case EventKind::Repair: onRepair(e.robot, e.time); break;
      case EventKind::Delay: onDelay(e.robot, e.time); break;
    }
  }
  return finish(std::chrono::duration<double>(Clock::now() - wall_start).count());
}

// ----------------------------------------------------------------- events --

void SimRun::onSample(common::Time t) {
  std::vector<TruePosition> positions;
  positions.reserve(bots_.size());
  for (Bot& b : bots_) {
    b.model->advanceTo(t);
    account(b);
    const MotionState s = b.model->state();
    positions.push_back({b.spec.id, s.station, s.segment, s.from, s.to, s.offset_m});
    trackZones(b, positions.back(), t);
  }
  for (const SafetyViolation& v : safety_.check(t, positions)) {
    trace_.write(TraceLine(t, "violation").add("kind", toString(v.kind))
                     .add("robots", std::vector<std::int64_t>(v.robots.begin(), v.robots.end()))
                     .add("station", static_cast<std::int64_t>(v.station == common::kNoStation ? -1 : session_.map().station(v.station).id))
                     .add("segment", static_cast<std::int64_t>(v.segment == common::kNoSegment ? -1 : static_cast<std::int64_t>(v.segment))));
  }
  const coordination::Coordinator& c = session_.coordinator();
  for (Bot& b : bots_) {
    if (b.faulted || c.status(b.spec.id) != coordination::RobotStatus::Planned) continue;
    const MotionState s = b.model->state();
    if (s.arrived || !s.on_route || !b.model->hasReservation()) continue;
    announceLag(b, t);
    const auto start = Clock::now();
    const session::SessionResult r = session_.reportPosition(b.spec.id, s.railPosition(session_.map()), t);
    if (r.late) {
      ++m_.late_events;
      trace_.write(TraceLine(t, "late").add("robot", b.spec.id)
                       .add("station", session_.map().station(r.late->where).id).add("delay_s", r.late->delay)
                       .add("mode", toString(s.mode)).add("arc_m", s.arc_length_m));
    }
    took(r, b.spec.id, t, msSince(start), nullptr);
    if (s.mode == MotionMode::Waiting && b.leg_issued && b.phase != Phase::Idle) m_.waiting_s += options_.sample_period_s;
  }
  for (Bot& b : bots_) stepRobot(b, t);
  for (Bot& b : bots_) {
    followPassOrder(b, t);
    if (b.holding) m_.pass_order_hold_s += options_.sample_period_s;
  }
  if (options_.progress && t >= next_progress_) {
    options_.progress(t, end_);
    next_progress_ = t + options_.progress_every_s;
  }
  if (t + options_.sample_period_s <= end_ + 1e-9) {
    queue_.schedule({std::min(end_, t + options_.sample_period_s), EventKind::Sample, 0, 0});
  }
}

void SimRun::onNotifications(std::size_t first, common::Time t) {
  std::vector<tasks::Notification> batch;
  for (std::size_t i = first; i < notifications_.size() && notifications_[i].release_s == notifications_[first].release_s; ++i) {
    batch.push_back(notifications_[i]);
    const auto& n = batch.back();
    trace_.write(TraceLine(t, "notification").add("id", n.id).add("workstation", session_.map().station(n.workstation).id)
                     .add("material", n.material).add("quantity", static_cast<std::int64_t>(n.quantity)));
  }
  m_.notifications += batch.size();
  const auto start = Clock::now();
  const tasks::Assignment& a = dispatcher_.addNotifications(batch, t);
  dispatched(a, msSince(start));
  registerDeliveries(t);
}

void SimRun::onRoll(common::Time t) {
  const auto start = Clock::now();
  const session::SessionResult r = session_.tick(t);
  if (r.coordinated) {
    ++m_.rolls;
    trace_.write(TraceLine(t, "roll").add("changes", static_cast<std::int64_t>(r.event.changes.size())));
  }
  took(r, 0, t, msSince(start), "roll");
  if (session_.nextRoll() < end_) queue_.schedule({std::max(t, session_.nextRoll()), EventKind::Roll, 0, 0});
}

void SimRun::onFault(common::RobotId robot, common::Duration repair_after, common::Time t) {
  Bot& b = bot(robot);
  if (b.faulted) return;  // a scripted fault of a robot already down
  breakDown(b, repair_after, t);
}

void SimRun::breakDown(Bot& b, common::Duration repair_after, common::Time t) {
  const common::RobotId robot = b.spec.id;
  // It stops at once where it is, in a station zone or between stations:
  // the Table 1 kinematics change speed without braking (as the windows
  // do), and the place it reports is where it stands from then on.
  b.model->advanceTo(t);
  account(b);
  const MotionMode mode = b.model->state().mode;  // what it was doing
  b.model->fault(t);
  const MotionState s = b.model->state();
  const bool under_way = b.model->hasReservation() && !s.arrived &&
                         session_.coordinator().status(robot) == coordination::RobotStatus::Planned;
  if (s.station != common::kNoStation && under_way && b.model->lag() > 0.0 && s.on_route) {
    // Behind its plan in a zone: tell the session first, so that its plan
    // has the robot where it really stands.
    const auto start = Clock::now();
    const session::SessionResult late = session_.robotLate(robot, s.station, b.model->lag(), t);
    took(late, robot, t, msSince(start), nullptr);
  }
  b.faulted = true;
  b.stopped = true;
  b.stopped_on_segment = s.station == common::kNoStation;
  ++m_.faults;
  if (b.stopped_on_segment) ++m_.faults_on_segments;
  // The session is told where it stands: the zone it is in, or the
  // segment, the end it drives toward and the offset.
  const auto start = Clock::now();
  const session::SessionResult r = session_.robotFault(robot, t, s.railPosition(session_.map()));
  took(r, robot, t, msSince(start), "fault");
  const timing::Itinerary& held = session_.coordinator().itinerary(robot);
  const auto id = [&](common::StationIndex i) {
    return static_cast<std::int64_t>(i == common::kNoStation ? -1 : session_.map().station(i).id);
  };
  trace_.write(TraceLine(t, "fault").add("robot", robot).add("repair_after_s", repair_after)
                   .add("at", id(s.station))
                   .add("segment", b.stopped_on_segment ? static_cast<std::int64_t>(s.segment) : std::int64_t{-1})
                   .add("toward", id(s.to)).add("offset_m", s.offset_m)
                   .add("mode", toString(mode))
                   .add("planned_at", held.empty() ? std::int64_t{-1} : session_.map().station(held.goal()).id));
  // What the dispatcher had for it, before it hands its deliveries on.
  std::vector<tasks::PlannedDelivery> before;
  if (const tasks::RobotSchedule* s = scheduleOf(robot)) before = s->deliveries;
  const auto dispatch_start = Clock::now();
  const tasks::Assignment& a = dispatcher_.robotFaulted(robot, t);
  dispatched(a, msSince(dispatch_start));
  if (b.job != kNone) taken_.erase(b.job);
  b.job = b.key = kNone;
  if (b.phase != Phase::Idle) {
    b.phase = Phase::Relocating;
    b.goal = session_.coordinator().request(robot).goal;
    b.leg_issued = true;
  }
  b.pending_delay_s = 0.0;
  // Deliveries it had that no one has now (its load, and those the
  // dispatcher took for done on its estimates) go to the dispatcher again.
  std::set<std::size_t> elsewhere;
  for (const tasks::RobotSchedule& s : a.robots) {
    if (s.robot == robot) continue;
    for (const tasks::PlannedDelivery& d : s.deliveries) elsewhere.insert(d.delivery);
  }
  for (const tasks::UnassignedDelivery& u : a.unassigned) elsewhere.insert(u.delivery.delivery);
  for (const tasks::PlannedDelivery& d : before) {
    if (done_.count(keyOf(d)) != 0 || superseded_.count(d.delivery) != 0 || elsewhere.count(d.delivery) != 0) continue;
    if (taken_.count(d.delivery) != 0) continue;  // another robot serves it already
    reissue(d, t);
  }
  if (std::isfinite(repair_after) && t + repair_after < end_) {
    queue_.schedule({t + repair_after, EventKind::Repair, robot, 0});
  }
}

void SimRun::onRepair(common::RobotId robot, common::Time t) {
  Bot& b = bot(robot);
  if (!b.faulted) return;
  b.faulted = false;  // it drives on with the session's next plan (syncPlan())
  ++m_.repairs;
  trace_.write(TraceLine(t, "repair").add("robot", robot));
  const auto start = Clock::now();
  const session::SessionResult r = session_.faultCleared(robot, t);
  took(r, robot, t, msSince(start), "repair");
  const common::StationIndex where = session_.coordinator().request(robot).goal;
  const auto dispatch_start = Clock::now();
  dispatched(dispatcher_.robotRepaired(robot, where, t), msSince(dispatch_start));
  const common::Time next = faults_.nextFault(robot, t);
  if (next < end_) queue_.schedule({next, EventKind::Fault, robot, 0});
}

void SimRun::onDelay(common::RobotId robot, common::Time t) {
  Bot& b = bot(robot);
  if (!b.faulted && b.phase != Phase::Idle && b.pending_delay_s == 0.0) b.pending_delay_s = faults_.delayDuration(robot);
  tryDelay(b, t);
  const common::Time next = faults_.nextDelay(robot, t);
  if (next < end_) queue_.schedule({next, EventKind::Delay, robot, 0});
}

// ---------------------------------------------------------------- a robot --

bool SimRun::atGoal(const Bot& b) const {
  const coordination::Coordinator& c = session_.coordinator();
  if (c.status(b.spec.id) != coordination::RobotStatus::Planned || !b.model->hasReservation()) return false;
  return b.model->state().arrived && b.model->reservation()->goal() == c.request(b.spec.id).goal;
}

void SimRun::stepRobot(Bot& b, common::Time t) {
  if (b.faulted) return;
  if (b.pending_delay_s > 0.0) tryDelay(b, t);
  const bool driving = b.phase == Phase::ToDepot || b.phase == Phase::ToWorkstation || b.phase == Phase::Relocating;
  if (driving && !b.leg_issued && !issueLeg(b, t)) return;
  if (driving) {
    if (!atGoal(b)) return;
    b.pending_delay_s = 0.0;
    if (b.phase == Phase::ToDepot) {
      b.phase = Phase::Loading;
      b.busy_until = t + scenario_.delivery.dwell.load_s;
    } else if (b.phase == Phase::ToWorkstation) {
      b.phase = Phase::Unloading;
      b.busy_until = t + scenario_.delivery.dwell.unload_s;
    } else {
      b.phase = Phase::Idle;
    }
    trace_.write(TraceLine(t, "arrive").add("robot", b.spec.id).add("station", session_.map().station(b.goal).id));
  }
  if (t < b.busy_until) return;
  if (b.phase == Phase::Loading) {
    b.phase = Phase::ToWorkstation;
    b.goal = b.workstation;
    b.leg_issued = false;
    issueLeg(b, t);
    return;
  }
  if (b.phase == Phase::Unloading) finishJob(b, t);
  if (b.phase == Phase::Idle) takeNextJob(b, t);
}

bool SimRun::issueLeg(Bot& b, common::Time t) {
  const coordination::Coordinator& c = session_.coordinator();
  const common::RobotId id = b.spec.id;
  if (!atGoal(b)) return false;  // only a robot parked at the end of its plan sets off again
  const common::StationIndex start = c.itinerary(id).goal();
  if (start == b.goal) {
    b.leg_issued = true;
    return true;
  }
  // Wait a turn (first come, first served) while another robot's plan ends
  // there and it has not arrived yet, another robot is held on its way
  // there, or another robot asked for the same station first and waits;
  // against a robot parked there (its dwell, or its own next leg waiting),
  // up to lock_patience_s (that breaks a cycle of parked robots each
  // waiting for the other's station). A leg that goes anyway while another
  // robot is on its way or held for the same station takes it from that
  // robot whenever it outranks it (the coordinator holds the lower-ranked
  // one), and a low-ranked robot at a busy depot starved for the rest of
  // the run (demo, faults and delays: robot 6 held short of depot 579 from
  // 1,299 s to the end while four later legs overtook it).
  if (!std::isfinite(b.locked_since)) b.locked_since = t;
  bool parked_there = false;
  for (const Bot& o : bots_) {
    if (&o == &b) continue;
    if (!o.leg_issued && o.goal == b.goal && std::isfinite(o.locked_since) &&
        (o.locked_since < b.locked_since || (o.locked_since == b.locked_since && o.spec.id < b.spec.id))) {
      return false;  // it asked first
    }
    if (c.request(o.spec.id).goal != b.goal) continue;
    const coordination::RobotStatus status = c.status(o.spec.id);
    if (status == coordination::RobotStatus::Held) return false;
    if (status != coordination::RobotStatus::Planned) continue;
    if (!atGoal(o)) return false;
    parked_there = true;
  }
  if (parked_there && t - b.locked_since < options_.lock_patience_s) return false;
  b.locked_since = common::kInfiniteTime;
  planning::Request q;
  q.robot = id;
  q.priority = b.spec.priority;
  q.start = start;
  q.goal = b.goal;
  q.release_time = t + leg_lead_s_;
  q.name = b.spec.name;
  const auto wall = Clock::now();
  const session::SessionResult r = session_.addRequest(q, t);
  took(r, id, t, msSince(wall), "leg");
  if (!r.applied()) return false;
  b.leg_issued = true;
  ++m_.legs;
  const char* purpose = b.phase == Phase::ToDepot ? "to_depot" : b.phase == Phase::ToWorkstation ? "to_workstation" : "home";
  trace_.write(TraceLine(t, "leg").add("robot", id).add("from", session_.map().station(start).id)
                   .add("to", session_.map().station(b.goal).id).add("purpose", purpose)
                   .add("status", coordination::toString(c.status(id))));
  return true;
}

void SimRun::takeNextJob(Bot& b, common::Time t) {
  const tasks::RobotSchedule* s = scheduleOf(b.spec.id);
  const tasks::PlannedDelivery* next = nullptr;
  if (s != nullptr && s->active) {
    for (const tasks::PlannedDelivery& d : s->deliveries) {
      if (done_.count(keyOf(d)) != 0 || taken_.count(d.delivery) != 0 || superseded_.count(d.delivery) != 0) continue;
      next = &d;
      break;
    }
  }
  const common::StationIndex here = session_.coordinator().itinerary(b.spec.id).goal();
  if (next == nullptr) {
    if (here != b.spec.home) {
      b.phase = Phase::Relocating;
      b.goal = b.spec.home;
      b.leg_issued = false;
      issueLeg(b, t);
    }
    return;
  }
  b.job = next->delivery;
  b.key = keyOf(*next);
  b.depot = next->depot;
  b.workstation = next->workstation;
  taken_[b.job] = b.spec.id;
  trace_.write(TraceLine(t, "take").add("robot", b.spec.id).add("notification", next->notification)
                   .add("depot", session_.map().station(b.depot).id).add("workstation", session_.map().station(b.workstation).id));
  if (here == b.depot) {
    b.phase = Phase::Loading;
    b.busy_until = t + scenario_.delivery.dwell.load_s;
    return;
  }
  b.phase = Phase::ToDepot;
  b.goal = b.depot;
  b.leg_issued = false;
  issueLeg(b, t);
}

void SimRun::finishJob(Bot& b, common::Time t) {
  const common::Time done_at = std::min(t, b.busy_until);
  if (done_.insert(b.key).second) {
    ++m_.deliveries_done;
    const double took_s = done_at - release_.at(b.key);
    delivery_times_.push_back(took_s);
    completions_.push_back(done_at);
    trace_.write(TraceLine(t, "delivered").add("robot", b.spec.id).add("delivery", static_cast<std::int64_t>(b.key))
                     .add("workstation", session_.map().station(b.workstation).id).add("delivery_time_s", took_s));
  }
  taken_.erase(b.job);
  b.job = b.key = kNone;
  b.phase = Phase::Idle;
}

void SimRun::tryDelay(Bot& b, common::Time t) {
  if (b.pending_delay_s <= 0.0 || b.faulted) return;
  const MotionState s = b.model->state();
  // One delay at a time: a delay drawn while one runs holds at a later station.
  if (s.station == common::kNoStation || s.arrived || !s.on_route || s.mode == MotionMode::Delayed) return;
  // The robot knows how long it stops, and so how much later than planned it
  // leaves the zone it is in: a stop its plan's wait there absorbs is no late event.
  const common::Duration announced = b.model->lag(b.pending_delay_s);
  const auto start = Clock::now();
  std::optional<session::SessionResult> r;
  if (announced > kAbsorbed_s) {
    r = session_.robotLate(b.spec.id, s.station, announced, t);
    if (!r->applied()) return;  // not a station of its remaining route: the next one
  }
  b.model->delay(t, b.pending_delay_s);
  ++m_.delays;
  trace_.write(TraceLine(t, "delay").add("robot", b.spec.id).add("station", session_.map().station(s.station).id)
                   .add("delay_s", b.pending_delay_s).add("announced_s", r ? announced : 0.0));
  b.pending_delay_s = 0.0;
  if (r) took(*r, b.spec.id, t, msSince(start), nullptr);
}

void SimRun::announceLag(Bot& b, common::Time t) {
  // The robot knows exactly how far behind its own reservation it is (a new
  // plan that has it further on, a pass it drives slower than its window):
  // beyond kLagToAnnounce_s it says so as a late event, at most once per
  // instant (so that two robots cannot pass it back and forth). The execution monitor's
  // own verdict allows half a station zone, which windows packed back to
  // back do not leave.
  if (b.faulted || b.announced_at == t || !b.model->hasReservation()) return;
  const common::Duration lag = b.model->lag();
  if (lag <= kLagToAnnounce_s) {
    b.announced_lag_s = 0.0;
    return;
  }
  // A late event delays its exit from `where`, not its entry: the lag can
  // stay until then. Announce it again only when it has grown.
  if (lag <= b.announced_lag_s + kLagToAnnounce_s) return;
  const MotionState now = b.model->state();
  // While a delay holds it, the delay it announced covers the lag.
  if (!now.on_route || now.arrived || now.mode == MotionMode::Delayed ||
      session_.coordinator().status(b.spec.id) != coordination::RobotStatus::Planned) {
    return;
  }
  b.announced_at = t;
  b.announced_lag_s = lag;
  common::StationIndex where = now.station != common::kNoStation ? now.station : now.to;
  const auto start = Clock::now();
  session::SessionResult late = session_.robotLate(b.spec.id, where, lag, t);
  if (!late.applied() && now.station != common::kNoStation) {
    // Its plan has it out of this zone already (it should have set off):
    // the station its plan has it driving into from its latest visit there
    // (the route holds its history: the first visit of that station may be
    // long past, and the station after it one the robot will not drive into).
    const auto& visits = b.model->reservation()->visits;
    for (std::size_t i = visits.size() - 1; i-- > 0;) {
      if (visits[i].station != now.station || visits[i].t_in > t) continue;
      where = visits[i + 1].station;
      late = session_.robotLate(b.spec.id, where, lag, t);
      break;
    }
  }
  if (late.applied()) {
    ++m_.lag_events;
    trace_.write(TraceLine(t, "lag").add("robot", b.spec.id).add("station", session_.map().station(where).id)
                     .add("lag_s", lag));
  } else {
    trace_.write(TraceLine(t, "lag_refused").add("robot", b.spec.id).add("station", session_.map().station(where).id)
                     .add("lag_s", lag).add("message", late.message));
  }
  took(late, b.spec.id, t, msSince(start), nullptr);
}

// ------------------------------------------------------- the pass order --

void SimRun::trackZones(Bot& b, const TruePosition& where, common::Time t) {
  // The zones its body is in, by the safety checker's own rule.
  std::set<common::StationIndex> now;
  for (const common::StationIndex zone : safety_.zonesOf(where)) {
    if (zone != common::kNoStation) now.insert(zone);
  }
  for (const common::StationIndex z : b.zones) {
    if (now.count(z) == 0) b.left_at[z] = t;
  }
  b.zones = std::move(now);
}

std::optional<std::size_t> SimRun::aheadAt(const Bot& b, std::size_t bot_index, std::size_t k) {
  if (pass_order_dirty_) {
    std::vector<timing::Itinerary> plans;
    plans.reserve(bots_.size());
    for (const Bot& o : bots_) plans.push_back(session_.coordinator().itinerary(o.spec.id));
    pass_order_ = timing::stationPassOrder(plans);
    pass_order_dirty_ = false;
  }
  const auto& order = pass_order_[bot_index];
  if (k >= order.size() || !order[k] || order[k]->itinerary == bot_index) return std::nullopt;
  const std::size_t ahead = order[k]->itinerary;
  const Bot& p = bots_[ahead];
  const common::StationIndex station = b.model->reservation()->visits[k].station;
  if (p.zones.count(station) != 0) return ahead;  // its body is in the zone
  const timing::Itinerary& its_plan = session_.coordinator().itinerary(p.spec.id);
  if (order[k]->visit >= its_plan.visits.size()) {
    throw std::logic_error("[Simulator] the pass order is older than robot " + std::to_string(p.spec.id) + "'s plan");
  }
  const timing::Visit& before = its_plan.visits[order[k]->visit];
  if (!std::isfinite(before.t_out)) return ahead;  // it holds the station until further notice
  // A robot is never ahead of its plan: it has left from that visit once it
  // left the zone at its planned exit or later.
  const auto left = p.left_at.find(station);
  if (left != p.left_at.end() && left->second >= before.t_out - 1e-6) return std::nullopt;
  // Or, driving that plan, its front has entered that zone (or one after it)
  // and its body is out of it: it has passed (a re-plan may have moved the
  // visit's times past the exit it made).
  const auto& driven = p.model->reservation();
  if (driven && driven->visits.size() == its_plan.visits.size() && driven->arrival == its_plan.arrival) {
    const auto next = p.model->nextEntry();
    if (!next || *next > order[k]->visit) return std::nullopt;
  }
  return ahead;
}

void SimRun::noteHeld(Bot& b, common::Time t) {
  if (b.holding || !b.model->atStopLine()) return;
  // It stopped at the line since the last check (the line is set at a check
  // and holds it, between checks too, until lifted at a later one).
  b.holding = true;
  ++m_.pass_order_holds;
  const timing::Itinerary& driven = *b.model->reservation();
  trace_.write(TraceLine(t, "pass_hold").add("robot", b.spec.id)
                   .add("station", session_.map().station(driven.visits[*b.model->heldBefore()].station).id)
                   .add("behind", b.hold_behind).add("lag_s", b.model->lag()));
}

void SimRun::followPassOrder(Bot& b, common::Time t) {
  if (!options_.pass_order || !b.model->hasReservation()) return;
  noteHeld(b, t);  // before the line moves: a hold that ends now counts too
  const std::size_t me = index_.at(b.spec.id);
  const timing::Itinerary& plan = session_.coordinator().itinerary(b.spec.id);
  const timing::Itinerary& driven = *b.model->reservation();
  std::optional<std::size_t> line;
  // Only on the session's plan (a plan it refused has other visits).
  const bool same = plan.visits.size() == driven.visits.size() && plan.arrival == driven.arrival;
  if (same && !b.faulted) {
    if (const auto next = b.model->nextEntry()) {
      for (std::size_t k = *next; k < driven.visits.size(); ++k) {
        if (const auto ahead = aheadAt(b, me, k)) {
          line = k;
          b.hold_behind = bots_[*ahead].spec.id;
          break;
        }
      }
    }
  }
  b.model->holdBefore(line);
  if (b.model->atStopLine()) {
    noteHeld(b, t);
  } else if (b.holding) {
    b.holding = false;
    trace_.write(TraceLine(t, "pass_go").add("robot", b.spec.id).add("lag_s", b.model->lag()));
  }
}

void SimRun::account(Bot& b) {
  const double arc = b.model->state().arc_length_m;
  if (arc > b.last_arc_m) m_.distance_m += arc - b.last_arc_m;
  b.last_arc_m = arc;
}

// ------------------------------------------- the session and the dispatcher --

void SimRun::took(const session::SessionResult& r, common::RobotId robot, common::Time t, double wall_ms,
                  const char* what) {
  if (!r.applied()) {
    if (what != nullptr) {
      ++m_.rejected_calls;
      trace_.write(TraceLine(t, "rejected").add("call", what).add("robot", robot).add("status", session::toString(r.status))
                       .add("message", r.message));
    }
    return;
  }
  if (!r.coordinated) return;
  pass_order_dirty_ = true;  // plans changed (also of robots that do not take them now)
  ++m_.coordinated_calls;
  planning_ms_.push_back(wall_ms);
  m_.replans += r.event.replanned().size();
  m_.unresolved_conflicts += r.event.conflicts_after.size();
  std::set<common::RobotId> changed;
  if (robot != 0) changed.insert(robot);
  for (const coordination::RobotChange& c : r.event.changes) changed.insert(c.robot);
  for (const common::RobotId id : changed) {
    const auto it = index_.find(id);
    if (it != index_.end()) syncPlan(bots_[it->second], t);
  }
  if (options_.validate_plans) validatePlans();
}

void SimRun::syncPlan(Bot& b, common::Time t) {
  pass_order_dirty_ = true;
  const timing::Itinerary& plan = session_.coordinator().itinerary(b.spec.id);
  if (plan.empty()) return;
  bool resumed = false;
  if (b.stopped) {
    // Broken down: it moves again only on a plan that drives on from where
    // it stands, made once it is repaired.
    if (b.faulted || session_.coordinator().status(b.spec.id) != coordination::RobotStatus::Planned) return;
    b.model->repair(t);
    b.stopped = false;
    resumed = true;
  }
  b.model->advanceTo(t);
  account(b);
  if (options_.pass_order) noteHeld(b, t);  // the new reservation lifts its stop line
  if (const auto refused = b.model->setReservation(plan, t)) {
    if (resumed) {  // it stays where it stands
      b.model->fault(t);
      b.stopped = true;
    }
    ++m_.refused_plans;
    trace_.write(TraceLine(t, "refused").add("robot", b.spec.id).add("why", *refused));
    return;
  }
  b.last_arc_m = b.model->state().arc_length_m;
  trace_.write(TraceLine(t, "plan").add("robot", b.spec.id).add("visits", static_cast<std::int64_t>(plan.visits.size()))
                   .add("arrival", plan.arrival).add("lag_s", b.model->lag()));
  if (t <= options_.window_to_s) {
    const bool touches = plan.visits.front().t_in <= options_.window_to_s && plan.visits.back().t_out >= options_.window_from_s;
    b.window_log.emplace_back(t, touches ? std::optional<timing::Itinerary>(plan) : std::nullopt);
  } else if (b.window_log.empty() || b.window_log.back().first <= options_.window_to_s) {
    b.window_log.emplace_back(t, std::nullopt);  // where the last piece of the window ends
  }
  followPassOrder(b, t);  // the new reservation lifted its stop line
  // Last: a lag it announces re-coordinates, which replaces the session's
  // itineraries (`plan` no longer refers to anything) and, through took(),
  // logs the plan it takes then after this one.
  announceLag(b, t);
}

void SimRun::dispatched(const tasks::Assignment& a, double wall_ms) {
  ++m_.dispatcher_calls;
  m_.reassigned += a.stats.reassigned;
  dispatch_ms_.push_back(wall_ms);
  trace_.write(TraceLine(a.now, "dispatch").add("deliveries", static_cast<std::int64_t>(a.deliveries))
                   .add("unassigned", static_cast<std::int64_t>(a.unassigned.size()))
                   .add("reassigned", static_cast<std::int64_t>(a.stats.reassigned))
                   .add("objective", a.objectiveValue()));
}

void SimRun::registerDeliveries(common::Time t) {
  const tasks::Assignment& a = dispatcher_.assignment();
  std::vector<const tasks::PlannedDelivery*> fresh;
  for (const tasks::RobotSchedule& s : a.robots) {
    for (const tasks::PlannedDelivery& d : s.deliveries) {
      if (d.delivery >= known_deliveries_) fresh.push_back(&d);
    }
  }
  for (const tasks::UnassignedDelivery& u : a.unassigned) {
    if (u.delivery.delivery >= known_deliveries_) fresh.push_back(&u.delivery);
  }
  std::size_t top = known_deliveries_;
  for (const tasks::PlannedDelivery* d : fresh) {
    top = std::max(top, d->delivery + 1);
    if (reissued_.count(d->notification) == 0 && release_.emplace(d->delivery, d->release).second) {
      ++m_.deliveries_released;
    }
  }
  known_deliveries_ = top;
  (void)t;
}

std::size_t SimRun::keyOf(const tasks::PlannedDelivery& d) const {
  const auto it = reissued_.find(d.notification);
  return it == reissued_.end() ? d.delivery : it->second;
}

const tasks::RobotSchedule* SimRun::scheduleOf(common::RobotId robot) const {
  const auto& robots = dispatcher_.assignment().robots;
  const auto it = std::lower_bound(robots.begin(), robots.end(), robot,
                                   [](const tasks::RobotSchedule& s, common::RobotId id) { return s.robot < id; });
  return it != robots.end() && it->robot == robot ? &*it : nullptr;
}

void SimRun::reissue(const tasks::PlannedDelivery& d, common::Time t) {
  tasks::Notification n;
  n.id = next_notification_id_++;
  n.workstation = d.workstation;
  n.material = d.material;
  n.quantity = d.units;
  n.release_s = t;
  reissued_[n.id] = keyOf(d);
  superseded_.insert(d.delivery);
  ++m_.deliveries_reissued;
  trace_.write(TraceLine(t, "reissue").add("delivery", static_cast<std::int64_t>(keyOf(d))).add("notification", n.id));
  const auto start = Clock::now();
  dispatched(dispatcher_.addNotifications({n}, t), msSince(start));
  registerDeliveries(t);
}

void SimRun::validatePlans() {
  if (std::isfinite(session_.options().horizon_s)) return;  // only the window is conflict-free
  ++m_.plans_validated;
  const validation::ValidationReport report =
      validation::validate(session_.map(), scenario_.workshop.kinematics, session_.itineraries(),
                           session_.coordinator().closures());
  if (report.ok()) return;
  ++m_.invalid_plans;
  if (invalid_plans_.size() < 5) {
    invalid_plans_.push_back(report.summary() + ": " + report.violations.front().describe(session_.map()));
  }
}

SimResult SimRun::finish(double wall_s) {
  SimResult out;
  m_.hours = options_.hours;
  m_.throughput_per_hour = static_cast<double>(m_.deliveries_done) / options_.hours;
  if (!delivery_times_.empty()) {
    double sum = 0.0;
    for (const double v : delivery_times_) sum += v;
    m_.delivery_time_mean_s = sum / static_cast<double>(delivery_times_.size());
    m_.delivery_time_p95_s = quantile(delivery_times_, 0.95);
  }
  m_.planning_median_ms = quantile(planning_ms_, 0.5);
  m_.planning_p99_ms = quantile(planning_ms_, 0.99);
  m_.dispatcher_median_ms = quantile(dispatch_ms_, 0.5);
  m_.dispatcher_p99_ms = quantile(dispatch_ms_, 0.99);
  double dispatch_sum = 0.0;
  for (const double v : dispatch_ms_) dispatch_sum += v;
  m_.dispatcher_mean_ms = dispatch_ms_.empty() ? 0.0 : dispatch_sum / static_cast<double>(dispatch_ms_.size());
  m_.safety_violations = safety_.count();
  m_.safety_checks = safety_.checks();
  // Pending: released, not done. Lost: of those, known to no one.
  std::set<std::size_t> known;
  const tasks::Assignment& a = dispatcher_.assignment();
  for (const tasks::RobotSchedule& s : a.robots) {
    for (const tasks::PlannedDelivery& d : s.deliveries) {
      if (superseded_.count(d.delivery) == 0) known.insert(keyOf(d));
    }
  }
  for (const tasks::UnassignedDelivery& u : a.unassigned) known.insert(keyOf(u.delivery));
  for (const auto& [delivery, robot] : taken_) {
    (void)robot;
    known.insert(delivery);
  }
  for (const Bot& b : bots_) {
    if (b.key != kNone) known.insert(b.key);
  }
  for (const auto& [key, release] : release_) {
    (void)release;
    if (done_.count(key) != 0) continue;
    ++m_.deliveries_pending;
    if (known.count(key) == 0) ++m_.deliveries_lost;
  }
  m_.wall_s = wall_s;
  m_.sim_hours_per_wall_s = wall_s > 0.0 ? options_.hours / wall_s : 0.0;
  // The window's plans: each piece for as long as it was in force, cut to the window.
  for (const Bot& b : bots_) {
    for (std::size_t i = 0; i < b.window_log.size(); ++i) {
      if (!b.window_log[i].second) continue;
      const common::Time from = std::max(b.window_log[i].first, options_.window_from_s);
      const common::Time to = i + 1 < b.window_log.size() ? std::min(b.window_log[i + 1].first, options_.window_to_s)
                                                          : options_.window_to_s;
      if (to <= from) continue;
      timing::Itinerary piece = *b.window_log[i].second;
      std::vector<timing::Visit> kept;
      for (const timing::Visit& v : piece.visits) {
        if (v.t_out >= from && v.t_in <= to) kept.push_back(v);
      }
      if (kept.size() < 2) continue;
      piece.visits = kept;
      piece.departure = kept.front().t_out;
      piece.arrival = kept.back().t_in;
      out.window_plans.push_back(piece);
      out.window_labels.push_back(b.spec.name.empty() ? "r" + std::to_string(b.spec.id) : b.spec.name);
    }
  }
  out.metrics = m_;
  out.violations = safety_.violations();
  out.invalid_plans = invalid_plans_;
  out.completions = completions_;
  out.trace_lines = trace_.lines();
  trace_.write(TraceLine(end_, "end").add("deliveries_done", static_cast<std::int64_t>(m_.deliveries_done))
                   .add("pending", static_cast<std::int64_t>(m_.deliveries_pending))
                   .add("safety_violations", static_cast<std::int64_t>(m_.safety_violations)));
  return out;
}

}  // namespace rail_planner::sim::internal
