// FleetSession: the one object every front end drives. Input checks come
// first and change nothing; the coordinator is called only with what it takes
// (its own checks also come before any change), inside a call that owns the
// budget and the interrupt flag.
#include "rail_planner/session/fleet_session.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "rail_planner/io/plan_status.hpp"
#include "rail_planner/localization/rail_localizer.hpp"
#include "rail_planner/localization/track_snapper.hpp"
#include "rail_planner/timing/window_model.hpp"
#include "rail_planner/track/connectivity.hpp"
#include "rail_planner/validation/validator.hpp"
#include "session/internal/watchdog.hpp"

namespace rail_planner::session {

using common::Duration;
using common::kInfiniteTime;
using common::RobotId;
using common::StationIndex;
using common::Time;
using coordination::RobotStatus;

const char* toString(SessionStatus status) {
  switch (status) {
    case SessionStatus::Ok: return "ok";
    case SessionStatus::OutOfOrder: return "out_of_order";
    case SessionStatus::Rejected: return "rejected";
    case SessionStatus::DeadlineExceeded: return "deadline_exceeded";
    case SessionStatus::Interrupted: return "interrupted";
  }
  return "?";
}

namespace {

std::string fmt(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", value);
  return buffer;
}

SessionResult rejected(std::string message) {
  SessionResult r;
  r.status = SessionStatus::Rejected;
  r.message = std::move(message);
  return r;
}

SessionResult outOfOrder(Time t, Time last) {
  SessionResult r;
  r.status = SessionStatus::OutOfOrder;
  r.message = "its time " + fmt(t) + " s is before the last event's " + fmt(last) + " s";
  return r;
}

coordination::CoordinatorOptions withFlag(const SessionOptions& options, const std::atomic<bool>* flag) {
  auto c = options.coordinatorOptions();
  c.interrupt_flag = flag;
  return c;
}

const SessionOptions& checked(const SessionOptions& options) {
  const auto problems = options.problems();
  if (!problems.empty()) {
    std::string message = "[FleetSession] invalid options:";
    for (const auto& p : problems) message += " " + p + ";";
    message.pop_back();
    throw std::invalid_argument(message);
  }
  return options;
}

bool sameKinematics(const track::Kinematics& a, const track::Kinematics& b) {
  return a.straight_speed_mps == b.straight_speed_mps && a.turn_speed_mps == b.turn_speed_mps &&
         a.station_zone_m == b.station_zone_m && a.robot_length_m == b.robot_length_m &&
         a.max_robots_per_segment == b.max_robots_per_segment && a.turn_angle_deg == b.turn_angle_deg;
}

bool sameVisits(const std::vector<timing::Visit>& a, const std::vector<timing::Visit>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].station != b[i].station || a[i].t_in != b[i].t_in || a[i].t_out != b[i].t_out) return false;
  }
  return true;
}

}  // namespace

struct FleetSession::Impl {
  Impl(track::WorkshopConfig c, SessionOptions o, PlanEpoch e)
      : config(std::move(c)),
        options(checked(o)),
        epoch(e),
        model(config.kinematics),
        coordinator(config.track, config.kinematics, withFlag(options, &stop)),
        monitor(config.track, config.kinematics, options.late_tolerance_s, options.ahead_tolerance_s),
        component(track::drivingComponents(config.track)),
        config_label(config.source_file.empty() ? config.name : config.source_file) {
    coordinator.adopt({}, 0.0);
  }

  track::WorkshopConfig config;
  SessionOptions options;
  PlanEpoch epoch;
  timing::WindowModel model;
  std::atomic<bool> stop{false};         // the coordinator's interrupt flag
  std::atomic<bool> interrupted{false};  // interrupt() raised it
  std::unique_ptr<internal::Watchdog> watchdog;
  coordination::Coordinator coordinator;
  ExecutionMonitor monitor;
  std::vector<int> component;
  std::string config_label;
  std::map<RobotId, std::string> reasons;  // from seed(), until the robot's plan changes
  Time last_roll = 0.0;                     // where the window was last opened or rolled

  /// One rail localizer per robot, on the route of the plan it was built for.
  struct Tracker {
    std::vector<timing::Visit> visits;
    localization::RailLocalizer localizer;
    Time last_fix = -kInfiniteTime;
  };
  std::map<RobotId, Tracker> trackers;
  /// One snapper for all of them (it indexes the whole track), made at the first fix.
  std::shared_ptr<const localization::TrackSnapper> snapper;

  // ------------------------------------------------------------ checks --

  const coordination::Coordinator& c() const { return coordinator; }

  bool known(RobotId id) const {
    // The coordinator's lookup, without copying its id list on every call
    // (an unknown robot is the rare, bad-input path).
    try {
      coordinator.status(id);
      return true;
    } catch (const std::invalid_argument&) {
      return false;
    }
  }

  std::string stationText(StationIndex s) const {
    return s < config.track.stationCount() ? "station " + std::to_string(config.track.station(s).id)
                                           : "station index " + std::to_string(s);
  }

  std::optional<SessionResult> checkStation(StationIndex s, const char* what) const {
    if (s >= config.track.stationCount()) {
      return rejected(std::string(what) + ": station index " + std::to_string(s) + " is outside the map (" +
                      std::to_string(config.track.stationCount()) + " stations)");
    }
    return std::nullopt;
  }

  /// Unknown robot, non-finite or old time: the shared checks of an event.
  std::optional<SessionResult> checkEvent(RobotId robot, Time now, bool needs_robot = true) const {
    if (needs_robot && !known(robot)) return rejected("unknown robot " + std::to_string(robot));
    if (!std::isfinite(now)) return rejected("time must be finite, got " + fmt(now));
    if (now < coordinator.now()) return outOfOrder(now, coordinator.now());
    return std::nullopt;
  }

  /// A reported position as the coordinator's place of a stop, or why not.
  struct FoundPlace {
    std::optional<coordination::StopPlace> place;
    std::string error;
    explicit operator bool() const { return place.has_value(); }
  };
  FoundPlace stopPlace(RobotId robot, const RailPosition& where) const {
    const track::TrackMap& map = config.track;
    const bool at_station = where.station != common::kNoStation;
    const bool on_segment = where.segment != common::kNoSegment;
    if (at_station == on_segment) {
      return {std::nullopt, std::string("fault position: a station or a segment, not ") +
                                (at_station ? "both" : "neither")};
    }
    if (at_station) {
      if (where.station >= map.stationCount()) {
        return {std::nullopt, "fault position: station index " + std::to_string(where.station) +
                                  " is outside the map"};
      }
      return {coordination::StopPlace::atStation(where.station), {}};
    }
    if (where.segment >= map.segmentCount()) {
      return {std::nullopt, "fault position: segment index " + std::to_string(where.segment) +
                                " is outside the map"};
    }
    const track::Segment& segment = map.segment(where.segment);
    if (!std::isfinite(where.offset_m) || where.offset_m < 0.0 || where.offset_m > segment.length_m) {
      return {std::nullopt, "fault position: offset " + fmt(where.offset_m) + " m is outside the segment (0 to " +
                                fmt(segment.length_m) + " m)"};
    }
    StationIndex toward = where.toward;
    if (toward == common::kNoStation) {
      // Not stated: the way its plan drives the segment.
      const auto route = coordinator.itinerary(robot).route();
      for (std::size_t i = 0; i + 1 < route.size() && toward == common::kNoStation; ++i) {
        if (route[i] == segment.a && route[i + 1] == segment.b) toward = segment.b;
        if (route[i] == segment.b && route[i + 1] == segment.a) toward = segment.a;
      }
      if (toward == common::kNoStation) {
        return {std::nullopt, "fault position: segment " + stationText(segment.a) + " - " + stationText(segment.b) +
                                  " without a direction, and robot " + std::to_string(robot) +
                                  "'s plan does not drive it"};
      }
    }
    if (toward != segment.a && toward != segment.b) {
      return {std::nullopt, "fault position: " + stationText(toward) + " is not an end of segment " +
                                stationText(segment.a) + " - " + stationText(segment.b)};
    }
    const double past = toward == segment.b ? where.offset_m : segment.length_m - where.offset_m;
    return {coordination::StopPlace::onSegment(where.segment, toward, past), {}};
  }

  // ------------------------------------------------------------- calls --

  /// Runs one coordinating call within the budget; the coordinator's own
  /// refusals (which it makes before changing anything) become Rejected.
  template <typename Call>
  SessionResult coordinate(Call&& call) {
    SessionResult result;
    const bool budgeted = std::isfinite(options.call_deadline_s);
    internal::Watchdog::Clock::time_point deadline{};
    if (budgeted) {
      if (!watchdog) watchdog = std::make_unique<internal::Watchdog>(stop);
      deadline = internal::Watchdog::Clock::now() +
                 std::chrono::duration_cast<internal::Watchdog::Clock::duration>(
                     std::chrono::duration<double>(options.call_deadline_s));
      watchdog->arm(deadline);
    }
    try {
      result.event = call();
      result.coordinated = true;
    } catch (const std::invalid_argument& error) {
      result = rejected(error.what());
    } catch (const std::out_of_range& error) {
      result = rejected(error.what());
    }
    const bool fired = watchdog && watchdog->disarm();
    // Past its budget whether or not the watchdog thread got to run before
    // the call ended (on a loaded machine it may not): the caller is told.
    const bool overran = budgeted && internal::Watchdog::Clock::now() >= deadline;
    const bool cut = interrupted.exchange(false);
    stop.store(false);
    if (result.coordinated) {
      if (fired) {
        result.status = SessionStatus::DeadlineExceeded;
        result.message = "the call ran past its budget of " + fmt(options.call_deadline_s) +
                         " s: searches were cut short, robots without a plan wait or hold";
      } else if (overran) {
        result.status = SessionStatus::DeadlineExceeded;
        result.message = "the call ran past its budget of " + fmt(options.call_deadline_s) +
                         " s (it finished before its searches were cut)";
      } else if (cut) {
        result.status = SessionStatus::Interrupted;
        result.message = "interrupted: searches were cut short, robots without a plan wait or hold";
      }
      for (const auto& change : result.event.changes) {
        reasons.erase(change.robot);
        trackers.erase(change.robot);
      }
    }
    return result;
  }

  /// A late report becomes a late event (or not, see ExecutionMonitor).
  SessionResult monitored(RobotId robot, const ExecutionCheck& check, Time t,
                          std::optional<localization::FixUpdate> fix = std::nullopt) {
    SessionResult result;
    if (check.progress == Progress::Late) {
      const auto late = monitor.lateEvent(coordinator.itinerary(robot), check, t, coordinator.now());
      if (late) {
        result = coordinate([&] { return coordinator.robotLate(robot, late->where, late->delay, late->now); });
        result.late = late;
      } else {
        result.message = "late by " + fmt(check.delay_s) +
                         " s, but no event: on its way into its goal (the coordinator takes late events before the "
                         "goal only), or the plan already waits for it where the coordinator has it";
      }
    }
    result.check = check;
    result.fix = std::move(fix);
    return result;
  }

  ExecutionCheck notUnderway(RobotId robot) const {
    ExecutionCheck check;
    check.progress = Progress::NotUnderway;
    const auto& it = coordinator.itinerary(robot);
    if (!it.empty()) {
      check.visit = it.visits.size() - 1;
      check.station = it.visits.back().station;
    }
    return check;
  }

  void startedAfresh() {
    reasons.clear();
    trackers.clear();
    config_label = config.source_file.empty() ? config.name : config.source_file;
  }
};

FleetSession::FleetSession(track::WorkshopConfig config, SessionOptions options, PlanEpoch epoch)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(options), epoch)) {}
FleetSession::~FleetSession() = default;
FleetSession::FleetSession(FleetSession&&) noexcept = default;
FleetSession& FleetSession::operator=(FleetSession&&) noexcept = default;

// ----------------------------------------------------------------- fleet --

StartResult FleetSession::start(const std::vector<planning::Request>& requests) {
  Impl& s = *impl_;
  const auto refuse = [](std::string message) {
    StartResult r;
    r.status = SessionStatus::Rejected;
    r.message = std::move(message);
    return r;
  };
  std::set<RobotId> ids;
  std::set<StationIndex> starts;
  for (const auto& q : requests) {
    const std::string who = "robot " + std::to_string(q.robot);
    if (q.start >= s.config.track.stationCount() || q.goal >= s.config.track.stationCount()) {
      return refuse(who + ": start or goal outside the map");
    }
    if (q.priority < 1) return refuse(who + ": priority must be >= 1, got " + std::to_string(q.priority));
    if (!std::isfinite(q.release_time)) return refuse(who + ": release must be finite");
    if (!ids.insert(q.robot).second) return refuse("duplicate robot id " + std::to_string(q.robot));
    if (!starts.insert(q.start).second) return refuse("two robots start at " + s.stationText(q.start));
  }
  StartResult result;
  const SessionResult call = s.coordinate([&] {
    if (requests.empty()) {
      s.coordinator.adopt({}, 0.0);
    } else {
      result.report = s.coordinator.coordinate(requests);
    }
    return coordination::EventResult{};
  });
  // The first window opens at the earliest release (Coordinator::coordinate()).
  s.last_roll = 0.0;
  if (!requests.empty()) {
    s.last_roll = kInfiniteTime;
    for (const auto& q : requests) s.last_roll = std::min(s.last_roll, q.release_time);
  }
  s.startedAfresh();
  result.status = call.status;
  result.message = call.message;
  if (result.applied() && s.options.initial_improve_s > 0.0 && !std::isfinite(s.options.horizon_s) &&
      !requests.empty()) {
    improveFirstPlan(requests, result);
  }
  return result;
}

// SessionOptions::initial_improve_s: the improver on the coordinator's first
// plan; adopted through seed() (validated there) when it is cheaper.
void FleetSession::improveFirstPlan(const std::vector<planning::Request>& requests, StartResult& result) {
  Impl& s = *impl_;
  const track::TrackMap& map = s.config.track;
  planning::FleetPlan plan{{}, reservation::ReservationTable(map, s.config.kinematics)};
  for (const planning::Request& q : requests) {
    planning::RobotPlan robot;
    robot.robot = q.robot;
    robot.priority = q.priority;
    const timing::Itinerary& it = s.coordinator.itinerary(q.robot);
    const RobotStatus status = s.coordinator.status(q.robot);
    if (status == RobotStatus::Planned) {
      robot.status = planning::PlanStatus::Success;
      robot.itinerary = it;
      plan.reservations.reserve(it);
    } else {
      // Held or without a route: it stands at its start, as FleetPlanner's failures do.
      robot.status = status == RobotStatus::NoRoute ? planning::PlanStatus::NoPath
                                                    : planning::PlanStatus::WindowInfeasible;
      const Time since = it.empty() ? q.release_time : it.visits.front().t_in;
      robot.itinerary.robot = q.robot;
      robot.itinerary.priority = q.priority;
      robot.itinerary.visits = {timing::Visit{q.start, since, kInfiniteTime}};
      robot.itinerary.departure = kInfiniteTime;
      robot.itinerary.arrival = kInfiniteTime;
      robot.itinerary.travel_time = 0.0;
      plan.reservations.holdStation(q.robot, q.start, since);
    }
    plan.robots.push_back(std::move(robot));
  }
  planning::recountFigures(plan);
  planning::TimeWindowPlanner planner(planning::TimeWindowPlanner::Configuration(map, s.config.kinematics));
  planning::ImproverOptions options;
  options.time_limit_s = s.options.initial_improve_s;
  options.interrupt_flag = &s.stop;
  result.improvement = planning::PlanImprover(planner).improve(requests, plan, options);
  const planning::ImprovementStats& stats = result.improvement;
  const bool cheaper = stats.final_failures < stats.first_failures ||
                       (stats.final_failures == stats.first_failures && stats.final_cost < stats.first_cost - 1e-9);
  if (!cheaper) return;
  // seed() validates the plan and adopts it at the earliest start, as start() opened it.
  result.improved = seed(plan, requests).applied();
}

SessionResult FleetSession::seed(const io::PlanDocument& plan, std::optional<Time> now) {
  Impl& s = *impl_;
  const auto& map = s.config.track;
  if (!sameKinematics(plan.kinematics, s.config.kinematics)) {
    return rejected("the plan's kinematics differ from the workshop's (" + s.config_label + ")");
  }
  if (!plan.closures.empty()) {
    return rejected("the plan has closures (faults): a session is seeded from a plan without faults");
  }
  std::vector<coordination::AdoptedRobot> robots;
  std::vector<timing::Itinerary> itineraries;
  std::map<RobotId, std::string> reasons;
  Time earliest = kInfiniteTime;
  for (const io::PlannedRobot& p : plan.robots) {
    const timing::Itinerary& it = p.itinerary;
    const std::string who = "robot " + std::to_string(it.robot);
    if (it.empty()) return rejected(who + " has no visits (it must at least stand somewhere)");
    for (const auto& v : it.visits) {
      if (v.station >= map.stationCount()) return rejected(who + ": a visit outside the map");
    }
    if (it.priority < 1) return rejected(who + ": priority must be >= 1, got " + std::to_string(it.priority));
    coordination::AdoptedRobot a;
    a.itinerary = it;
    a.request.robot = it.robot;
    a.request.priority = it.priority;
    a.request.start = it.start();
    switch (p.status) {
      case io::PlanRobotStatus::Success:
        a.status = RobotStatus::Planned;
        a.request.goal = it.goal();
        break;
      case io::PlanRobotStatus::Held:
        if (p.goal == common::kNoStation) {
          return rejected(who + " is held and the plan does not say its goal");
        }
        a.status = RobotStatus::Held;
        a.request.goal = p.goal;
        break;
      case io::PlanRobotStatus::NoRoute:
        a.status = RobotStatus::NoRoute;
        a.request.goal = p.goal == common::kNoStation ? it.start() : p.goal;
        break;
      case io::PlanRobotStatus::Faulted:
      case io::PlanRobotStatus::Stranded:
        return rejected(who + " is " + io::toString(p.status) +
                        ": a session is seeded from a plan without faults");
    }
    if (a.request.goal >= map.stationCount()) return rejected(who + ": goal outside the map");
    // The release is not in the file: the arrival less the travel time (the
    // file's "time"), no earlier than it stands there; a robot without a plan
    // is free to go from then on.
    const timing::Visit& first = it.visits.front();
    Time release = first.t_in;
    if (a.status == RobotStatus::Planned && std::isfinite(it.arrival) && std::isfinite(it.travel_time)) {
      release = std::max(release, it.arrival - it.travel_time);
      if (it.visits.size() > 1) release = std::min(release, first.t_out - s.model.startExit());
      release = std::max(release, first.t_in);
    }
    a.request.release_time = release;
    earliest = std::min(earliest, first.t_in);
    if (!p.reason.empty()) reasons[it.robot] = p.reason;
    itineraries.push_back(it);
    robots.push_back(std::move(a));
  }
  const auto report = validation::validate(map, s.config.kinematics, itineraries, {});
  if (!report.ok()) {
    return rejected("the plan is not conflict-free: " + report.summary() + "; " +
                    report.violations.front().describe(map));
  }
  const Time at = now.value_or(std::isfinite(earliest) ? earliest : 0.0);
  if (!std::isfinite(at)) return rejected("time must be finite, got " + fmt(at));
  SessionResult result = s.coordinate([&] {
    s.coordinator.adopt(robots, at);
    return coordination::EventResult{};
  });
  if (!result.applied()) return result;
  result.coordinated = false;  // nothing was coordinated: the plan is taken as it is
  result.event.event = "seeded with " + std::to_string(robots.size()) + " robots at " + fmt(at) + " s";
  result.event.time = at;
  s.startedAfresh();
  s.last_roll = at;
  s.reasons = std::move(reasons);
  if (!plan.config.empty()) s.config_label = plan.config;
  return result;
}

SessionResult FleetSession::seed(const planning::FleetPlan& plan, const std::vector<planning::Request>& requests,
                                std::optional<Time> now) {
  std::map<RobotId, StationIndex> goal;
  for (const auto& q : requests) goal[q.robot] = q.goal;
  io::PlanDocument document;
  document.config = impl_->config_label;
  document.kinematics = impl_->config.kinematics;
  for (const planning::RobotPlan& robot : plan.robots) {
    const io::PlanOutcome outcome = io::planStatus(robot.status);
    const auto found = goal.find(robot.robot);
    document.robots.push_back(io::PlannedRobot{robot.itinerary, outcome.status, outcome.reason,
                                               found == goal.end() ? common::kNoStation : found->second});
  }
  return seed(document, now);
}

io::PlanDocument FleetSession::planDocument() const {
  const Impl& s = *impl_;
  io::PlanDocument document;
  document.config = s.config_label;
  document.kinematics = s.config.kinematics;
  document.closures = s.coordinator.closures();
  for (const RobotId id : s.coordinator.robots()) {
    io::PlannedRobot robot;
    robot.itinerary = s.coordinator.itinerary(id);
    robot.status = io::planStatus(s.coordinator.status(id)).status;
    const auto reason = s.reasons.find(id);
    if (reason != s.reasons.end()) robot.reason = reason->second;
    robot.goal = s.coordinator.request(id).goal;
    document.robots.push_back(std::move(robot));
  }
  return document;
}

void FleetSession::writePlan(std::ostream& out) const { io::writePlanJson(out, planDocument(), map()); }

// ---------------------------------------------------------------- events --

SessionResult FleetSession::robotLate(RobotId robot, StationIndex where, Duration delay, std::optional<Time> now) {
  Impl& s = *impl_;
  if (!s.known(robot)) return rejected("unknown robot " + std::to_string(robot));
  if (const auto bad = s.checkStation(where, "late")) return *bad;
  if (s.coordinator.status(robot) != RobotStatus::Planned) {
    return rejected("robot " + std::to_string(robot) + " is " +
                    coordination::toString(s.coordinator.status(robot)) + ", not underway");
  }
  if (!(std::isfinite(delay) && delay > 0.0)) return rejected("delay must be finite and > 0, got " + fmt(delay));
  Time t = 0.0;
  if (now) {
    t = *now;
  } else {
    // When it comes into `where`, as the coordinator takes it.
    const auto& visits = s.coordinator.itinerary(robot).visits;
    std::size_t w = 0;
    while (w + 1 < visits.size() && !(visits[w].station == where && visits[w].t_in >= s.coordinator.now())) ++w;
    if (w + 1 >= visits.size()) {
      return rejected(s.stationText(where) + " is not on robot " + std::to_string(robot) +
                      "'s remaining route (before its goal)");
    }
    t = visits[w].t_in;
  }
  if (const auto bad = s.checkEvent(robot, t)) return *bad;
  return s.coordinate([&] { return s.coordinator.robotLate(robot, where, delay, now); });
}

SessionResult FleetSession::robotFault(RobotId robot, Time now, const std::optional<RailPosition>& where) {
  Impl& s = *impl_;
  if (const auto bad = s.checkEvent(robot, now)) return *bad;
  if (s.coordinator.status(robot) == RobotStatus::Faulted) {
    return rejected("robot " + std::to_string(robot) + " is already faulted");
  }
  std::optional<coordination::StopPlace> place;
  if (where) {
    const auto found = s.stopPlace(robot, *where);
    if (!found) return rejected(found.error);
    place = found.place;
  }
  return s.coordinate([&] { return s.coordinator.robotFault(robot, now, place); });
}

SessionResult FleetSession::faultCleared(RobotId robot, Time now) {
  Impl& s = *impl_;
  if (const auto bad = s.checkEvent(robot, now)) return *bad;
  if (s.coordinator.status(robot) != RobotStatus::Faulted) {
    return rejected("robot " + std::to_string(robot) + " is " +
                    coordination::toString(s.coordinator.status(robot)) + ", not faulted");
  }
  return s.coordinate([&] { return s.coordinator.faultCleared(robot, now); });
}

SessionResult FleetSession::addRequest(const planning::Request& request, Time now) {
  Impl& s = *impl_;
  const std::string who = "robot " + std::to_string(request.robot);
  if (const auto bad = s.checkStation(request.start, "start")) return *bad;
  if (const auto bad = s.checkStation(request.goal, "goal")) return *bad;
  if (request.priority < 1) return rejected(who + ": priority must be >= 1, got " + std::to_string(request.priority));
  if (!std::isfinite(request.release_time)) return rejected(who + ": release must be finite");
  if (const auto bad = s.checkEvent(request.robot, now, false)) return *bad;
  if (!track::reachableDriving(s.config.track, s.component, request.start, request.goal)) {
    return rejected("no route from " + s.stationText(request.start) + " to " + s.stationText(request.goal));
  }
  // The coordinator's refusals, checked here because it would record the
  // event's time before making some of them.
  const Time release = std::max(now, request.release_time);
  if (s.known(request.robot)) {
    const auto& it = s.coordinator.itinerary(request.robot);
    if (s.coordinator.status(request.robot) != RobotStatus::Planned || it.empty() ||
        it.visits.back().t_out != kInfiniteTime || it.visits.back().station != request.start) {
      return rejected(who + " is not parked at " + s.stationText(request.start));
    }
    if (it.arrival > release) return rejected(who + " is still underway at " + fmt(release) + " s");
  } else {
    const auto permanent = s.coordinator.table().permanentHold(request.start);
    if (permanent && permanent->t_in <= release) {
      return rejected(s.stationText(request.start) + " is taken by robot " + std::to_string(permanent->robot));
    }
  }
  return s.coordinate([&] { return s.coordinator.addRequest(request, now); });
}

SessionResult FleetSession::removeRobot(RobotId robot, Time now) {
  Impl& s = *impl_;
  if (const auto bad = s.checkEvent(robot, now)) return *bad;
  SessionResult result = s.coordinate([&] { return s.coordinator.removeRobot(robot, now); });
  if (result.applied()) {
    s.reasons.erase(robot);
    s.trackers.erase(robot);
  }
  return result;
}

SessionResult FleetSession::tick(Time now) {
  Impl& s = *impl_;
  if (const auto bad = s.checkEvent(0, now, false)) return *bad;
  if (!(now >= nextRoll())) return SessionResult{};
  SessionResult result = s.coordinate([&] { return s.coordinator.advanceHorizon(now); });
  if (result.applied()) s.last_roll = now;
  return result;
}

SessionResult FleetSession::reportPosition(RobotId robot, const RailPosition& position, Time t) {
  Impl& s = *impl_;
  if (const auto bad = s.checkEvent(robot, t)) return *bad;
  const auto& map = s.config.track;
  const bool at_station = position.station != common::kNoStation;
  const bool on_segment = position.segment != common::kNoSegment;
  if (at_station == on_segment) {
    return rejected(std::string("a position is a station or a segment with an offset, not ") +
                    (at_station ? "both" : "neither"));
  }
  if (at_station) {
    if (const auto bad = s.checkStation(position.station, "position")) return *bad;
  } else if (position.segment >= map.segmentCount()) {
    return rejected("position: segment index " + std::to_string(position.segment) + " is outside the map (" +
                    std::to_string(map.segmentCount()) + " segments)");
  }
  if (s.coordinator.status(robot) != RobotStatus::Planned) {
    SessionResult result;
    result.check = s.notUnderway(robot);
    return result;
  }
  std::optional<ExecutionCheck> check;
  try {
    check = s.monitor.check(s.coordinator.itinerary(robot), position, t);
  } catch (const std::invalid_argument& error) {
    return rejected(error.what());
  }
  if (!check) {
    const std::string where =
        at_station ? s.stationText(position.station)
                   : "segment " + std::to_string(map.station(map.segment(position.segment).a).id) + "-" +
                         std::to_string(map.station(map.segment(position.segment).b).id);
    return rejected("robot " + std::to_string(robot) + " reported " + where + ", which is not on its route");
  }
  return s.monitored(robot, *check, t);
}

SessionResult FleetSession::reportFix(RobotId robot, Time t, const common::Point2& fix_m,
                                      const Eigen::Matrix2d& covariance) {
  Impl& s = *impl_;
  if (const auto bad = s.checkEvent(robot, t)) return *bad;
  if (!fix_m.allFinite() || !covariance.allFinite()) return rejected("the fix must be finite");
  if (std::abs(covariance(0, 1) - covariance(1, 0)) > 1e-12 * std::max(1.0, covariance.cwiseAbs().maxCoeff()) ||
      !(covariance(0, 0) > 0.0) ||
      !(covariance(0, 0) * covariance(1, 1) - covariance(0, 1) * covariance(1, 0) > 0.0)) {
    return rejected("the fix's covariance must be symmetric positive definite");
  }
  if (s.coordinator.status(robot) != RobotStatus::Planned) {
    SessionResult result;
    result.check = s.notUnderway(robot);
    return result;
  }
  const timing::Itinerary& it = s.coordinator.itinerary(robot);
  if (it.visits.size() < 2) {  // a plan that does not move: nothing to localize along
    SessionResult result;
    result.check = s.notUnderway(robot);
    return result;
  }
  auto found = s.trackers.find(robot);
  if (found != s.trackers.end() && !sameVisits(found->second.visits, it.visits)) {
    s.trackers.erase(found);
    found = s.trackers.end();
  }
  if (found == s.trackers.end()) {
    if (!s.snapper) s.snapper = std::make_shared<const localization::TrackSnapper>(s.config.track);
    try {
      Impl::Tracker tracker{it.visits,
                            localization::RailLocalizer(s.snapper, session::plannedRoute(s.config.track, s.model, it),
                                                        s.options.localizer),
                            -kInfiniteTime};
      found = s.trackers.emplace(robot, std::move(tracker)).first;
    } catch (const std::invalid_argument& error) {  // SessionOptions::localizer out of range
      return rejected(error.what());
    }
  }
  if (t < found->second.last_fix) return outOfOrder(t, found->second.last_fix);
  localization::FixUpdate update;
  try {
    update = found->second.localizer.update(t, fix_m, covariance);
  } catch (const std::invalid_argument& error) {
    return rejected(error.what());
  }
  found->second.last_fix = t;
  if (update.outcome == localization::FixOutcome::RejectedOutlier ||
      update.outcome == localization::FixOutcome::RejectedOffTrack) {
    SessionResult result;
    result.fix = update;
    return result;
  }
  // The filtered point on the rail, placed on the plan as a reported
  // position is (nearest to where the plan has the robot now), not the
  // filter's own arc length: on a route that turns back in a spur the two
  // legs over one segment are the same rail, and the filter's prediction can
  // pick the wrong one.
  const auto check = s.monitor.check(it, RailPosition::fromEstimate(update.estimate, s.config.track), t);
  if (!check) {  // (the estimate is always on a leg of the route)
    SessionResult result;
    result.fix = update;
    return result;
  }
  return s.monitored(robot, *check, t, update);
}

void FleetSession::interrupt() {
  impl_->interrupted.store(true);
  impl_->stop.store(true);
}

// ----------------------------------------------------------------- state --

const coordination::Coordinator& FleetSession::coordinator() const { return impl_->coordinator; }
const track::WorkshopConfig& FleetSession::config() const { return impl_->config; }
const track::TrackMap& FleetSession::map() const { return impl_->config.track; }
const SessionOptions& FleetSession::options() const { return impl_->options; }
const PlanEpoch& FleetSession::epoch() const { return impl_->epoch; }
std::vector<timing::Itinerary> FleetSession::itineraries() const { return impl_->coordinator.itineraries(); }
Time FleetSession::now() const { return impl_->coordinator.now(); }

Time FleetSession::nextRoll() const {
  const Impl& s = *impl_;
  if (!std::isfinite(s.options.horizon_s)) return kInfiniteTime;
  return s.last_roll + s.options.rollPeriod();
}

Time FleetSession::horizonEnd() const { return impl_->coordinator.horizonEnd(); }

std::optional<StationIndex> FleetSession::station(common::StationId id) const {
  return impl_->config.track.findStation(id);
}

std::optional<localization::PlannedRoute> FleetSession::plannedRoute(RobotId robot) const {
  const Impl& s = *impl_;
  if (!s.known(robot)) return std::nullopt;
  return session::plannedRoute(s.config.track, s.model, s.coordinator.itinerary(robot));
}

}  // namespace rail_planner::session
