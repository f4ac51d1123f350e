#include "coordination/internal/knots.hpp"

#include <algorithm>
#include <utility>

namespace rail_planner::coordination::internal {

using common::RobotId;

std::vector<std::vector<RobotId>> findKnots(const WaitsOn& waits_on) {
  // Tarjan's strongly connected components, iteratively (no deep recursion
  // on a long chain of waiting robots).
  std::map<RobotId, std::size_t> index;
  std::vector<RobotId> robots;
  const auto add = [&](RobotId id) {
    if (index.emplace(id, robots.size()).second) robots.push_back(id);
  };
  for (const auto& [id, targets] : waits_on) {
    add(id);
    for (const RobotId t : targets) add(t);
  }
  const std::size_t n = robots.size();
  std::vector<std::vector<std::size_t>> out(n);
  for (const auto& [id, targets] : waits_on) {
    for (const RobotId t : targets) {
      if (t != id) out[index[id]].push_back(index[t]);
    }
  }
  constexpr std::size_t kUnseen = static_cast<std::size_t>(-1);
  std::vector<std::size_t> order(n, kUnseen);
  std::vector<std::size_t> low(n, 0);
  std::vector<char> on_stack(n, 0);
  std::vector<std::size_t> stack;
  std::vector<std::vector<RobotId>> knots;
  std::size_t counter = 0;
  for (std::size_t root = 0; root < n; ++root) {
    if (order[root] != kUnseen) continue;
    std::vector<std::pair<std::size_t, std::size_t>> frames{{root, 0}};
    order[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    while (!frames.empty()) {
      auto& [v, next] = frames.back();
      if (next < out[v].size()) {
        const std::size_t w = out[v][next++];
        if (order[w] == kUnseen) {
          order[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          frames.emplace_back(w, 0);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], order[w]);
        }
        continue;
      }
      const std::size_t done = v;
      frames.pop_back();
      if (!frames.empty()) low[frames.back().first] = std::min(low[frames.back().first], low[done]);
      if (low[done] != order[done]) continue;
      std::vector<RobotId> component;
      while (true) {
        const std::size_t w = stack.back();
        stack.pop_back();
        on_stack[w] = 0;
        component.push_back(robots[w]);
        if (w == done) break;
      }
      if (component.size() >= 2) {
        std::sort(component.begin(), component.end());
        knots.push_back(std::move(component));
      }
    }
  }
  std::sort(knots.begin(), knots.end());
  return knots;
}

}  // namespace rail_planner::coordination::internal
