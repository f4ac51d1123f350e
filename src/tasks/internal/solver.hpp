#pragma once

// The optimisation behind tasks::Dispatcher: route evaluation, regret
// insertion, the greedy baseline, local search and ruin-and-recreate. Works
// on plain indices; the Dispatcher maps them to deliveries and robots.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "rail_planner/tasks/assignment.hpp"
#include "rail_planner/tasks/task_config.hpp"
#include "rail_planner/tasks/travel_times.hpp"

namespace rail_planner::tasks::internal {

/// A delivery as the solver sees it.
struct Job {
  common::StationIndex workstation = common::kNoStation;
  /// The depots that stock its material: (depot slot, time depot → workstation).
  std::vector<std::pair<std::size_t, common::Duration>> sources;
  double load_kg = 0.0;
  common::Time release = 0.0;
  common::Time due = common::kInfiniteTime;
};

/// A robot as the solver sees it: where and when it is free of started work.
struct Vehicle {
  bool active = true;
  common::StationIndex position = common::kNoStation;
  common::Time ready = 0.0;
  double payload_kg = 0.0;
};

/// The trip to a delivery from a station: via the best depot.
struct Approach {
  common::Duration time = common::kInfiniteTime;  ///< station → depot → workstation
  std::size_t depot = 0;                          ///< slot
};

/// The cost of one robot's route.
struct RouteCost {
  double sum = 0.0;       ///< Σ completion (+ weight · lateness)
  double makespan = 0.0;  ///< its last completion (0 when empty)
};

/// A fleet objective value, compared lexicographically.
struct Value {
  double primary = 0.0;
  double secondary = 0.0;
};

/// Tolerance of objective comparisons (s).
inline constexpr double kEps = 1e-7;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// a is better than b: lower primary, then lower secondary (beyond kEps).
bool better(const Value& a, const Value& b);

/// The problem: jobs, vehicles, times.
struct Instance {
  const TravelTimes* times = nullptr;
  Dwell dwell;
  Objective objective = Objective::SumOfCompletions;
  double tardiness_weight = 0.0;
  common::Time now = 0.0;
  std::vector<Job> jobs;
  std::vector<Vehicle> vehicles;

  Approach approach(common::StationIndex from, const Job& job) const;
  bool fits(std::size_t vehicle, std::size_t job) const;
  /// The route's cost; sum = +inf when a job does not fit or cannot be reached.
  RouteCost cost(std::size_t vehicle, const std::vector<int>& route) const;
};

/// One job's times on a route.
struct JobTimes {
  common::StationIndex from = common::kNoStation;
  std::size_t depot = 0;
  common::Time depart = 0.0, load_start = 0.0, arrive = 0.0, complete = 0.0;
};

/// The times along a route (as cost() computes them).
std::vector<JobTimes> schedule(const Instance& instance, std::size_t vehicle,
                               const std::vector<int>& route);

/// Limits of one improvement.
struct Budget {
  std::chrono::steady_clock::time_point deadline;  ///< the earlier of budget and caller deadline
  bool deadline_is_callers = false;
  const std::atomic<bool>* interrupt = nullptr;
  std::size_t max_evaluations = 0;
  std::size_t max_rounds = 0;
};

/// A solution: a route per vehicle, with its cost.
class Solution {
 public:
  Solution(const Instance& instance, std::vector<std::vector<int>> routes);

  const std::vector<std::vector<int>>& routes() const { return routes_; }
  Value value() const;
  /// Replaces a route and updates the costs.
  void setRoute(std::size_t vehicle, std::vector<int> route);
  /// Value after replacing routes a and b (b may equal a: one route) by the given costs.
  Value valueWith(std::size_t a, const RouteCost& ca, std::size_t b, const RouteCost& cb) const;
  const RouteCost& cost(std::size_t vehicle) const { return costs_[vehicle]; }
  const Instance& instance() const { return *instance_; }

 private:
  void refreshTop();
  const Instance* instance_;
  std::vector<std::vector<int>> routes_;
  std::vector<RouteCost> costs_;
  double total_sum_ = 0.0;
  std::pair<double, std::size_t> top_[3];  ///< the three largest makespans, with their routes
};

/// A job's cheapest insertion into one route: keys compared lexicographically
/// (sum objective: the route's sum increase, then its makespan; makespan
/// objective: the route's new makespan, then the sum increase); key1 = kInf
/// when the vehicle cannot take the job.
struct Insertion {
  double key1 = kInf;
  double key2 = kInf;
  std::size_t pos = 0;
};

bool lessKey(double a1, double a2, double b1, double b2);
/// The cheapest insertion of `job` into `vehicle`'s route (`scratch`: a reused buffer).
Insertion bestInsertion(const Solution& solution, std::size_t vehicle, int job, std::vector<int>& scratch);
/// Inserts `job` at `pos` of `vehicle`'s route.
void insertAt(Solution& solution, std::size_t vehicle, std::size_t pos, int job);

/// Regret-k insertion of `jobs` into the solution; returns the jobs no vehicle can take.
std::vector<int> regretInsert(Solution& solution, std::vector<int> jobs, int k);

/// The greedy baseline's insertion (appends, nearest idle vehicle); returns jobs no vehicle can take.
std::vector<int> greedyAppend(Solution& solution, std::vector<int> jobs);

/// What improve() did.
struct ImproveStats {
  std::size_t evaluations = 0;
  std::size_t improvements = 0;
  std::size_t rounds = 0;
  StopReason stop = StopReason::Converged;
};

/// Local search to a local optimum, then ruin-and-recreate rounds, within the budget.
ImproveStats improve(Solution& solution, const Budget& budget, int regret_k, std::uint64_t seed);

}  // namespace rail_planner::tasks::internal
