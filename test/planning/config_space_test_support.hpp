#pragma once

// Maps and independent checks for the config-space solver tests: grids from
// text, rings with spurs, a step-rule checker and a brute-force solvability
// test on joint configurations (both written apart from the solver).

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "rail_planner/planning/config_space_solver.hpp"
#include "rail_planner/track/moving_ai_loader.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::planning::test {

/// A Moving AI grid from rows of text (`.` free, `@` blocked).
inline track::MovingAiMap gridFromRows(const std::vector<std::string>& rows) {
  std::string text = "type octile\nheight " + std::to_string(rows.size()) + "\nwidth " +
                     std::to_string(rows.front().size()) + "\nmap\n";
  for (const std::string& row : rows) text += row + "\n";
  return track::parseMovingAiMap(text, "test.map", 1.0);
}

/// A random grid: w × h cells, each blocked with probability `blocked`.
inline track::MovingAiMap randomGrid(std::uint32_t seed, int w, int h, double blocked) {
  std::mt19937 random(seed);
  std::bernoulli_distribution wall(blocked);
  std::vector<std::string> rows(static_cast<std::size_t>(h), std::string(static_cast<std::size_t>(w), '.'));
  for (auto& row : rows) {
    for (char& c : row) c = wall(random) ? '@' : '.';
  }
  return gridFromRows(rows);
}

/// Robots on distinct random stations of the largest component, goals distinct too.
struct Instance {
  std::vector<common::StationIndex> starts;
  std::vector<common::StationIndex> goals;
};

inline std::vector<common::StationIndex> largestComponent(const track::TrackMap& map) {
  std::vector<int> component(map.stationCount(), -1);
  std::vector<common::StationIndex> best;
  for (common::StationIndex s = 0; s < map.stationCount(); ++s) {
    if (component[s] >= 0) continue;
    std::vector<common::StationIndex> members{s};
    component[s] = static_cast<int>(s);
    for (std::size_t head = 0; head < members.size(); ++head) {
      for (const track::Adjacent& a : map.neighbours(members[head])) {
        if (component[a.station] < 0) {
          component[a.station] = static_cast<int>(s);
          members.push_back(a.station);
        }
      }
    }
    if (members.size() > best.size()) best = members;
  }
  std::sort(best.begin(), best.end());
  return best;
}

inline Instance randomInstance(const track::TrackMap& map, std::size_t robots, std::uint32_t seed) {
  std::vector<common::StationIndex> cells = largestComponent(map);
  std::mt19937 random(seed);
  Instance instance;
  std::shuffle(cells.begin(), cells.end(), random);
  instance.starts.assign(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(robots));
  std::shuffle(cells.begin(), cells.end(), random);
  instance.goals.assign(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(robots));
  return instance;
}

/**
 * A rail-like track: a ring of `ring` stations (2 m apart, a rectangle-ish
 * circle) with a one-station spur after every `spur_every`-th ring station.
 */
inline track::TrackMap ringWithSpurs(int ring, int spur_every) {
  track::TrackMap map;
  const double radius = ring * 2.0 / (2.0 * 3.141592653589793);
  for (int i = 0; i < ring; ++i) {
    const double a = 2.0 * 3.141592653589793 * i / ring;
    map.addStation({100 + i, track::StationKind::Junction, {radius * std::cos(a), radius * std::sin(a)}, ""});
  }
  for (int i = 0; i < ring; ++i) {
    map.addSegment(static_cast<common::StationIndex>(i), static_cast<common::StationIndex>((i + 1) % ring), 2.0);
  }
  int id = 1000;
  for (int i = 0; i < ring; i += spur_every) {
    const double a = 2.0 * 3.141592653589793 * i / ring;
    const auto spur = map.addStation(
        {id++, track::StationKind::Workstation, {(radius + 2.0) * std::cos(a), (radius + 2.0) * std::sin(a)}, ""});
    map.addSegment(static_cast<common::StationIndex>(i), spur, 2.0);
  }
  return map;
}

/// Broken step rules of a plan (empty: it keeps them), independent of the solver.
inline std::vector<std::string> stepRuleViolations(const track::TrackMap& map, const StepPlan& plan,
                                                   const std::vector<common::StationIndex>& starts,
                                                   const std::vector<common::StationIndex>& goals) {
  std::vector<std::string> problems;
  const auto& qs = plan.configurations;
  if (qs.empty()) return {"empty plan"};
  if (qs.front() != starts) problems.push_back("does not begin at the starts");
  if (qs.back() != goals) problems.push_back("does not end at the goals");
  for (std::size_t t = 0; t < qs.size(); ++t) {
    if (qs[t].size() != starts.size()) problems.push_back("wrong size at " + std::to_string(t));
    std::set<common::StationIndex> seen(qs[t].begin(), qs[t].end());
    if (seen.size() != qs[t].size()) problems.push_back("two robots at one station after step " + std::to_string(t));
    if (t == 0) continue;
    std::map<common::StationIndex, common::StationIndex> moves;  // from -> to of the moving robots
    for (std::size_t i = 0; i < qs[t].size(); ++i) {
      const auto a = qs[t - 1][i];
      const auto b = qs[t][i];
      if (a == b) continue;
      if (!map.findSegment(a, b)) problems.push_back("robot " + std::to_string(i) + " jumps at step " + std::to_string(t));
      moves[a] = b;
    }
    for (const auto& [a, b] : moves) {
      const auto back = moves.find(b);
      if (back != moves.end() && back->second == a) problems.push_back("swap at step " + std::to_string(t));
      // A ring: following the moves from a comes back to a.
      common::StationIndex x = b;
      for (std::size_t hop = 0; hop <= moves.size(); ++hop) {
        const auto next = moves.find(x);
        if (next == moves.end()) break;
        x = next->second;
        if (x == a) {
          problems.push_back("ring of moves at step " + std::to_string(t));
          break;
        }
      }
    }
  }
  return problems;
}

/**
 * Brute force: breadth-first over every joint configuration reachable under
 * the step rules (each robot stays or moves; distinct stations; no swap; no
 * ring of moves). True when the goals are reachable. For a few robots only.
 */
inline bool bruteForceSolvable(const track::TrackMap& map, const std::vector<common::StationIndex>& starts,
                               const std::vector<common::StationIndex>& goals) {
  using Q = std::vector<common::StationIndex>;
  std::set<Q> seen{starts};
  std::queue<Q> queue;
  queue.push(starts);
  while (!queue.empty()) {
    const Q q = queue.front();
    queue.pop();
    if (q == goals) return true;
    std::vector<std::vector<common::StationIndex>> options(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
      options[i].push_back(q[i]);
      for (const track::Adjacent& a : map.neighbours(q[i])) options[i].push_back(a.station);
    }
    Q next(q.size());
    std::vector<std::size_t> pick(q.size(), 0);
    while (true) {
      for (std::size_t i = 0; i < q.size(); ++i) next[i] = options[i][pick[i]];
      StepPlan pair;
      pair.configurations = {q, next};
      if (stepRuleViolations(map, pair, q, next).empty() && seen.insert(next).second) queue.push(next);
      std::size_t i = 0;
      while (i < q.size() && ++pick[i] == options[i].size()) pick[i++] = 0;
      if (i == q.size()) break;
    }
  }
  return false;
}

}  // namespace rail_planner::planning::test
