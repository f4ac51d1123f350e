#include "rail_planner/planning/config_space_timing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::planning {

using common::Duration;
using common::StationIndex;
using common::Time;

namespace {

// Opposite occupancies of a segment must not touch (the validator's rule).
constexpr Duration kOppositeMargin = 1e-6;

// One robot's route with the steps of its visits.
struct RobotRoute {
  std::vector<StationIndex> stations;
  std::vector<std::size_t> arrive;  // first configuration at the station
  std::vector<std::size_t> leave;   // last configuration at it (the last visit: the plan's end)
  std::vector<timing::PassKind> pass;
  std::vector<Duration> gap;        // per driven segment: its open-track time
  std::vector<common::SegmentIndex> segment;
  std::size_t first_node = 0;       // departures: nodes first_node .. first_node + size - 2
};

struct Edge {
  std::size_t from;
  std::size_t to;
  Duration weight;
};

}  // namespace

std::vector<timing::Itinerary> timeStepPlan(const track::TrackMap& map, const timing::WindowModel& model,
                                            const StepPlan& plan, const std::vector<Request>& requests,
                                            Time epoch, const std::vector<VisitDelay>& delays) {
  const std::string where = "[timeStepPlan] ";
  const auto& qs = plan.configurations;
  if (qs.empty()) throw std::invalid_argument(where + "empty step plan");
  if (qs.front().size() != requests.size()) {
    throw std::invalid_argument(where + "the plan has " + std::to_string(qs.front().size()) +
                                " robots, the requests " + std::to_string(requests.size()));
  }
  const track::Kinematics& kinematics = model.kinematics();
  const std::size_t robots = requests.size();

  // Routes, and the departure nodes with their own-route lower bounds and edges.
  std::vector<RobotRoute> routes(robots);
  std::size_t nodes = 0;
  for (std::size_t r = 0; r < robots; ++r) {
    const Request& request = requests[r];
    if (!(epoch <= request.release_time)) {
      throw std::invalid_argument(where + "the epoch is after robot " + std::to_string(request.robot) +
                                  "'s release time");
    }
    RobotRoute& route = routes[r];
    for (std::size_t t = 0; t < qs.size(); ++t) {
      if (qs[t].size() != robots) throw std::invalid_argument(where + "configurations differ in size");
      const StationIndex s = qs[t][r];
      if (s >= map.stationCount()) throw std::invalid_argument(where + "station outside the map");
      if (!route.stations.empty() && route.stations.back() == s) {
        route.leave.back() = t;
        continue;
      }
      if (!route.stations.empty()) {
        const auto segment = map.findSegment(route.stations.back(), s);
        if (!segment) {
          throw std::invalid_argument(where + "robot " + std::to_string(request.robot) + " jumps from station " +
                                      std::to_string(map.station(route.stations.back()).id) + " to " +
                                      std::to_string(map.station(s).id) + " at step " + std::to_string(t));
        }
        route.segment.push_back(*segment);
        route.gap.push_back(model.segmentGap(map.segment(*segment).length_m));
      }
      route.stations.push_back(s);
      route.arrive.push_back(t);
      route.leave.push_back(t);
    }
    if (route.stations.front() != request.start || route.stations.back() != request.goal) {
      throw std::invalid_argument(where + "robot " + std::to_string(request.robot) +
                                  ": the plan does not go from its start to its goal");
    }
    for (std::size_t k = 0; k < route.stations.size(); ++k) {
      route.pass.push_back(timing::passKindAt(map, kinematics, route.stations, k));
    }
    route.first_node = nodes;
    nodes += route.stations.size() - 1;
  }
  std::vector<Time> earliest(nodes, -common::kInfiniteTime);
  std::vector<Edge> edges;  // node `to` departs at least `weight` after node `from`
  edges.reserve(3 * nodes);
  const auto node = [&](std::size_t r, std::size_t k) { return routes[r].first_node + k; };
  const auto lag = [&](std::size_t r, std::size_t k) { return model.bodyLag(routes[r].pass[k]); };
  // Delays: extra time stopped in a zone (a late robot), on top of its pass.
  std::vector<Duration> delay(nodes, 0.0);
  for (const VisitDelay& d : delays) {
    if (d.robot >= robots || d.visit >= routes[d.robot].stations.size() || !std::isfinite(d.delay_s) ||
        d.delay_s < 0.0) {
      throw std::invalid_argument(where + "a delay names no visit of the plan, or is negative");
    }
    if (d.visit + 1 < routes[d.robot].stations.size()) delay[node(d.robot, d.visit)] += d.delay_s;
  }
  for (std::size_t r = 0; r < robots; ++r) {
    const RobotRoute& route = routes[r];
    if (route.stations.size() < 2) continue;
    earliest[node(r, 0)] = std::max(epoch, requests[r].release_time) + model.startExit() + delay[node(r, 0)];
    for (std::size_t k = 1; k + 1 < route.stations.size(); ++k) {
      edges.push_back(
          {node(r, k - 1), node(r, k), route.gap[k - 1] + model.passDuration(route.pass[k]) + delay[node(r, k)]});
    }
  }

  // Station order: who is in each zone, in step order.
  std::vector<std::vector<std::tuple<std::size_t, std::size_t, std::size_t>>> at_station(map.stationCount());
  std::vector<std::vector<std::tuple<std::size_t, std::size_t, std::size_t>>> on_segment(map.segmentCount());
  for (std::size_t r = 0; r < robots; ++r) {
    const RobotRoute& route = routes[r];
    for (std::size_t k = 0; k < route.stations.size(); ++k) {
      at_station[route.stations[k]].emplace_back(route.arrive[k], r, k);
      if (k + 1 < route.stations.size()) on_segment[route.segment[k]].emplace_back(route.leave[k], r, k);
    }
  }
  for (auto& visits : at_station) {
    std::sort(visits.begin(), visits.end());
    for (std::size_t i = 1; i < visits.size(); ++i) {
      const auto [t_a, a, ka] = visits[i - 1];
      const auto [t_b, b, kb] = visits[i];
      if (t_a == t_b || kb == 0 || ka + 1 == routes[a].stations.size()) {
        throw std::invalid_argument(where + "two robots hold station " +
                                    std::to_string(map.station(routes[a].stations[ka]).id) +
                                    " at once in the step plan");
      }
      // b's front enters no earlier than a's rear leaves: D_b(kb-1) + gap >= D_a(ka).
      edges.push_back({node(a, ka), node(b, kb - 1), -routes[b].gap[kb - 1]});
    }
  }
  for (std::size_t segment = 0; segment < on_segment.size(); ++segment) {
    auto& passes = on_segment[segment];
    std::sort(passes.begin(), passes.end());
    const int capacity = kinematics.segmentCapacity(map.segment(static_cast<common::SegmentIndex>(segment)).length_m);
    for (std::size_t i = 1; i < passes.size(); ++i) {
      const auto [t_x, x, kx] = passes[i - 1];
      const auto [t_y, y, ky] = passes[i];
      if (t_x == t_y) throw std::invalid_argument(where + "two robots on one segment in one step");
      const bool same = routes[x].stations[kx] == routes[y].stations[ky];
      // Occupancy of a pass from visit k: [D − lag(k), D + gap + lag(k + 1)].
      const Duration exit_x = routes[x].gap[kx] + lag(x, kx + 1);
      Duration weight = same ? std::max(lag(x, kx + 1) - lag(y, ky + 1), lag(y, ky) - lag(x, kx))
                             : exit_x + lag(y, ky) + kOppositeMargin;
      edges.push_back({node(x, kx), node(y, ky), weight});
      if (i >= static_cast<std::size_t>(capacity)) {
        const auto [t_c, c, kc] = passes[i - static_cast<std::size_t>(capacity)];
        edges.push_back({node(c, kc), node(y, ky), routes[c].gap[kc] + lag(c, kc + 1) + lag(y, ky)});
      }
    }
  }

  // Longest path in topological order (Kahn), over the edges grouped by their tail.
  std::vector<std::size_t> first(nodes + 1, 0);
  std::vector<std::size_t> indegree(nodes, 0);
  for (const Edge& e : edges) {
    ++first[e.from + 1];
    ++indegree[e.to];
  }
  for (std::size_t v = 0; v < nodes; ++v) first[v + 1] += first[v];
  std::vector<std::pair<std::size_t, Duration>> out(edges.size());
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (const Edge& e : edges) out[fill[e.from]++] = {e.to, e.weight};
  }
  std::vector<std::size_t> ready;
  for (std::size_t v = 0; v < nodes; ++v) {
    if (indegree[v] == 0) ready.push_back(v);
  }
  std::size_t done = 0;
  while (!ready.empty()) {
    const std::size_t v = ready.back();
    ready.pop_back();
    ++done;
    for (std::size_t i = first[v]; i < first[v + 1]; ++i) {
      const auto [to, weight] = out[i];
      earliest[to] = std::max(earliest[to], earliest[v] + weight);
      if (--indegree[to] == 0) ready.push_back(to);
    }
  }
  if (done != nodes) {
    throw std::invalid_argument(where + "the pass order has a cycle (a ring of simultaneous moves)");
  }

  // Windows through computeRouteTiming with the waits found.
  std::vector<timing::Itinerary> itineraries(robots);
  for (std::size_t r = 0; r < robots; ++r) {
    const RobotRoute& route = routes[r];
    const Request& request = requests[r];
    timing::Itinerary& itinerary = itineraries[r];
    itinerary.robot = request.robot;
    itinerary.priority = request.priority;
    if (route.stations.size() == 1) {
      itinerary.visits.push_back({route.stations[0], epoch, common::kInfiniteTime});
      itinerary.departure = request.release_time;
      itinerary.arrival = request.release_time;
      continue;
    }
    std::vector<Duration> waits(route.stations.size(), 0.0);
    Time t_in = epoch;
    for (std::size_t k = 0; k + 1 < route.stations.size(); ++k) {
      const Time t_out = earliest[node(r, k)];
      waits[k] = std::max(0.0, t_out - t_in - model.passDuration(route.pass[k]));
      t_in = t_in + waits[k] + model.passDuration(route.pass[k]) + route.gap[k];
    }
    const timing::RouteTiming timed = timing::computeRouteTiming(map, model, route.stations, epoch, waits, true);
    for (const timing::StationWindow& window : timed.stations) {
      itinerary.visits.push_back({window.station, window.t_in, window.t_out});
    }
    itinerary.departure = itinerary.visits.front().t_out;
    itinerary.arrival = timed.arrival;
    itinerary.travel_time = timed.arrival - request.release_time;
    itinerary.waiting = std::max(0.0, timed.waiting - (request.release_time - epoch));
    itinerary.distance_m = timed.distance_m;
    itinerary.weighted_distance = timed.distance_m;
    itinerary.turns = timed.turns;
  }
  return itineraries;
}

std::vector<std::vector<std::optional<PassPredecessor>>> stationPassOrder(const StepPlan& plan) {
  std::vector<std::vector<std::optional<PassPredecessor>>> order;
  if (plan.configurations.empty()) return order;
  const std::size_t robots = plan.configurations.front().size();
  order.resize(robots);
  // The last robot to have come into each station so far, with its visit.
  std::unordered_map<StationIndex, PassPredecessor> last;
  for (std::size_t t = 0; t < plan.configurations.size(); ++t) {
    const auto& q = plan.configurations[t];
    if (q.size() != robots) throw std::invalid_argument("[stationPassOrder] configurations differ in size");
    for (std::size_t r = 0; r < robots; ++r) {
      if (t > 0 && plan.configurations[t - 1][r] == q[r]) continue;
      const auto before = last.find(q[r]);
      order[r].push_back(before == last.end() ? std::nullopt : std::optional<PassPredecessor>(before->second));
    }
    for (std::size_t r = 0; r < robots; ++r) {
      if (t > 0 && plan.configurations[t - 1][r] == q[r]) continue;
      last[q[r]] = PassPredecessor{r, order[r].size() - 1};
    }
  }
  return order;
}

}  // namespace rail_planner::planning
