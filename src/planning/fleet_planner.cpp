#include "rail_planner/planning/fleet_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace rail_planner::planning {

using common::kInfiniteTime;
using common::Time;

std::vector<timing::Itinerary> FleetPlan::itineraries() const {
  std::vector<timing::Itinerary> out;
  out.reserve(robots.size());
  for (const RobotPlan& robot : robots) out.push_back(robot.itinerary);
  return out;
}

std::string FleetPlan::summary() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%zu/%zu planned, sum of arrivals %.3f s, makespan %.3f s, waiting %.3f s, "
                "%zu attempt%s, %.3f s",
                succeeded, robots.size(), sum_of_arrivals, makespan, total_waiting, attempts,
                attempts == 1 ? "" : "s", runtime_s);
  return buffer;
}

FleetPlanner::FleetPlanner(TimeWindowPlanner::Configuration configuration)
    : planner_(std::move(configuration)) {}

FleetPlan FleetPlanner::plan(const std::vector<Request>& requests, const FleetOptions& options) {
  const auto& config = planner_.configuration();
  const reservation::ReservationTable empty(config.map(), config.kinematics());
  return plan(requests, empty, options);
}

namespace {

using Clock = std::chrono::steady_clock;

struct Attempt {
  explicit Attempt(const reservation::ReservationTable& initial) : table(initial) {}
  reservation::ReservationTable table;
  std::vector<RobotPlan> plans;
  std::vector<std::size_t> order;  // request indices in the order they were planned
  std::size_t failures = 0;
  Time sum_of_arrivals = 0.0;
  std::size_t expansions = 0;
};

bool better(const Attempt& a, const Attempt& b) {
  if (a.failures != b.failures) return a.failures < b.failures;
  return a.sum_of_arrivals < b.sum_of_arrivals;
}

std::uint64_t hashOrder(const std::vector<std::size_t>& order) {
  std::uint64_t h = 1469598103934665603ull;
  for (const std::size_t i : order) {
    h ^= static_cast<std::uint64_t>(i) + 0x9e3779b97f4a7c15ull;
    h *= 1099511628211ull;
  }
  return h;
}

class AttemptRunner {
 public:
  AttemptRunner(TimeWindowPlanner& planner, const std::vector<Request>& requests,
                const std::unordered_map<common::RobotId, std::size_t>& index_of_robot,
                const FleetOptions& options, Time epoch, Clock::time_point deadline)
      : planner_(planner),
        requests_(requests),
        index_of_robot_(index_of_robot),
        options_(options),
        epoch_(epoch),
        deadline_(deadline) {
    for (std::size_t i = 0; i < requests.size(); ++i) start_owner_.emplace(requests[i].start, i);
  }

  // With stop_at_failure the attempt ends at the first robot that fails
  // (before any repair or retry): a probe whose failures say whom to plan
  // first, not a plan.
  void run(Attempt& attempt, const std::vector<std::size_t>& order, bool stop_at_failure = false) {
    stop_at_failure_ = stop_at_failure;
    attempt_ = &attempt;
    state_.assign(requests_.size(), kUnplanned);
    attempt.plans.assign(requests_.size(), RobotPlan{});
    if (options_.unplanned_starts == UnplannedStarts::Held) {
      for (const Request& request : requests_) {
        attempt.table.holdStation(request.robot, request.start, epoch_);
      }
    }
    for (const std::size_t index : order) {
      planOne(index);
      if (stop_at_failure && attempt.failures > 0) return;
    }
    for (bool progress = options_.retry_failed_last; progress && attempt.failures > 0;) {
      progress = false;
      const std::vector<std::size_t> round = attempt.order;
      for (const std::size_t index : round) {
        const PlanStatus status = attempt.plans[index].status;
        if (status == PlanStatus::Success || status == PlanStatus::NoPath ||
            status == PlanStatus::Timeout || status == PlanStatus::Interrupted) {
          continue;
        }
        unplan(index);
        planOne(index);
        progress = progress || attempt.plans[index].status == PlanStatus::Success;
      }
    }
    for (std::size_t rank = 0; rank < attempt.order.size(); ++rank) {
      attempt.plans[attempt.order[rank]].rank = rank;
    }
  }

 private:
  static constexpr std::uint8_t kUnplanned = 0;
  static constexpr std::uint8_t kInProgress = 1;
  static constexpr std::uint8_t kDone = 2;

  TimeWindowPlanner::Result planNow(const Request& request) {
    TimeWindowPlanner::Result result;
    if (options_.interrupt_flag != nullptr && options_.interrupt_flag->load()) {
      result.status = PlanStatus::Interrupted;
      result.message = "interrupted before this robot was planned";
      return result;
    }
    const double remaining = std::chrono::duration<double>(deadline_ - Clock::now()).count();
    if (remaining <= 0.0) {
      result.status = PlanStatus::Timeout;
      result.message = "the fleet's time limit was used up before this robot was planned";
      return result;
    }
    Request plan_request = request;
    plan_request.standing_since = epoch_;
    TimeWindowPlanner::Options plan_options;
    plan_options.time_limit_s = remaining;
    plan_options.interrupt_flag = options_.interrupt_flag;
    plan_options.max_expansions = options_.max_expansions_per_robot;
    return planner_.plan(plan_request, attempt_->table, plan_options);
  }

  // Takes a planned (or failed) robot back to "not planned" (its
  // reservations stay in the table until planOne() releases them).
  void unplan(std::size_t index) {
    RobotPlan& plan = attempt_->plans[index];
    if (plan.status == PlanStatus::Success) {
      attempt_->sum_of_arrivals -= plan.itinerary.arrival;
    } else {
      --attempt_->failures;
    }
    state_[index] = kUnplanned;
    auto& order = attempt_->order;
    order.erase(std::find(order.begin(), order.end(), index));
  }

  // Lazy mode: a robot now stands at `station` for ever; every planned robot
  // whose route meets it is planned again.
  void repairAround(common::StationIndex station, std::size_t standing) {
    std::vector<std::size_t> victims;
    for (const reservation::StationHold& hold : attempt_->table.stationHolds(station)) {
      if (hold.kind != reservation::HoldKind::Visit) continue;
      const auto found = index_of_robot_.find(hold.robot);
      if (found == index_of_robot_.end() || found->second == standing) continue;
      if (state_[found->second] != kDone) continue;
      if (std::find(victims.begin(), victims.end(), found->second) == victims.end()) {
        victims.push_back(found->second);
      }
    }
    for (const std::size_t victim : victims) {
      if (state_[victim] != kDone) continue;  // replanned meanwhile by a nested repair
      unplan(victim);
      planOne(victim);
    }
  }

  // The robots not yet planned that stand on the route a robot would take if
  // they were not there (its goal included), in route order.
  std::vector<std::size_t> findBlockers(std::size_t index, std::size_t& expansions) {
    reservation::ReservationTable& table = attempt_->table;
    lifted_.clear();
    for (std::size_t other = 0; other < requests_.size(); ++other) {
      if (state_[other] == kUnplanned && table.release(requests_[other].robot)) lifted_.push_back(other);
    }
    TimeWindowPlanner::Result relaxed = planNow(requests_[index]);
    expansions += relaxed.expansions;
    for (const std::size_t other : lifted_) {
      table.holdStation(requests_[other].robot, requests_[other].start, epoch_);
    }
    std::vector<std::size_t> blockers;
    if (!relaxed) return blockers;
    for (const timing::Visit& visit : relaxed.itinerary.visits) {
      const auto owner = start_owner_.find(visit.station);
      if (owner == start_owner_.end() || owner->second == index) continue;
      if (state_[owner->second] != kUnplanned) continue;
      if (std::find(blockers.begin(), blockers.end(), owner->second) == blockers.end()) {
        blockers.push_back(owner->second);
      }
    }
    return blockers;
  }

  void planOne(std::size_t index) {
    if (state_[index] != kUnplanned) return;
    state_[index] = kInProgress;
    const Request& request = requests_[index];
    reservation::ReservationTable& table = attempt_->table;
    table.release(request.robot);
    TimeWindowPlanner::Result result = planNow(request);
    std::size_t expansions = result.expansions;
    if (options_.blockers_first && options_.unplanned_starts == UnplannedStarts::Held &&
        (result.status == PlanStatus::GoalBlocked || result.status == PlanStatus::WindowInfeasible)) {
      const std::vector<std::size_t> blockers = findBlockers(index, expansions);
      if (!blockers.empty()) {
        table.holdStation(request.robot, request.start, epoch_);
        for (const std::size_t blocker : blockers) planOne(blocker);
        table.release(request.robot);
        result = planNow(request);
        expansions += result.expansions;
      }
    }
    RobotPlan& plan = attempt_->plans[index];
    plan = RobotPlan{};
    plan.robot = request.robot;
    plan.priority = request.priority;
    plan.status = result.status;
    plan.message = result.message;
    plan.expansions = expansions;
    attempt_->expansions += expansions;
    if (result) {
      plan.itinerary = std::move(result.itinerary);
      table.reserve(plan.itinerary);
      attempt_->sum_of_arrivals += plan.itinerary.arrival;
    } else {
      // It has no route: it stays where it stands, for ever.
      table.holdStation(request.robot, request.start, epoch_);
      timing::Itinerary& standing = plan.itinerary;
      standing.robot = request.robot;
      standing.priority = request.priority;
      standing.visits = {timing::Visit{request.start, epoch_, kInfiniteTime}};
      standing.departure = kInfiniteTime;  // never leaves, never arrives
      standing.arrival = kInfiniteTime;
      standing.travel_time = 0.0;          // and travels nothing (metrics stay finite)
      ++attempt_->failures;
    }
    attempt_->order.push_back(index);
    state_[index] = kDone;
    if (!result && options_.unplanned_starts == UnplannedStarts::Lazy && !stop_at_failure_) {
      repairAround(request.start, index);
    }
  }

  TimeWindowPlanner& planner_;
  const std::vector<Request>& requests_;
  const std::unordered_map<common::RobotId, std::size_t>& index_of_robot_;
  const FleetOptions& options_;
  Time epoch_;
  Clock::time_point deadline_;
  Attempt* attempt_ = nullptr;
  std::vector<std::uint8_t> state_;
  std::unordered_map<common::StationIndex, std::size_t> start_owner_;
  std::vector<std::size_t> lifted_;
  bool stop_at_failure_ = false;
};

}  // namespace

FleetPlan FleetPlanner::plan(const std::vector<Request>& requests,
                             const reservation::ReservationTable& initial,
                             const FleetOptions& options) {
  const auto started = Clock::now();
  const auto& config = planner_.configuration();
  const track::TrackMap& map = config.map();
  if (&initial.map() != &map) {
    throw std::invalid_argument("[FleetPlanner::plan] the initial table is for another map");
  }
  std::unordered_map<common::RobotId, std::size_t> index_of_robot;
  std::unordered_set<common::StationIndex> starts;
  Time epoch = 0.0;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const Request& request = requests[i];
    if (request.start >= map.stationCount() || request.goal >= map.stationCount()) {
      throw std::invalid_argument("[FleetPlanner::plan] robot " + std::to_string(request.robot) +
                                  ": start or goal outside the map");
    }
    if (!std::isfinite(request.release_time)) {
      throw std::invalid_argument("[FleetPlanner::plan] robot " + std::to_string(request.robot) +
                                  ": release time must be finite");
    }
    if (!index_of_robot.emplace(request.robot, i).second) {
      throw std::invalid_argument("[FleetPlanner::plan] duplicate robot " +
                                  std::to_string(request.robot));
    }
    if (!starts.insert(request.start).second) {
      throw std::invalid_argument("[FleetPlanner::plan] two robots start at station " +
                                  std::to_string(map.station(request.start).id));
    }
    if (initial.hasReservations(request.robot)) {
      throw std::invalid_argument("[FleetPlanner::plan] the initial table already holds robot " +
                                  std::to_string(request.robot));
    }
    epoch = std::min(epoch, request.release_time);
  }

  const std::vector<std::size_t> order = priorityOrder(planner_, requests, options.order_rule);

  const double limit = std::isfinite(options.time_limit_s) ? std::max(0.0, options.time_limit_s) : 1e9;
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(limit));
  AttemptRunner runner(planner_, requests, index_of_robot, options, epoch, deadline);
  std::mt19937_64 random(options.seed);
  std::set<std::uint64_t> tried;

  // Fail fast: a first attempt that stops at its first failure, then one
  // that plans that robot first (the restart the failure would have cost,
  // without finishing a plan that is dropped). When that one fails too, the
  // usual first attempt and restarts follow as without fail_fast.
  std::size_t attempts = 0;
  std::size_t expansions = 0;
  Attempt best(initial);
  bool planned = false;
  if (options.fail_fast && options.max_restarts > 0 && options.unplanned_starts == UnplannedStarts::Lazy) {
    runner.run(best, order, true);
    ++attempts;
    expansions += best.expansions;
    planned = best.failures == 0;
    if (!planned && attempts <= options.max_restarts && Clock::now() < deadline) {
      // The robots planned so far are in best.order; the one that failed is its last.
      const std::size_t failed = best.order.back();
      std::vector<std::size_t> failed_first{failed};
      for (const std::size_t index : order) {
        if (index != failed) failed_first.push_back(index);
      }
      best = Attempt(initial);
      runner.run(best, failed_first);
      ++attempts;
      expansions += best.expansions;
      tried.insert(hashOrder(failed_first));
      planned = best.failures == 0;
    }
    if (!planned) best = Attempt(initial);
  }
  if (!planned) {
    runner.run(best, order);
    tried.insert(hashOrder(order));
    ++attempts;
    expansions += best.expansions;
  }
  const Attempt* last = &best;
  Attempt candidate(initial);
  while (last->failures > 0 && attempts <= options.max_restarts && Clock::now() < deadline &&
         !(options.interrupt_flag != nullptr && options.interrupt_flag->load())) {
    // Failed robots to the front, the rest after them in the last order.
    std::vector<std::size_t> failed;
    std::vector<std::size_t> rest;
    for (const std::size_t index : last->order) {
      (last->plans[index].status == PlanStatus::Success ? rest : failed).push_back(index);
    }
    std::vector<std::size_t> next = failed;
    next.insert(next.end(), rest.begin(), rest.end());
    if (!tried.insert(hashOrder(next)).second) {
      std::shuffle(failed.begin(), failed.end(), random);
      std::shuffle(rest.begin(), rest.end(), random);
      next = failed;
      next.insert(next.end(), rest.begin(), rest.end());
      tried.insert(hashOrder(next));
    }
    candidate = Attempt(initial);
    runner.run(candidate, next);
    ++attempts;
    expansions += candidate.expansions;
    if (better(candidate, best)) {
      std::swap(best, candidate);
      last = &best;
    } else {
      last = &candidate;
    }
  }

  FleetPlan plan{std::move(best.plans), std::move(best.table)};
  recountFigures(plan);
  plan.attempts = attempts;
  plan.expansions = expansions;
  plan.runtime_s = std::chrono::duration<double>(Clock::now() - started).count();
  return plan;
}

void recountFigures(FleetPlan& plan) {
  plan.succeeded = 0;
  plan.failures = 0;
  plan.sum_of_arrivals = 0.0;
  plan.sum_of_travel_times = 0.0;
  plan.makespan = 0.0;
  plan.total_waiting = 0.0;
  plan.total_distance_m = 0.0;
  plan.total_weighted_distance = 0.0;
  plan.total_turns = 0;
  for (const RobotPlan& robot : plan.robots) {
    if (robot.status != PlanStatus::Success) {
      ++plan.failures;
      continue;
    }
    const timing::Itinerary& itinerary = robot.itinerary;
    ++plan.succeeded;
    plan.sum_of_arrivals += itinerary.arrival;
    plan.sum_of_travel_times += itinerary.travel_time;
    plan.makespan = std::max(plan.makespan, itinerary.arrival);
    plan.total_waiting += itinerary.waiting;
    plan.total_distance_m += itinerary.distance_m;
    plan.total_weighted_distance += itinerary.weighted_distance;
    plan.total_turns += itinerary.turns;
  }
}

}  // namespace rail_planner::planning
