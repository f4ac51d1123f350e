// A lower bound on the MAPF sum of costs from single-lane corridors (issue
// 13: is soc / Σ shortest <= 1.30 reachable on rail_ring 30?).
//
//   corridor_bound [--data DIR] [--map FILE --scen FILE --agents K] [--min-length N]
//
// Defaults: rail_ring.map with rail_ring-k30.scen, 30 agents (paths under
// DIR, default ../shared/data). Prints Σ shortest, the bound and both over Σ shortest.
//
// The argument. A corridor is a maximal chain of >= N cells (default 3) with
// exactly two neighbours each (no siding). Two agents that drive through one
// corridor in opposite directions cannot be inside it at once (they would
// have to swap in a single lane), and agents driving it the same way keep
// their order and enter at distinct timesteps. Every agent's path either
// drives through no corridor end to end, or has a first such traversal
// (corridor c, direction d). Relaxations, each only lowering the bound:
// only the first traversal of a path is constrained; an agent reaches the
// entry cell of (c, d) no earlier than its distance there on the grid
// without corridor cells (+1), spends at least the corridor's length inside
// and then goes to its goal on the free grid; it meets nobody else
// anywhere. Then the agents of one (c, d) entering at times e_1 < e_2 < ...
// and those of (c, -d) obey: an entry after an entry of the other direction
// at t comes no earlier than t + length. For a given choice of (c, d) or
// "none" per agent, the least total waiting of each corridor is a small
// dynamic programme over (agents of each direction scheduled, direction of
// the last entry) with Pareto sets of (last entry time, waiting) (first come
// first served within a direction is optimal among equal agents); the
// choices are searched by branch and bound, since waiting never falls when
// an agent is added to a corridor. Agents whose start or goal lies inside a
// corridor are not handled (the tool says so and stops).
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "rail_planner/track/moving_ai_loader.hpp"

namespace {

using namespace rail_planner;
using common::StationIndex;

constexpr long kInf = std::numeric_limits<long>::max() / 4;

struct Corridor {
  std::vector<StationIndex> cells;         // in chain order
  std::array<StationIndex, 2> outside{};   // the neighbour beyond cells.front() / cells.back()
};

// Breadth-first distances from `from`, never entering a cell with blocked[cell] != 0.
std::vector<long> distances(const track::TrackMap& map, StationIndex from, const std::vector<char>& blocked) {
  std::vector<long> dist(map.stationCount(), kInf);
  if (blocked[from] != 0) return dist;
  dist[from] = 0;
  std::deque<StationIndex> queue{from};
  while (!queue.empty()) {
    const StationIndex s = queue.front();
    queue.pop_front();
    for (const auto& next : map.neighbours(s)) {
      if (blocked[next.station] != 0 || dist[next.station] != kInf) continue;
      dist[next.station] = dist[s] + 1;
      queue.push_back(next.station);
    }
  }
  return dist;
}

// One option of an agent: its first corridor traversal (or none).
struct Option {
  int corridor = -1;  // -1: none
  int direction = 0;  // 0: cells.front() -> cells.back()
  long release = 0;   // earliest entry timestep into the first cell
  long delay = 0;     // its delay over its shortest path without waiting
};

struct Entry {
  long release;
  long delay;
};

// Least total waiting in one corridor of `length` cells, agents of each
// direction given by release (sorted).
long corridorWait(const std::array<std::vector<long>, 2>& releases, long length) {
  const std::size_t a = releases[0].size();
  const std::size_t b = releases[1].size();
  if (a == 0 || b == 0) {
    long wait = 0;
    for (const auto& r : releases) {
      long t = -kInf;
      for (const long release : r) {
        t = std::max(release, t + 1);
        wait += t - release;
      }
    }
    return wait;
  }
  // front[i][j][d]: Pareto set of (last entry time, waiting).
  using Set = std::vector<std::pair<long, long>>;
  std::vector<std::vector<std::array<Set, 2>>> front(a + 1, std::vector<std::array<Set, 2>>(b + 1));
  const auto insert = [](Set& set, long t, long w) {
    for (const auto& [t2, w2] : set) {
      if (t2 <= t && w2 <= w) return;
    }
    set.erase(std::remove_if(set.begin(), set.end(), [&](const auto& p) { return p.first >= t && p.second >= w; }),
              set.end());
    set.emplace_back(t, w);
  };
  insert(front[1][0][0], releases[0][0], 0);
  insert(front[0][1][1], releases[1][0], 0);
  long best = kInf;
  for (std::size_t i = 0; i <= a; ++i) {
    for (std::size_t j = 0; j <= b; ++j) {
      for (int d = 0; d < 2; ++d) {
        for (const auto& [t, w] : front[i][j][d]) {
          if (i == a && j == b) best = std::min(best, w);
          if (i < a) {
            const long e = std::max(releases[0][i], t + (d == 0 ? 1 : length));
            insert(front[i + 1][j][0], e, w + e - releases[0][i]);
          }
          if (j < b) {
            const long e = std::max(releases[1][j], t + (d == 1 ? 1 : length));
            insert(front[i][j + 1][1], e, w + e - releases[1][j]);
          }
        }
      }
    }
  }
  return best;
}

struct Search {
  std::vector<std::vector<Option>> options;  // per agent, cheapest first
  std::vector<Corridor> corridors;
  long best = kInf;
  std::size_t nodes = 0;
  std::vector<std::array<std::vector<long>, 2>> chosen;  // per corridor: releases

  long waits() const {
    long total = 0;
    for (std::size_t c = 0; c < corridors.size(); ++c) {
      auto sorted = chosen[c];
      for (auto& r : sorted) std::sort(r.begin(), r.end());
      total += corridorWait(sorted, static_cast<long>(corridors[c].cells.size()));
    }
    return total;
  }

  void run(std::size_t agent, long detours) {
    ++nodes;
    if (detours >= best) return;
    const long bound = detours + waits();
    if (bound >= best) return;
    if (agent == options.size()) {
      best = bound;
      return;
    }
    for (const Option& option : options[agent]) {
      if (option.corridor >= 0) chosen[option.corridor][option.direction].push_back(option.release);
      run(agent + 1, detours + option.delay);
      if (option.corridor >= 0) chosen[option.corridor][option.direction].pop_back();
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string data = SHARED_DATA_DIR;
  std::string map_file = "mapf/synthetic/rail_ring.map";
  std::string scen_file = "mapf/synthetic/rail_ring-k30.scen";
  std::size_t count = 30;
  std::size_t min_length = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--data") data = argv[i + 1];
    else if (flag == "--map") map_file = argv[i + 1];
    else if (flag == "--scen") scen_file = argv[i + 1];
    else if (flag == "--agents") count = std::stoul(argv[i + 1]);
    else if (flag == "--min-length") min_length = std::stoul(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 1;
    }
  }
  const auto path = [&](const std::string& file) { return file.front() == '/' ? file : data + "/" + file; };
  const track::MovingAiMap grid = track::loadMovingAiMap(path(map_file), 1.0);
  const auto agents = track::loadMovingAiScenario(path(scen_file), count);
  const track::TrackMap& map = grid.track;
  const std::size_t n = map.stationCount();
  const auto lane = [&](StationIndex s) {
    const auto& next = map.neighbours(s);
    return next.size() == 2 && next[0].station != next[1].station;
  };
  // The corridors.
  std::vector<Corridor> corridors;
  std::vector<int> corridor_of(n, -1);
  std::vector<char> seen(n, 0);
  for (StationIndex s = 0; s < n; ++s) {
    if (seen[s] != 0 || !lane(s)) continue;
    seen[s] = 1;
    std::array<std::vector<StationIndex>, 2> arms;
    std::array<StationIndex, 2> ends{};
    for (int side = 0; side < 2; ++side) {
      StationIndex previous = s;
      StationIndex current = map.neighbours(s)[static_cast<std::size_t>(side)].station;
      while (seen[current] == 0 && lane(current)) {
        seen[current] = 1;
        arms[static_cast<std::size_t>(side)].push_back(current);
        const auto& next = map.neighbours(current);
        const StationIndex ahead = next[0].station == previous ? next[1].station : next[0].station;
        previous = current;
        current = ahead;
      }
      ends[static_cast<std::size_t>(side)] = current;
    }
    Corridor corridor;
    corridor.cells.assign(arms[0].rbegin(), arms[0].rend());
    corridor.cells.push_back(s);
    corridor.cells.insert(corridor.cells.end(), arms[1].begin(), arms[1].end());
    corridor.outside = ends;
    if (corridor.cells.size() < min_length || lane(ends[0]) || lane(ends[1])) continue;  // too short, or a loop
    for (const StationIndex cell : corridor.cells) corridor_of[cell] = static_cast<int>(corridors.size());
    corridors.push_back(std::move(corridor));
  }
  std::vector<char> open(n, 0);
  std::vector<char> no_corridors(n, 0);
  for (StationIndex s = 0; s < n; ++s) no_corridors[s] = corridor_of[s] >= 0 ? 1 : 0;
  Search search;
  search.corridors = corridors;
  search.chosen.resize(corridors.size());
  long sum_shortest = 0;
  for (std::size_t k = 0; k < agents.size(); ++k) {
    const StationIndex start = *grid.stationAt(agents[k].start.x, agents[k].start.y);
    const StationIndex goal = *grid.stationAt(agents[k].goal.x, agents[k].goal.y);
    if (corridor_of[start] >= 0 || corridor_of[goal] >= 0) {
      std::printf("agent %zu starts or ends inside a corridor: not handled\n", k);
      return 1;
    }
    const auto free_from_start = distances(map, start, open);
    const auto avoid_from_start = distances(map, start, no_corridors);
    const auto free_to_goal = distances(map, goal, open);
    const long shortest = free_from_start[goal];
    sum_shortest += shortest;
    std::vector<Option> options;
    if (avoid_from_start[goal] < kInf) options.push_back({-1, 0, 0, avoid_from_start[goal] - shortest});
    for (std::size_t c = 0; c < corridors.size(); ++c) {
      const long length = static_cast<long>(corridors[c].cells.size());
      for (int d = 0; d < 2; ++d) {
        const StationIndex before = corridors[c].outside[static_cast<std::size_t>(d)];
        const StationIndex after = corridors[c].outside[static_cast<std::size_t>(1 - d)];
        if (avoid_from_start[before] >= kInf || free_to_goal[after] >= kInf) continue;
        const long release = avoid_from_start[before] + 1;
        const long delay = release + length + free_to_goal[after] - shortest;
        options.push_back({static_cast<int>(c), d, release, delay});
      }
    }
    std::sort(options.begin(), options.end(), [](const Option& x, const Option& y) { return x.delay < y.delay; });
    search.options.push_back(options);
  }
  // Agents with the fewest cheap options first: the bound bites early.
  std::stable_sort(search.options.begin(), search.options.end(),
                   [](const auto& x, const auto& y) { return x.size() < y.size(); });
  search.run(0, 0);
  std::printf("corridors %zu (cells:", corridors.size());
  for (const auto& corridor : corridors) std::printf(" %zu", corridor.cells.size());
  std::printf("), agents %zu, search nodes %zu\n", agents.size(), search.nodes);
  std::printf("sum of shortest %ld, lower bound on soc %ld (+%ld), bound / shortest %.4f\n", sum_shortest,
              sum_shortest + search.best, search.best,
              static_cast<double>(sum_shortest + search.best) / static_cast<double>(sum_shortest));
  return 0;
}
