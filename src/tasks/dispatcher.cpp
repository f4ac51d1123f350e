#include "rail_planner/tasks/dispatcher.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tasks/internal/solver.hpp"

namespace rail_planner::tasks {

namespace {

using Clock = std::chrono::steady_clock;

std::string text(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void checkOptions(const DispatchOptions& options) {
  if (options.regret_k < 2) {
    throw std::invalid_argument("[Dispatcher] regret_k must be >= 2, got " + std::to_string(options.regret_k));
  }
  if (!(options.time_budget_s >= 0.0)) {
    throw std::invalid_argument("[Dispatcher] time_budget_s must be >= 0, got " + text(options.time_budget_s));
  }
  if (!std::isfinite(options.tardiness_weight) || options.tardiness_weight < 0.0) {
    throw std::invalid_argument("[Dispatcher] tardiness_weight must be finite and >= 0");
  }
}

void checkSetup(const track::TrackMap& map, const DeliverySetup& setup) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("[Dispatcher] " + what); };
  std::set<std::string> names;
  for (const Material& m : setup.materials) {
    if (m.name.empty()) fail("a material without a name");
    if (!names.insert(m.name).second) fail("duplicate material \"" + m.name + "\"");
    if (!std::isfinite(m.unit_kg) || m.unit_kg <= 0.0) fail("material \"" + m.name + "\": unit_kg must be > 0");
  }
  if (setup.depots.empty()) fail("no depots");
  std::set<common::StationIndex> stations;
  for (const Depot& d : setup.depots) {
    if (d.station >= map.stationCount()) fail("depot station index " + std::to_string(d.station) + " is outside the map");
    if (!stations.insert(d.station).second) fail("two depots at station index " + std::to_string(d.station));
    if (d.stocks.empty()) fail("a depot that stocks nothing");
    for (const std::string& m : d.stocks) {
      if (names.count(m) == 0) fail("a depot stocks unknown material \"" + m + "\"");
    }
  }
  std::set<common::RobotId> ids;
  for (const DeliveryRobot& r : setup.robots) {
    if (!ids.insert(r.id).second) fail("duplicate robot " + std::to_string(r.id));
    if (r.start >= map.stationCount() || r.home >= map.stationCount()) {
      fail("robot " + std::to_string(r.id) + ": start or home outside the map");
    }
    if (!std::isfinite(r.payload_kg) || r.payload_kg <= 0.0) {
      fail("robot " + std::to_string(r.id) + ": payload_kg must be > 0");
    }
    if (r.priority < 1) fail("robot " + std::to_string(r.id) + ": priority must be >= 1");
  }
  const Dwell& w = setup.dwell;
  if (!std::isfinite(w.load_s) || !std::isfinite(w.unload_s) || w.load_s < 0.0 || w.unload_s < 0.0) {
    fail("dwell times must be finite and >= 0");
  }
}

std::vector<common::StationIndex> depotStations(const DeliverySetup& setup) {
  std::vector<common::StationIndex> out;
  for (const Depot& d : setup.depots) out.push_back(d.station);
  return out;
}

}  // namespace

struct Dispatcher::State {
  struct Robot {
    DeliveryRobot spec;
    bool active = true;
    common::StationIndex position = common::kNoStation;
    common::Time ready = 0.0;
    std::vector<PlannedDelivery> started;  ///< fixed, in order
    std::vector<int> route;                ///< pending deliveries, in order
  };

  State(const track::TrackMap& m, const track::Kinematics& k, DeliverySetup s, DispatchOptions o)
      : map(&m), kinematics(k), setup(std::move(s)), options(o),
        times(m, k, depotStations(setup), o.travel_times) {
    std::sort(setup.robots.begin(), setup.robots.end(),
              [](const DeliveryRobot& a, const DeliveryRobot& b) { return a.id < b.id; });
    for (const DeliveryRobot& r : setup.robots) {
      robots.push_back(Robot{r, true, r.start, 0.0, {}, {}});
      max_payload_kg = std::max(max_payload_kg, r.payload_kg);
    }
    for (const Material& m : setup.materials) unit_kg[m.name] = m.unit_kg;
    assignment.objective = options.objective;
  }

  const track::TrackMap* map;
  track::Kinematics kinematics;
  DeliverySetup setup;
  DispatchOptions options;
  TravelTimes times;
  std::map<std::string, double> unit_kg;
  double max_payload_kg = 0.0;

  std::vector<PlannedDelivery> deliveries;  ///< every delivery made, by number (times unset)
  std::vector<internal::Job> jobs;          ///< parallel to deliveries
  std::vector<Robot> robots;                ///< by id
  std::vector<int> unassigned;
  std::set<std::int64_t> notification_ids;
  common::Time now = -common::kInfiniteTime;
  Assignment assignment;

  void checkTime(common::Time t, const char* method) const {
    if (!std::isfinite(t) || t < now) {
      throw std::invalid_argument(std::string("[Dispatcher::") + method + "] now " + text(t) +
                                  " is not finite or before the last call (" + text(now) + ")");
    }
  }

  Robot& robot(common::RobotId id, const char* method) {
    for (Robot& r : robots) {
      if (r.spec.id == id) return r;
    }
    throw std::invalid_argument(std::string("[Dispatcher::") + method + "] unknown robot " + std::to_string(id));
  }

  internal::Instance instance(common::Time at) const {
    internal::Instance in;
    in.times = &times;
    in.dwell = setup.dwell;
    in.objective = options.objective;
    in.tardiness_weight = options.tardiness_weight;
    in.now = at;
    in.jobs = jobs;
    for (const Robot& r : robots) in.vehicles.push_back({r.active, r.position, r.ready, r.spec.payload_kg});
    return in;
  }

  PlannedDelivery planned(const internal::Instance& in, int j, const internal::JobTimes& t) const {
    PlannedDelivery d = deliveries[static_cast<std::size_t>(j)];
    d.from = t.from;
    d.depot = times.depot(t.depot);
    d.depart = t.depart;
    d.load_start = t.load_start;
    d.load_end = t.load_start + in.dwell.load_s;
    d.arrive = t.arrive;
    d.complete = t.complete;
    d.lateness = d.due ? std::max(0.0, d.complete - *d.due) : 0.0;
    return d;
  }

  /// Deliveries a robot set off for before t become started (fixed), as last planned.
  void commit(common::Time t) {
    if (!std::isfinite(now)) return;
    const internal::Instance in = instance(now);
    for (std::size_t v = 0; v < robots.size(); ++v) {
      Robot& r = robots[v];
      if (!r.active || r.route.empty()) continue;
      const std::vector<internal::JobTimes> sched = internal::schedule(in, v, r.route);
      std::size_t k = 0;
      for (; k < sched.size() && sched[k].depart < t - common::kTimeEpsilon; ++k) {
        PlannedDelivery d = planned(in, r.route[k], sched[k]);
        d.started = true;
        r.started.push_back(d);
        r.position = d.workstation;
        r.ready = d.complete;
      }
      r.route.erase(r.route.begin(), r.route.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }

  /// Splits a notification into deliveries that the largest payload holds.
  void addDeliveries(const Notification& n, std::vector<int>& fresh) {
    const double unit = unit_kg.at(n.material);
    const int per_trip = static_cast<int>(std::floor((max_payload_kg + 1e-9) / unit));
    const int trip_units = per_trip >= 1 ? per_trip : n.quantity;
    const int parts = (n.quantity + trip_units - 1) / trip_units;
    for (int p = 0; p < parts; ++p) {
      PlannedDelivery d;
      d.delivery = deliveries.size();
      d.notification = n.id;
      d.part = p + 1;
      d.parts = parts;
      d.material = n.material;
      d.units = std::min(trip_units, n.quantity - p * trip_units);
      d.load_kg = d.units * unit;
      d.workstation = n.workstation;
      d.release = n.release_s;
      d.due = n.due_s;
      internal::Job job;
      job.workstation = n.workstation;
      job.load_kg = d.load_kg;
      job.release = n.release_s;
      job.due = n.due_s.value_or(common::kInfiniteTime);
      for (std::size_t slot = 0; slot < setup.depots.size(); ++slot) {
        const auto& stocks = setup.depots[slot].stocks;
        if (std::find(stocks.begin(), stocks.end(), n.material) == stocks.end()) continue;
        const common::Duration t = times.time(slot, n.workstation);
        if (std::isfinite(t)) job.sources.emplace_back(slot, t);
      }
      fresh.push_back(static_cast<int>(deliveries.size()));
      deliveries.push_back(std::move(d));
      jobs.push_back(std::move(job));
    }
  }

  /// Plans `fresh` and the unassigned deliveries into the routes, then improves.
  void optimise(std::vector<int> fresh, common::Time t, Clock::time_point call_start) {
    now = t;
    std::map<int, std::size_t> owner_before;
    for (std::size_t v = 0; v < robots.size(); ++v) {
      for (const int j : robots[v].route) owner_before[j] = v;
    }
    fresh.insert(fresh.end(), unassigned.begin(), unassigned.end());
    const internal::Instance in = instance(t);
    std::vector<std::vector<int>> routes;
    for (const Robot& r : robots) routes.push_back(r.route);
    internal::Solution solution(in, std::move(routes));
    DispatchStats stats;
    const bool greedy = options.algorithm == Algorithm::Greedy;
    unassigned = greedy ? internal::greedyAppend(solution, fresh)
                        : internal::regretInsert(solution, fresh, options.regret_k);
    stats.construction_s = std::chrono::duration<double>(Clock::now() - call_start).count();
    stats.construction_objective = solution.value().primary;
    if (!greedy) {
      internal::Budget budget;
      const double budget_s = std::min(options.time_budget_s, 1e7);
      budget.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(budget_s));
      if (options.deadline && *options.deadline < budget.deadline) {
        budget.deadline = *options.deadline;
        budget.deadline_is_callers = true;
      }
      budget.interrupt = options.interrupt_flag;
      budget.max_evaluations = options.max_evaluations;
      budget.max_rounds = options.max_rounds;
      const internal::ImproveStats improved =
          internal::improve(solution, budget, options.regret_k, options.seed);
      stats.evaluations = improved.evaluations;
      stats.improvements = improved.improvements;
      stats.rounds = improved.rounds;
      stats.stop = improved.stop;
    }
    for (std::size_t v = 0; v < robots.size(); ++v) {
      robots[v].route = solution.routes()[v];
      for (const int j : robots[v].route) {
        const auto it = owner_before.find(j);
        if (it != owner_before.end() && it->second != v) ++stats.reassigned;
      }
    }
    assemble(in);
    assignment.stats = stats;
    assignment.stats.reassigned += fault_moved;
    fault_moved = 0;
    assignment.stats.runtime_s = std::chrono::duration<double>(Clock::now() - call_start).count();
  }

  void assemble(const internal::Instance& in) {
    Assignment a;
    a.objective = options.objective;
    a.now = now;
    double flow = 0.0;
    for (std::size_t v = 0; v < robots.size(); ++v) {
      const Robot& r = robots[v];
      RobotSchedule s;
      s.robot = r.spec.id;
      s.priority = r.spec.priority;
      s.name = r.spec.name;
      s.active = r.active;
      s.home = r.spec.home;
      s.deliveries = r.started;
      const std::vector<internal::JobTimes> sched = internal::schedule(in, v, r.route);
      for (std::size_t k = 0; k < sched.size(); ++k) s.deliveries.push_back(planned(in, r.route[k], sched[k]));
      for (std::size_t k = 0; k < s.deliveries.size(); ++k) {
        const PlannedDelivery& d = s.deliveries[k];
        const bool after_unload = k > 0 && s.deliveries[k - 1].workstation == d.from;
        if (d.from != d.depot) {
          s.legs.push_back({d.from, d.depot, d.depart, after_unload ? setup.dwell.unload_s : 0.0,
                            Leg::Purpose::ToDepot, d.delivery});
        }
        s.legs.push_back({d.depot, d.workstation, d.load_end, setup.dwell.load_s,
                          Leg::Purpose::ToWorkstation, d.delivery});
        ++a.deliveries;
        a.sum_of_completions += d.complete;
        a.makespan = std::max(a.makespan, d.complete);
        flow += d.complete - d.release;
        if (d.lateness > 0.0) {
          ++a.late;
          a.total_lateness += d.lateness;
        }
        s.completion = d.complete;
      }
      if (r.active && !s.deliveries.empty() && s.deliveries.back().workstation != r.spec.home) {
        s.legs.push_back({s.deliveries.back().workstation, r.spec.home, s.completion,
                          setup.dwell.unload_s, Leg::Purpose::Home, s.deliveries.back().delivery});
      }
      a.robots.push_back(std::move(s));
    }
    a.mean_flow_time = a.deliveries > 0 ? flow / static_cast<double>(a.deliveries) : 0.0;
    double active_payload = 0.0;
    for (const Robot& r : robots) {
      if (r.active) active_payload = std::max(active_payload, r.spec.payload_kg);
    }
    for (const int j : unassigned) {
      UnassignedDelivery u;
      u.delivery = deliveries[static_cast<std::size_t>(j)];
      const auto& map_ref = *map;
      if (u.delivery.load_kg > active_payload + 1e-9) {
        u.reason = "no active robot carries " + text(u.delivery.load_kg) + " kg";
      } else {
        u.reason = "no robot reaches workstation " +
                   std::to_string(map_ref.station(u.delivery.workstation).id) + " via a depot with " +
                   u.delivery.material;
      }
      a.unassigned.push_back(std::move(u));
    }
    assignment = std::move(a);
  }

  std::size_t fault_moved = 0;
};

Dispatcher::Dispatcher(const track::TrackMap& map, const track::Kinematics& kinematics,
                       DeliverySetup setup, DispatchOptions options) {
  checkOptions(options);
  checkSetup(map, setup);
  state_ = std::make_unique<State>(map, kinematics, std::move(setup), options);
}

Dispatcher::~Dispatcher() = default;
Dispatcher::Dispatcher(const Dispatcher& other) : state_(std::make_unique<State>(*other.state_)) {}
Dispatcher& Dispatcher::operator=(const Dispatcher& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
Dispatcher::Dispatcher(Dispatcher&&) noexcept = default;
Dispatcher& Dispatcher::operator=(Dispatcher&&) noexcept = default;

const Assignment& Dispatcher::addNotifications(const std::vector<Notification>& notifications,
                                               common::Time now) {
  const auto start = Clock::now();
  State& s = *state_;
  s.checkTime(now, "addNotifications");
  std::set<std::int64_t> ids;
  for (const Notification& n : notifications) {
    const std::string which = "[Dispatcher::addNotifications] notification " + std::to_string(n.id);
    if (s.notification_ids.count(n.id) != 0 || !ids.insert(n.id).second) {
      throw std::invalid_argument(which + ": duplicate id");
    }
    if (n.workstation >= s.map->stationCount()) throw std::invalid_argument(which + ": workstation outside the map");
    bool stocked = false;
    for (const Depot& d : s.setup.depots) {
      stocked = stocked || std::find(d.stocks.begin(), d.stocks.end(), n.material) != d.stocks.end();
    }
    if (!stocked) throw std::invalid_argument(which + ": no depot stocks \"" + n.material + "\"");
    if (n.quantity < 1) throw std::invalid_argument(which + ": quantity must be >= 1");
    if (!std::isfinite(n.release_s) || n.release_s < 0.0) {
      throw std::invalid_argument(which + ": release must be finite and >= 0");
    }
    if (n.due_s && (!std::isfinite(*n.due_s) || *n.due_s < n.release_s)) {
      throw std::invalid_argument(which + ": due must be finite and not before the release");
    }
  }
  s.commit(now);
  std::vector<int> fresh;
  for (const Notification& n : notifications) {
    s.notification_ids.insert(n.id);
    s.addDeliveries(n, fresh);
  }
  s.optimise(std::move(fresh), now, start);
  return s.assignment;
}

const Assignment& Dispatcher::robotFaulted(common::RobotId robot, common::Time now) {
  const auto start = Clock::now();
  State& s = *state_;
  s.checkTime(now, "robotFaulted");
  State::Robot& r = s.robot(robot, "robotFaulted");
  if (!r.active) throw std::invalid_argument("[Dispatcher::robotFaulted] robot " + std::to_string(robot) + " is already faulted");
  s.commit(now);
  std::vector<int> fresh = r.route;
  r.route.clear();
  // Its load is stuck with it: a delivery not complete by now starts over elsewhere.
  while (!r.started.empty() && r.started.back().complete > now) {
    fresh.insert(fresh.begin(), static_cast<int>(r.started.back().delivery));
    r.started.pop_back();
  }
  r.active = false;
  s.fault_moved = fresh.size();
  s.optimise(std::move(fresh), now, start);
  return s.assignment;
}

const Assignment& Dispatcher::robotRepaired(common::RobotId robot, common::StationIndex where,
                                            common::Time now) {
  const auto start = Clock::now();
  State& s = *state_;
  s.checkTime(now, "robotRepaired");
  State::Robot& r = s.robot(robot, "robotRepaired");
  if (r.active) throw std::invalid_argument("[Dispatcher::robotRepaired] robot " + std::to_string(robot) + " is not faulted");
  if (where >= s.map->stationCount()) throw std::invalid_argument("[Dispatcher::robotRepaired] station outside the map");
  s.commit(now);
  r.active = true;
  r.position = where;
  r.ready = now;
  s.optimise({}, now, start);
  return s.assignment;
}

const Assignment& Dispatcher::reoptimize(common::Time now) {
  const auto start = Clock::now();
  State& s = *state_;
  s.checkTime(now, "reoptimize");
  s.commit(now);
  s.optimise({}, now, start);
  return s.assignment;
}

const Assignment& Dispatcher::assignment() const { return state_->assignment; }
const DeliverySetup& Dispatcher::setup() const { return state_->setup; }
const DispatchOptions& Dispatcher::options() const { return state_->options; }
const TravelTimes& Dispatcher::travelTimes() const { return state_->times; }

void Dispatcher::setOptions(const DispatchOptions& options) {
  checkOptions(options);
  State& s = *state_;
  if (options.travel_times != s.options.travel_times) {
    throw std::invalid_argument("[Dispatcher::setOptions] the travel-time model is fixed at construction");
  }
  s.options = options;
}

}  // namespace rail_planner::tasks
