#include "rail_planner/planning/plan_improver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <numeric>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace rail_planner::planning {

using common::kInfiniteTime;
using common::Time;

const char* toString(NeighbourhoodKind kind) {
  switch (kind) {
    case NeighbourhoodKind::DelayedPath: return "delayed_path";
    case NeighbourhoodKind::Intersection: return "intersection";
    case NeighbourhoodKind::Random: return "random";
    case NeighbourhoodKind::PriorityOrder: return "priority_order";
  }
  return "unknown";
}

std::string ImprovementStats::summary() const {
  char buffer[256];
  const double change = first_cost > 0.0 ? 100.0 * (final_cost - first_cost) / first_cost : 0.0;
  std::snprintf(buffer, sizeof(buffer),
                "cost %.3f -> %.3f (%+.2f %%), failures %zu -> %zu, %zu of %zu neighbourhoods kept, "
                "last at %.3f s, %.3f s",
                first_cost, final_cost, change, first_failures, final_failures, improvements,
                iterations, last_improvement_s, runtime_s);
  return buffer;
}

PlanImprover::PlanImprover(TimeWindowPlanner& planner) : planner_(&planner) {}

namespace {

using Clock = std::chrono::steady_clock;

// Costs below this are equal (sums of arrivals in seconds).
constexpr double kCostEpsilon = 1e-7;

// Empty neighbourhoods drawn in a row after which the search ends.
constexpr std::size_t kEmptyDrawsToStop = 64;

// One improve() call: the plan, the solo routes, the ALNS state.
class Search {
 public:
  Search(TimeWindowPlanner& planner, const std::vector<Request>& requests, FleetPlan& plan,
         const ImproverOptions& options, Clock::time_point started)
      : planner_(planner),
        requests_(requests),
        plan_(plan),
        table_(plan.reservations),
        options_(options),
        started_(started),
        deadline_(started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                std::isfinite(options.time_limit_s) ? std::max(0.0, options.time_limit_s)
                                                                    : 1e9))),
        random_(options.seed),
        size_(std::min(options.neighbourhood_size, requests.size())) {
    const track::TrackMap& map = planner.configuration().map();
    for (std::size_t i = 0; i < requests.size(); ++i) index_of_robot_.emplace(requests[i].robot, i);
    for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
      if (map.neighbours(s).size() >= 3) junctions_.push_back(s);
    }
    for (std::size_t k = 0; k < kNeighbourhoodKindCount; ++k) weights_[k] = options.kinds[k] ? 1.0 : 0.0;
    if (junctions_.empty()) weights_[static_cast<std::size_t>(NeighbourhoodKind::Intersection)] = 0.0;
    // The priority order the plan was made in (the fleet planner's ranks;
    // ties, as after a restart that left ranks equal, by request order).
    order_.resize(requests.size());
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
      return plan.robots[a].rank < plan.robots[b].rank;
    });
    rank_of_.resize(requests.size());
    for (std::size_t r = 0; r < order_.size(); ++r) rank_of_[order_[r]] = r;
  }

  void run(ImprovementStats& stats) {
    stats_ = &stats;
    if (requests_.empty() || !planSolo()) return finish();
    if (std::accumulate(weights_.begin(), weights_.end(), 0.0) <= 0.0) return finish();  // nothing to draw
    std::vector<std::size_t> neighbourhood;
    std::size_t empty_draws = 0;
    while (!stopped()) {
      if (plan_.failures == 0 && totalDelay() <= kCostEpsilon) break;  // every robot on its solo time
      if (wholeFleetExhausted()) break;
      const NeighbourhoodKind kind = drawKind();
      neighbourhood.clear();
      collect(kind, neighbourhood);
      if (neighbourhood.empty()) {
        // Only an order move comes back empty (no delayed robot it can
        // raise); when that is all that is left to draw, stop.
        if (++empty_draws > kEmptyDrawsToStop) break;
        continue;
      }
      empty_draws = 0;
      const std::size_t k = static_cast<std::size_t>(kind);
      ++stats.tried[k];
      ++stats.iterations;
      // (With the whole fleet as the neighbourhood every kind is a restart.)
      const bool order_move = kind == NeighbourhoodKind::PriorityOrder && size_ < requests_.size();
      const bool delayed_first = kind == NeighbourhoodKind::DelayedPath && options_.delayed_first;
      const double gain = replan(neighbourhood, order_move, delayed_first);
      if (gain > 0.0) {
        ++stats.improved[k];
        ++stats.improvements;
        stats.last_improvement_s = elapsed();
      }
      weights_[k] = (1.0 - options_.reaction) * weights_[k] +
                    options_.reaction * gain / static_cast<double>(neighbourhood.size());
      weights_[k] = std::max(weights_[k], 1e-9);  // every kind stays drawable
      if (options_.progress != nullptr) options_.progress->fetch_add(1);
    }
    finish();
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

  bool interruptRaised() const {
    return options_.interrupt_flag != nullptr && options_.interrupt_flag->load();
  }

  bool stopped() {
    if (interruptRaised()) {
      stats_->interrupted = true;
      return true;
    }
    if (options_.max_iterations != 0 && stats_->iterations >= options_.max_iterations) return true;
    return Clock::now() >= deadline_;
  }

  void finish() {
    recountFigures(plan_);
    stats_->final_failures = plan_.failures;
    stats_->final_cost = plan_.sum_of_arrivals;
    stats_->weights = weights_;
    if (interruptRaised()) stats_->interrupted = true;
  }

  Request requestOf(std::size_t i) const {
    Request request = requests_[i];
    request.standing_since = plan_.robots[i].itinerary.visits.front().t_in;
    return request;
  }

  TimeWindowPlanner::Result planAgainst(std::size_t i, const reservation::ReservationTable& table,
                                        Time deadline = kInfiniteTime) {
    TimeWindowPlanner::Options plan_options;
    plan_options.time_limit_s = std::chrono::duration<double>(deadline_ - Clock::now()).count();
    plan_options.interrupt_flag = options_.interrupt_flag;
    plan_options.max_expansions = options_.max_expansions_per_robot;
    if (plan_options.time_limit_s <= 0.0) {
      TimeWindowPlanner::Result timeout;
      timeout.status = PlanStatus::Timeout;
      return timeout;
    }
    Request request = requestOf(i);
    request.deadline = std::min(request.deadline, deadline);
    return planner_.plan(request, table, plan_options);
  }

  // Each robot alone on the free track: the bound its delay is measured from
  // and the route DelayedPath looks for blockers on. False when time ran out.
  bool planSolo() {
    const auto& config = planner_.configuration();
    const reservation::ReservationTable empty(config.map(), config.kinematics());
    solo_.resize(requests_.size());
    delay_.assign(requests_.size(), kInfiniteTime);
    for (std::size_t i = 0; i < requests_.size(); ++i) {
      if (stopped()) return false;
      TimeWindowPlanner::Result result = planAgainst(i, empty);
      if (result.status == PlanStatus::Timeout || result.status == PlanStatus::Interrupted) return false;
      if (result) solo_[i] = std::move(result.itinerary);
      updateDelay(i);
    }
    return true;
  }

  void updateDelay(std::size_t i) {
    const RobotPlan& robot = plan_.robots[i];
    if (robot.status != PlanStatus::Success) {
      delay_[i] = kInfiniteTime;
    } else if (solo_[i].empty()) {
      delay_[i] = 0.0;  // cannot happen for a robot with a route; harmless
    } else {
      delay_[i] = std::max(0.0, robot.itinerary.arrival - solo_[i].arrival);
    }
  }

  double totalDelay() const {
    double total = 0.0;
    for (const double d : delay_) total += d;
    return total;
  }

  // With the whole fleet as the neighbourhood an iteration is a restart in
  // the next order (its result depends on the order alone); once every order
  // of a small fleet (or a thousand) was tried, nothing new is left.
  bool wholeFleetExhausted() const {
    if (size_ < requests_.size()) return false;
    constexpr std::size_t kEnough = 1000;
    std::size_t orders = 1;
    for (std::size_t n = 2; n <= requests_.size() && orders < kEnough; ++n) orders *= n;
    return tried_orders_.size() >= std::min(orders, kEnough);
  }

  NeighbourhoodKind drawKind() {
    const double total = std::accumulate(weights_.begin(), weights_.end(), 0.0);
    double pick = std::uniform_real_distribution<double>(0.0, total)(random_);
    for (std::size_t k = 0; k < kNeighbourhoodKindCount; ++k) {
      if (weights_[k] <= 0.0) continue;
      if (pick < weights_[k]) return static_cast<NeighbourhoodKind>(k);
      pick -= weights_[k];
    }
    return NeighbourhoodKind::Random;
  }

  void collect(NeighbourhoodKind kind, std::vector<std::size_t>& out) {
    if (size_ >= requests_.size()) {
      // The whole fleet: each kind would take everyone; the next order of all.
      if (whole_order_.empty()) {
        whole_order_.resize(requests_.size());
        std::iota(whole_order_.begin(), whole_order_.end(), 0);
        std::shuffle(whole_order_.begin(), whole_order_.end(), random_);
      } else {
        std::next_permutation(whole_order_.begin(), whole_order_.end());
      }
      out = whole_order_;
      return;
    }
    in_neighbourhood_.assign(requests_.size(), 0);
    if (kind == NeighbourhoodKind::PriorityOrder) {
      collectOrderMove(out);
      return;  // an empty one (no delayed robot) is skipped
    }
    if (kind == NeighbourhoodKind::DelayedPath) collectDelayed(out);
    if (kind == NeighbourhoodKind::Intersection) collectIntersection(out);
    // Random, and the top-up of a neighbourhood with fewer than two robots.
    const std::size_t wanted = kind == NeighbourhoodKind::Random ? size_ : std::min<std::size_t>(2, size_);
    std::uniform_int_distribution<std::size_t> any(0, requests_.size() - 1);
    while (out.size() < wanted) add(any(random_), out);
  }

  void add(std::size_t i, std::vector<std::size_t>& out) {
    if (out.size() >= size_ || in_neighbourhood_[i] != 0) return;
    in_neighbourhood_[i] = 1;
    out.push_back(i);
  }

  // The robots holding a station during [from, until], in hold order.
  void holdersAt(common::StationIndex station, Time from, Time until, std::vector<std::size_t>& out) {
    for (const reservation::StationHold& hold : table_.stationHolds(station)) {
      if (hold.t_in > until) break;
      if (hold.t_out < from || hold.kind == reservation::HoldKind::Closure) continue;
      const auto found = index_of_robot_.find(hold.robot);
      if (found != index_of_robot_.end()) add(found->second, out);
      if (out.size() >= size_) return;
    }
  }

  // The most delayed robot not tried lately, then the robots in the way of
  // its solo route during its delay, then those in the way of theirs.
  void collectDelayed(std::vector<std::size_t>& out) {
    std::size_t pick = requests_.size();
    for (int round = 0; round < 2 && pick == requests_.size(); ++round) {
      for (std::size_t i = 0; i < requests_.size(); ++i) {
        if (delay_[i] <= kCostEpsilon || solo_[i].empty() || tabu_.count(i) != 0) continue;
        if (pick == requests_.size() || delay_[i] > delay_[pick]) pick = i;
      }
      if (pick == requests_.size()) tabu_.clear();
    }
    if (pick == requests_.size()) return;
    tabu_.insert(pick);
    add(pick, out);
    addBlockers(pick, out);
    for (std::size_t next = 0; next < out.size() && out.size() < size_; ++next) {
      const std::size_t robot = out[next];
      if (solo_[robot].empty()) continue;
      const double delay = std::isfinite(delay_[robot]) ? delay_[robot] : plan_.makespan;
      for (const timing::Visit& visit : solo_[robot].visits) {
        const Time until = std::isfinite(visit.t_out) ? visit.t_out + delay : kInfiniteTime;
        holdersAt(visit.station, visit.t_in, until, out);
        if (out.size() >= size_) break;
      }
    }
  }

  // The robots that make `robot` wait, first: those that hold its goal
  // after its solo arrival (it can park only after the last of them), then
  // those in the next station of its route while it waits.
  void addBlockers(std::size_t robot, std::vector<std::size_t>& out) {
    const auto& visits = plan_.robots[robot].itinerary.visits;
    holdersAt(requests_[robot].goal, solo_[robot].arrival, kInfiniteTime, out);
    double shortest_dwell = kInfiniteTime;
    for (std::size_t v = 1; v + 1 < visits.size(); ++v) {
      shortest_dwell = std::min(shortest_dwell, visits[v].t_out - visits[v].t_in);
    }
    for (std::size_t v = 0; v + 1 < visits.size() && out.size() < size_; ++v) {
      if (v > 0 && visits[v].t_out - visits[v].t_in <= shortest_dwell + kCostEpsilon) continue;
      holdersAt(visits[v + 1].station, visits[v].t_in, visits[v].t_out, out);
    }
  }

  // A priority-order move: a delayed robot (drawn by its delay; a robot
  // without a route weighs as much as the plan's makespan) moves to
  // just before a robot ranked above it that holds a station of its solo
  // route while it would be there (drawn at random; without one, the robot
  // ranked just above it); the neighbourhood is the new order from that rank
  // on, capped at order_suffix robots. replan() keeps its order.
  void collectOrderMove(std::vector<std::size_t>& out) {
    std::vector<std::size_t> delayed;
    std::vector<double> weight;
    double total = 0.0;
    const double failed_weight = std::max(1.0, plan_.makespan);
    for (std::size_t i = 0; i < requests_.size(); ++i) {
      if (delay_[i] > kCostEpsilon && !solo_[i].empty() && rank_of_[i] > 0) {
        delayed.push_back(i);
        weight.push_back(std::isfinite(delay_[i]) ? delay_[i] : failed_weight);
        total += weight.back();
      }
    }
    if (delayed.empty()) return;
    double pick = std::uniform_real_distribution<double>(0.0, total)(random_);
    std::size_t moved = delayed.back();
    for (std::size_t k = 0; k < delayed.size(); ++k) {
      if (pick < weight[k]) {
        moved = delayed[k];
        break;
      }
      pick -= weight[k];
    }
    const std::size_t from = rank_of_[moved];
    const double delay = std::isfinite(delay_[moved]) ? delay_[moved] : failed_weight;
    std::vector<std::size_t> above;  // ranked above `moved`, in its way
    std::vector<std::uint8_t> seen(requests_.size(), 0);
    for (const timing::Visit& visit : solo_[moved].visits) {
      const Time until = std::isfinite(visit.t_out) ? visit.t_out + delay : kInfiniteTime;
      for (const reservation::StationHold& hold : table_.stationHolds(visit.station)) {
        if (hold.t_in > until) break;
        if (hold.t_out < visit.t_in || hold.kind == reservation::HoldKind::Closure) continue;
        const auto found = index_of_robot_.find(hold.robot);
        if (found == index_of_robot_.end() || found->second == moved || seen[found->second] != 0) continue;
        seen[found->second] = 1;
        if (rank_of_[found->second] < from) above.push_back(found->second);
      }
    }
    std::size_t to =
        above.empty() ? from - 1
                      : rank_of_[above[std::uniform_int_distribution<std::size_t>(0, above.size() - 1)(random_)]];
    if (!convoyMove(moved, from, to)) {
      pending_order_ = order_;
      pending_order_.erase(pending_order_.begin() + static_cast<std::ptrdiff_t>(from));
      pending_order_.insert(pending_order_.begin() + static_cast<std::ptrdiff_t>(to), moved);
    }
    const std::size_t cap = options_.order_suffix;
    for (std::size_t r = to; r < pending_order_.size() && out.size() < cap; ++r) out.push_back(pending_order_[r]);
  }

  // The group version of an order move: the robots whose solo routes drive
  // some track of `moved`'s solo route the same way and none of it the
  // other way (its convoy) move, with it and in their order, above the
  // highest-ranked robot that drives part of it the other way. False (and
  // nothing set) when no robot ranked above `moved` drives against it.
  bool convoyMove(std::size_t moved, std::size_t from, std::size_t& to) {
    const std::uint64_t n = planner_.configuration().map().stationCount();
    const auto key = [n](common::StationIndex u, common::StationIndex v) {
      return static_cast<std::uint64_t>(u) * n + v;
    };
    std::unordered_set<std::uint64_t> forward;
    const auto& route = solo_[moved].visits;
    for (std::size_t v = 0; v + 1 < route.size(); ++v) forward.insert(key(route[v].station, route[v + 1].station));
    std::vector<std::uint8_t> convoy(requests_.size(), 0);
    convoy[moved] = 1;
    std::size_t first_against = requests_.size();
    for (std::size_t j = 0; j < requests_.size(); ++j) {
      if (j == moved || solo_[j].empty()) continue;
      bool same = false;
      bool against = false;
      const auto& visits = solo_[j].visits;
      for (std::size_t v = 0; v + 1 < visits.size(); ++v) {
        same = same || forward.count(key(visits[v].station, visits[v + 1].station)) != 0;
        against = against || forward.count(key(visits[v + 1].station, visits[v].station)) != 0;
      }
      if (against) {
        first_against = std::min(first_against, rank_of_[j]);
      } else if (same) {
        convoy[j] = 1;
      }
    }
    if (first_against >= from) return false;
    to = first_against;
    pending_order_.assign(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(to));
    for (std::size_t r = to; r < order_.size(); ++r) {
      if (convoy[order_[r]] != 0) pending_order_.push_back(order_[r]);
    }
    for (std::size_t r = to; r < order_.size(); ++r) {
      if (convoy[order_[r]] == 0) pending_order_.push_back(order_[r]);
    }
    return true;
  }

  // A place where routes meet at some time: a station where a delayed robot
  // waited longest (half the draws) or a random junction at a random visit;
  // then the robots nearest to it in hops and time.
  void collectIntersection(std::vector<std::size_t>& out) {
    common::StationIndex centre = common::kNoStation;
    Time from = 0.0;
    Time until = 0.0;
    std::vector<std::size_t> delayed;
    for (std::size_t i = 0; i < requests_.size(); ++i) {
      if (delay_[i] > kCostEpsilon && std::isfinite(delay_[i])) delayed.push_back(i);
    }
    if (!delayed.empty() && std::bernoulli_distribution(0.5)(random_)) {
      const std::size_t robot =
          delayed[std::uniform_int_distribution<std::size_t>(0, delayed.size() - 1)(random_)];
      const auto& visits = plan_.robots[robot].itinerary.visits;
      double longest = -1.0;
      for (std::size_t v = 0; v + 1 < visits.size(); ++v) {
        const double dwell = visits[v].t_out - visits[v].t_in;
        if (dwell > longest) {
          longest = dwell;
          centre = visits[v].station;
          from = visits[v].t_in;
          until = visits[v].t_out;
        }
      }
    }
    for (int attempt = 0; centre == common::kNoStation && attempt < 8; ++attempt) {
      const common::StationIndex junction =
          junctions_[std::uniform_int_distribution<std::size_t>(0, junctions_.size() - 1)(random_)];
      const auto& holds = table_.stationHolds(junction);
      if (holds.empty()) continue;
      const auto& hold = holds[std::uniform_int_distribution<std::size_t>(0, holds.size() - 1)(random_)];
      centre = junction;
      from = hold.t_in;
      until = std::isfinite(hold.t_out) ? hold.t_out : hold.t_in;
    }
    if (centre == common::kNoStation) return;
    // Breadth-first over a few dozen stations; score = hops + time apart.
    const track::TrackMap& map = planner_.configuration().map();
    constexpr std::size_t kStations = 48;
    std::vector<std::pair<double, std::size_t>> candidates;
    std::unordered_map<common::StationIndex, int> hops{{centre, 0}};
    std::deque<common::StationIndex> queue{centre};
    std::unordered_map<std::size_t, double> best;
    while (!queue.empty() && hops.size() <= kStations) {
      const common::StationIndex s = queue.front();
      queue.pop_front();
      const int h = hops[s];
      for (const reservation::StationHold& hold : table_.stationHolds(s)) {
        if (hold.kind == reservation::HoldKind::Closure) continue;
        const auto found = index_of_robot_.find(hold.robot);
        if (found == index_of_robot_.end()) continue;
        const double apart = std::max({0.0, hold.t_in - until, from - hold.t_out});
        const double score = h + apart;
        const auto [it, inserted] = best.emplace(found->second, score);
        if (!inserted) it->second = std::min(it->second, score);
      }
      for (const track::Adjacent& next : map.neighbours(s)) {
        if (hops.emplace(next.station, h + 1).second) queue.push_back(next.station);
      }
    }
    for (const auto& [robot, score] : best) candidates.emplace_back(score, robot);
    std::sort(candidates.begin(), candidates.end());
    for (const auto& candidate : candidates) add(candidate.second, out);
  }

  // Puts the old routes back (the new ones, complete or not, are released).
  void restore(const std::vector<std::pair<std::size_t, RobotPlan>>& old) {
    for (const auto& [i, robot] : old) table_.release(requests_[i].robot);
    for (const auto& [i, robot] : old) {
      plan_.robots[i] = robot;
      const timing::Itinerary& itinerary = robot.itinerary;
      if (robot.status == PlanStatus::Success) {
        table_.reserve(itinerary);
      } else {
        table_.holdStation(requests_[i].robot, itinerary.visits.front().station,
                           itinerary.visits.front().t_in);
      }
    }
  }

  // Re-plans a neighbourhood in a random order (an order move's in its
  // order; with delayed_first, a delayed_path one with its delayed robot
  // first); keeps it when the cost falls.
  // Returns the cost removed (0 when the old routes were put back).
  double replan(std::vector<std::size_t>& neighbourhood, bool order_move, bool delayed_first) {
    std::vector<std::pair<std::size_t, RobotPlan>> old;
    old.reserve(neighbourhood.size());
    std::size_t old_failures = 0;
    double old_cost = 0.0;
    for (const std::size_t i : neighbourhood) {
      old.emplace_back(i, plan_.robots[i]);
      if (plan_.robots[i].status == PlanStatus::Success) {
        old_cost += plan_.robots[i].itinerary.arrival;
      } else {
        ++old_failures;
      }
      table_.release(requests_[i].robot);
    }
    if (neighbourhood.size() == requests_.size() && !order_move) {
      tried_orders_.insert(hashOrder(neighbourhood));  // planned in the order collect() gave
    } else if (!order_move) {
      // With delayed_first, a delayed_path neighbourhood's delayed robot
      // (collect() put it first) stays first: it is re-planned before the
      // robots in its way.
      std::shuffle(neighbourhood.begin() + (delayed_first ? 1 : 0), neighbourhood.end(), random_);
    }
    // Without failures to mend, the new routes must beat the old cost: each
    // robot gets a deadline that leaves the others behind it their solo
    // times, so the searches that cannot pay off end early (the planner
    // prunes by it).
    double rest = 0.0;
    for (const std::size_t i : neighbourhood) rest += solo_[i].empty() ? 0.0 : solo_[i].arrival;
    double new_cost = 0.0;
    bool complete = true;
    for (const std::size_t i : neighbourhood) {
      rest -= solo_[i].empty() ? 0.0 : solo_[i].arrival;
      Time deadline = kInfiniteTime;
      if (old_failures == 0) deadline = old_cost - 2.0 * kCostEpsilon - new_cost - rest;
      TimeWindowPlanner::Result result = planAgainst(i, table_, deadline);
      if (result.status == PlanStatus::WindowInfeasible && old_failures == 0) {
        complete = false;  // cannot beat the old cost (or no route at all)
        ++stats_->cut;
        break;
      }
      if (!result) {
        complete = false;
        ++stats_->incomplete;
        break;
      }
      RobotPlan& robot = plan_.robots[i];
      robot.status = PlanStatus::Success;
      robot.message.clear();
      robot.expansions = result.expansions;
      robot.itinerary = std::move(result.itinerary);
      table_.reserve(robot.itinerary);
      new_cost += robot.itinerary.arrival;
    }
    if (!complete || (old_failures == 0 && new_cost >= old_cost - kCostEpsilon)) {
      restore(old);
      return 0.0;
    }
    for (const std::size_t i : neighbourhood) updateDelay(i);
    adoptOrder(neighbourhood, order_move);
    recountFigures(plan_);
    const double per_failure = plan_.succeeded > 0 ? plan_.sum_of_arrivals / plan_.succeeded : 1.0;
    return std::max(0.0, old_cost - new_cost) + static_cast<double>(old_failures) * per_failure;
  }

  // The priority order after a kept neighbourhood: a kept order move's new
  // order; otherwise the neighbourhood's ranks, given out again in the order
  // it was re-planned in.
  void adoptOrder(const std::vector<std::size_t>& neighbourhood, bool order_move) {
    if (order_move) {
      order_.swap(pending_order_);
    } else {
      std::vector<std::size_t> ranks;
      ranks.reserve(neighbourhood.size());
      for (const std::size_t i : neighbourhood) ranks.push_back(rank_of_[i]);
      std::sort(ranks.begin(), ranks.end());
      for (std::size_t k = 0; k < neighbourhood.size(); ++k) order_[ranks[k]] = neighbourhood[k];
    }
    for (std::size_t r = 0; r < order_.size(); ++r) rank_of_[order_[r]] = r;
  }

  static std::uint64_t hashOrder(const std::vector<std::size_t>& order) {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::size_t i : order) {
      h ^= static_cast<std::uint64_t>(i) + 0x9e3779b97f4a7c15ull;
      h *= 1099511628211ull;
    }
    return h;
  }

  TimeWindowPlanner& planner_;
  const std::vector<Request>& requests_;
  FleetPlan& plan_;
  reservation::ReservationTable& table_;
  const ImproverOptions& options_;
  Clock::time_point started_;
  Clock::time_point deadline_;
  std::mt19937_64 random_;
  std::size_t size_;
  ImprovementStats* stats_ = nullptr;
  std::unordered_map<common::RobotId, std::size_t> index_of_robot_;
  std::vector<common::StationIndex> junctions_;
  std::array<double, kNeighbourhoodKindCount> weights_{};
  std::vector<timing::Itinerary> solo_;
  std::vector<double> delay_;
  std::vector<std::uint8_t> in_neighbourhood_;
  std::unordered_set<std::size_t> tabu_;
  std::unordered_set<std::uint64_t> tried_orders_;
  std::vector<std::size_t> whole_order_;  // the order of the last whole-fleet neighbourhood
  std::vector<std::size_t> order_;          // the priority order: robot indices, highest first
  std::vector<std::size_t> rank_of_;        // inverse of order_
  std::vector<std::size_t> pending_order_;  // an order move's order, adopted when it is kept
};

}  // namespace

ImprovementStats PlanImprover::improve(const std::vector<Request>& requests, FleetPlan& plan,
                                       const ImproverOptions& options) {
  const auto started = Clock::now();
  if (requests.size() != plan.robots.size()) {
    throw std::invalid_argument("[PlanImprover::improve] " + std::to_string(requests.size()) +
                                " requests for a plan of " + std::to_string(plan.robots.size()) +
                                " robots");
  }
  for (std::size_t i = 0; i < requests.size(); ++i) {
    if (requests[i].robot != plan.robots[i].robot) {
      throw std::invalid_argument("[PlanImprover::improve] request " + std::to_string(i) +
                                  " is for robot " + std::to_string(requests[i].robot) +
                                  ", the plan's robot " + std::to_string(i) + " is " +
                                  std::to_string(plan.robots[i].robot));
    }
    if (plan.robots[i].itinerary.empty()) {
      throw std::invalid_argument("[PlanImprover::improve] robot " +
                                  std::to_string(requests[i].robot) + " has an empty itinerary");
    }
  }
  if (options.neighbourhood_size == 0) {
    throw std::invalid_argument("[PlanImprover::improve] neighbourhood_size must be >= 1");
  }
  if (std::none_of(options.kinds.begin(), options.kinds.end(), [](bool on) { return on; })) {
    throw std::invalid_argument("[PlanImprover::improve] no neighbourhood kind to draw");
  }
  if (options.order_suffix < 2) {
    throw std::invalid_argument("[PlanImprover::improve] order_suffix must be >= 2");
  }
  if (!(options.reaction > 0.0 && options.reaction <= 1.0)) {
    throw std::invalid_argument("[PlanImprover::improve] reaction must be in (0, 1]");
  }
  if (std::isnan(options.time_limit_s)) {
    throw std::invalid_argument("[PlanImprover::improve] the time limit is NaN");
  }
  if (&plan.reservations.map() != &planner_->configuration().map()) {
    throw std::invalid_argument("[PlanImprover::improve] the plan is for another map");
  }
  recountFigures(plan);
  ImprovementStats stats;
  stats.first_failures = plan.failures;
  stats.first_cost = plan.sum_of_arrivals;
  Search search(*planner_, requests, plan, options, started);
  search.run(stats);
  stats.runtime_s = std::chrono::duration<double>(Clock::now() - started).count();
  return stats;
}

}  // namespace rail_planner::planning
