#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "planning/internal/config_space_pibt.hpp"
#include "rail_planner/planning/config_space_solver.hpp"

namespace rail_planner::planning {

using common::StationIndex;
using internal::kUnreachable;
using internal::StepConstraint;
using Configuration = std::vector<StationIndex>;
using Clock = std::chrono::steady_clock;

const char* toString(ConfigSpaceStatus status) {
  switch (status) {
    case ConfigSpaceStatus::Solved: return "solved";
    case ConfigSpaceStatus::NoSolution: return "no_solution";
    case ConfigSpaceStatus::StepLimit: return "step_limit";
    case ConfigSpaceStatus::WorkLimit: return "work_limit";
    case ConfigSpaceStatus::Timeout: return "timeout";
    case ConfigSpaceStatus::Interrupted: return "interrupted";
  }
  return "unknown";
}

std::vector<StationIndex> StepPlan::path(std::size_t robot) const {
  std::vector<StationIndex> stations;
  stations.reserve(configurations.size());
  for (const Configuration& q : configurations) stations.push_back(q.at(robot));
  return stations;
}

std::size_t StepPlan::sumOfCosts() const {
  if (configurations.empty()) return 0;
  const Configuration& last = configurations.back();
  std::size_t sum = 0;
  for (std::size_t i = 0; i < last.size(); ++i) {
    std::size_t t = configurations.size() - 1;
    while (t > 0 && configurations[t - 1][i] == last[i]) --t;
    sum += t;
  }
  return sum;
}

namespace {

struct ConfigurationHash {
  std::size_t operator()(const Configuration& q) const {
    std::uint64_t h = 1469598103934665603ull;
    for (const StationIndex v : q) h = (h ^ v) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

// A LaCAM low-level node: one more constraint on top of its parent's.
struct LowNode {
  const LowNode* parent = nullptr;
  std::uint32_t robot = 0;
  StationIndex station = common::kNoStation;
  std::uint32_t depth = 0;  // constraints in the chain
};

// A LaCAM high-level node: a configuration and its pending constraints.
struct HighNode {
  Configuration q;
  const HighNode* parent = nullptr;
  std::vector<std::uint32_t> order;  // robots by descending priority
  std::vector<double> priority;
  std::deque<const LowNode*> pending;
};

// The per-call state of a search.
class Search {
 public:
  Search(const internal::StepGraph& graph, const Configuration& starts, const Configuration& goals,
         const ConfigSpaceOptions& options)
      : graph_(graph), starts_(starts), goals_(goals), options_(options), random_(options.seed) {
    started_ = Clock::now();
    const double limit = std::max(0.0, options.time_limit_s);
    deadline_ = limit >= 1e9 ? Clock::time_point::max()
                             : started_ + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>(limit));
  }

  ConfigSpaceResult run() {
    ConfigSpaceResult result;
    if (prepare(result)) {
      if (options_.algorithm == ConfigSpaceAlgorithm::Pibt) {
        runPibt(result);
      } else {
        runLacam(result);
      }
    }
    if (result.status == ConfigSpaceStatus::Solved && options_.remove_returns) removeReturns(result.plan);
    result.pibt_calls = pibt_calls_;
    result.work = static_cast<std::uint64_t>(pibt_calls_) * starts_.size();
    result.runtime_s = std::chrono::duration<double>(Clock::now() - started_).count();
    return result;
  }

 private:
  // Distance tables (one per distinct goal); false with NoSolution when a
  // goal cannot be reached.
  bool prepare(ConfigSpaceResult& result) {
    std::unordered_map<StationIndex, std::size_t> table_of_goal;
    distances_.reserve(goals_.size());
    for (std::size_t i = 0; i < goals_.size(); ++i) {
      if (stop(result)) return false;
      distances_.push_back(graph_.distancesTo(goals_[i]));
      if (distances_.back()[starts_[i]] == kUnreachable) {
        result.status = ConfigSpaceStatus::NoSolution;
        result.message = "robot " + std::to_string(i) + " cannot reach its goal (no track joins them)";
        return false;
      }
    }
    generator_.emplace(graph_, distances_, goals_, options_.swap);
    return true;
  }

  bool stop(ConfigSpaceResult& result) {
    if (options_.interrupt_flag != nullptr && options_.interrupt_flag->load()) {
      result.status = ConfigSpaceStatus::Interrupted;
      result.message = "interrupted";
      return true;
    }
    if (Clock::now() >= deadline_) {
      result.status = ConfigSpaceStatus::Timeout;
      result.message = "time limit reached";
      return true;
    }
    return false;
  }

  // Priorities: initial ones by distance (a fraction, to break ties), then
  // +1 per step away from the goal, and back to the fraction at the goal.
  std::vector<double> initialPriority() const {
    std::vector<double> p(starts_.size());
    const double scale = 1.0 / (static_cast<double>(graph_.size()) + 1.0);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = distances_[i][starts_[i]] * scale;
    return p;
  }

  void updatePriority(const Configuration& q, std::vector<double>& p) const {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p[i] = q[i] == goals_[i] ? p[i] - static_cast<double>(static_cast<long long>(p[i])) : p[i] + 1.0;
    }
  }

  static std::vector<std::uint32_t> orderOf(const std::vector<double>& p) {
    std::vector<std::uint32_t> order(p.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return p[a] > p[b]; });
    return order;
  }

  // True (with WorkLimit) when one more generator run would take the work
  // past the budget.
  bool spent(ConfigSpaceResult& result) const {
    if (options_.max_work == 0) return false;
    const auto next = static_cast<std::uint64_t>(pibt_calls_ + 1) * starts_.size();
    if (next <= options_.max_work) return false;
    result.status = ConfigSpaceStatus::WorkLimit;
    result.message = "work budget of " + std::to_string(options_.max_work) + " robot placements spent (" +
                     std::to_string(pibt_calls_) + " configurations generated)";
    return true;
  }

  bool generate(const Configuration& from, const std::vector<std::uint32_t>& order,
                const LowNode* constraint, Configuration& to) {
    constraints_.clear();
    for (const LowNode* c = constraint; c != nullptr && c->depth > 0; c = c->parent) {
      constraints_.push_back({c->robot, c->station});
    }
    std::reverse(constraints_.begin(), constraints_.end());
    ++pibt_calls_;
    return generator_->generate(from, order, constraints_, random_, to);
  }

  void runPibt(ConfigSpaceResult& result) {
    const std::size_t max_steps =
        options_.max_steps > 0 ? options_.max_steps : 4 * graph_.size() + 100;
    Configuration q = starts_;
    std::vector<double> p = initialPriority();
    result.plan.configurations.push_back(q);
    Configuration next;
    while (q != goals_) {
      if (stop(result) || spent(result)) {
        result.plan.configurations.clear();
        return;
      }
      if (result.plan.steps() >= max_steps) {
        result.status = ConfigSpaceStatus::StepLimit;
        result.message = "PIBT took " + std::to_string(max_steps) +
                         " steps without everyone at the goal (PIBT alone is incomplete)";
        result.plan.configurations.clear();
        return;
      }
      if (!generate(q, orderOf(p), nullptr, next)) {
        result.status = ConfigSpaceStatus::StepLimit;
        result.message = "PIBT found no step";
        result.plan.configurations.clear();
        return;
      }
      q = next;
      updatePriority(q, p);
      result.plan.configurations.push_back(q);
      ++result.nodes;
    }
    result.status = ConfigSpaceStatus::Solved;
  }

  HighNode* createNode(Configuration q, const HighNode* parent) {
    nodes_.emplace_back();
    HighNode* node = &nodes_.back();
    node->q = std::move(q);
    node->parent = parent;
    node->priority = parent == nullptr ? initialPriority() : parent->priority;
    if (parent != nullptr) updatePriority(node->q, node->priority);
    node->order = orderOf(node->priority);
    node->pending.push_back(&root_constraint_);
    explored_.emplace(node->q, node);
    return node;
  }

  void runLacam(ConfigSpaceResult& result) {
    std::vector<HighNode*> open;
    open.push_back(createNode(starts_, nullptr));
    Configuration next;
    std::size_t polls = 0;
    while (!open.empty()) {
      if ((++polls & 63u) == 0 && stop(result)) return;
      HighNode* node = open.back();
      if (node->q == goals_) {
        for (const HighNode* n = node; n != nullptr; n = n->parent) {
          result.plan.configurations.push_back(n->q);
        }
        std::reverse(result.plan.configurations.begin(), result.plan.configurations.end());
        result.status = ConfigSpaceStatus::Solved;
        result.nodes = nodes_.size();
        return;
      }
      if (node->pending.empty()) {
        open.pop_back();
        continue;
      }
      if (spent(result)) {
        result.nodes = nodes_.size();
        return;
      }
      const LowNode* constraint = node->pending.front();
      node->pending.pop_front();
      // Grow the constraint tree by the next robot in the order: every way it can step.
      if (constraint->depth < node->q.size()) {
        const std::uint32_t robot = node->order[constraint->depth];
        const StationIndex here = node->q[robot];
        candidates_.assign(graph_.begin(here), graph_.end(here));
        candidates_.push_back(here);
        std::shuffle(candidates_.begin(), candidates_.end(), random_);
        for (const StationIndex v : candidates_) {
          low_nodes_.push_back({constraint, robot, v, constraint->depth + 1});
          node->pending.push_back(&low_nodes_.back());
        }
      }
      if (!generate(node->q, node->order, constraint, next)) continue;
      const auto found = explored_.find(next);
      if (found != explored_.end()) {
        open.push_back(found->second);  // visit it again (LaCAM): its next constraints
        continue;
      }
      open.push_back(createNode(next, node));
    }
    result.status = ConfigSpaceStatus::NoSolution;
    result.message = "every reachable configuration searched (" + std::to_string(nodes_.size()) +
                     "): the goals cannot be reached";
    result.nodes = nodes_.size();
  }

  const internal::StepGraph& graph_;
  const Configuration& starts_;
  const Configuration& goals_;
  const ConfigSpaceOptions& options_;
  std::mt19937_64 random_;
  Clock::time_point started_;
  Clock::time_point deadline_;
  std::vector<std::vector<std::uint32_t>> distances_;
  std::optional<internal::PibtGenerator> generator_;
  std::vector<StepConstraint> constraints_;
  std::vector<StationIndex> candidates_;
  std::deque<HighNode> nodes_;
  std::deque<LowNode> low_nodes_;
  LowNode root_constraint_;
  std::unordered_map<Configuration, HighNode*, ConfigurationHash> explored_;
  std::size_t pibt_calls_ = 0;
};

}  // namespace

ConfigSpaceSolver::ConfigSpaceSolver(const track::TrackMap& map,
                                     std::vector<StationIndex> parked)
    : map_(&map), parked_(map.stationCount(), 0) {
  for (const StationIndex v : parked) {
    if (v >= map.stationCount()) {
      throw std::out_of_range("[ConfigSpaceSolver] parked station index " + std::to_string(v) +
                              " outside the map");
    }
    parked_[v] = 1;
  }
}

void ConfigSpaceSolver::closeSegments(const std::vector<common::SegmentIndex>& segments) {
  std::vector<std::uint8_t> closed(map_->segmentCount(), 0);
  for (const common::SegmentIndex e : segments) {
    if (e >= map_->segmentCount()) {
      throw std::out_of_range("[ConfigSpaceSolver] closed segment index " + std::to_string(e) +
                              " outside the map");
    }
    closed[e] = 1;
  }
  closed_segments_ = std::move(closed);
}

ConfigSpaceResult ConfigSpaceSolver::solve(const std::vector<StationIndex>& starts,
                                           const std::vector<StationIndex>& goals,
                                           const ConfigSpaceOptions& options) const {
  const std::string where = "[ConfigSpaceSolver::solve] ";
  if (starts.size() != goals.size()) {
    throw std::invalid_argument(where + "starts and goals differ in number");
  }
  std::vector<std::uint8_t> seen_start(map_->stationCount(), 0);
  std::vector<std::uint8_t> seen_goal(map_->stationCount(), 0);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const std::string robot = "robot " + std::to_string(i);
    if (starts[i] >= map_->stationCount() || goals[i] >= map_->stationCount()) {
      throw std::invalid_argument(where + robot + ": start or goal outside the map");
    }
    if (parked_[starts[i]] || parked_[goals[i]]) {
      throw std::invalid_argument(where + robot + ": start or goal on a parked robot's station " +
                                  std::to_string(map_->station(parked_[starts[i]] ? starts[i] : goals[i]).id));
    }
    if (seen_start[starts[i]]++) {
      throw std::invalid_argument(where + "two robots start at station " +
                                  std::to_string(map_->station(starts[i]).id));
    }
    if (seen_goal[goals[i]]++) {
      throw std::invalid_argument(where + "two robots have the goal station " +
                                  std::to_string(map_->station(goals[i]).id));
    }
  }
  if (std::isnan(options.time_limit_s) || options.time_limit_s < 0.0) {
    throw std::invalid_argument(where + "time limit must not be negative");
  }
  const internal::StepGraph graph(*map_, parked_, closed_segments_);
  Search search(graph, starts, goals, options);
  return search.run();
}

}  // namespace rail_planner::planning
