// Route evaluation and the Solution bookkeeping of the dispatcher's solver.
#include "tasks/internal/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rail_planner::tasks::internal {

bool better(const Value& a, const Value& b) {
  if (a.primary < b.primary - kEps) return true;
  if (a.primary > b.primary + kEps) return false;
  return a.secondary < b.secondary - kEps;
}

Approach Instance::approach(common::StationIndex from, const Job& job) const {
  Approach best;
  for (const auto& [slot, to_workstation] : job.sources) {
    const common::Duration t = times->time(slot, from) + to_workstation;
    if (t < best.time) {
      best.time = t;
      best.depot = slot;
    }
  }
  return best;
}

bool Instance::fits(std::size_t vehicle, std::size_t job) const {
  return vehicles[vehicle].active && jobs[job].load_kg <= vehicles[vehicle].payload_kg + 1e-9;
}

RouteCost Instance::cost(std::size_t vehicle, const std::vector<int>& route) const {
  RouteCost out;
  const Vehicle& v = vehicles[vehicle];
  common::Time t = std::max(v.ready, now);
  common::StationIndex at = v.position;
  for (const int j : route) {
    const Job& job = jobs[static_cast<std::size_t>(j)];
    if (!fits(vehicle, static_cast<std::size_t>(j))) return {kInf, kInf};
    const Approach a = approach(at, job);
    if (!std::isfinite(a.time)) return {kInf, kInf};
    const common::Time complete = std::max(t, job.release) + a.time + dwell.load_s + dwell.unload_s;
    out.sum += complete;
    if (tardiness_weight > 0.0 && complete > job.due) out.sum += tardiness_weight * (complete - job.due);
    out.makespan = complete;
    t = complete;
    at = job.workstation;
  }
  return out;
}

std::vector<JobTimes> schedule(const Instance& instance, std::size_t vehicle,
                               const std::vector<int>& route) {
  std::vector<JobTimes> out;
  const Vehicle& v = instance.vehicles[vehicle];
  common::Time t = std::max(v.ready, instance.now);
  common::StationIndex at = v.position;
  for (const int j : route) {
    const Job& job = instance.jobs[static_cast<std::size_t>(j)];
    const Approach a = instance.approach(at, job);
    JobTimes times;
    times.from = at;
    times.depot = a.depot;
    times.depart = std::max(t, job.release);
    times.load_start = times.depart + instance.times->time(a.depot, at);
    times.arrive = times.load_start + instance.dwell.load_s + instance.times->time(a.depot, job.workstation);
    times.complete = times.arrive + instance.dwell.unload_s;
    out.push_back(times);
    t = times.complete;
    at = job.workstation;
  }
  return out;
}

// ----------------------------------------------------------------- Solution --

Solution::Solution(const Instance& instance, std::vector<std::vector<int>> routes)
    : instance_(&instance), routes_(std::move(routes)) {
  routes_.resize(instance.vehicles.size());
  costs_.resize(routes_.size());
  for (std::size_t v = 0; v < routes_.size(); ++v) costs_[v] = instance.cost(v, routes_[v]);
  refreshTop();
}

void Solution::refreshTop() {
  total_sum_ = 0.0;
  for (auto& t : top_) t = {0.0, std::numeric_limits<std::size_t>::max()};
  for (std::size_t v = 0; v < costs_.size(); ++v) {
    total_sum_ += costs_[v].sum;
    std::pair<double, std::size_t> entry{costs_[v].makespan, v};
    for (auto& t : top_) {
      if (entry.first > t.first) std::swap(entry, t);
    }
  }
}

void Solution::setRoute(std::size_t vehicle, std::vector<int> route) {
  routes_[vehicle] = std::move(route);
  costs_[vehicle] = instance_->cost(vehicle, routes_[vehicle]);
  refreshTop();
}

Value Solution::valueWith(std::size_t a, const RouteCost& ca, std::size_t b,
                          const RouteCost& cb) const {
  double sum = total_sum_ - costs_[a].sum + ca.sum;
  double makespan = ca.makespan;
  if (b != a) {
    sum += cb.sum - costs_[b].sum;
    makespan = std::max(makespan, cb.makespan);
  }
  for (const auto& t : top_) {
    if (t.second != a && t.second != b) {
      makespan = std::max(makespan, t.first);
      break;
    }
  }
  if (!std::isfinite(ca.sum) || !std::isfinite(cb.sum)) return {kInf, kInf};
  if (instance_->objective == Objective::Makespan) return {makespan, sum};
  return {sum, makespan};
}

Value Solution::value() const {
  if (routes_.empty()) return {0.0, 0.0};
  return valueWith(0, costs_[0], 0, costs_[0]);
}

}  // namespace rail_planner::tasks::internal
