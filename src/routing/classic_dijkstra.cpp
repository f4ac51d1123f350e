#include "rail_planner/routing/classic_dijkstra.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/property_map.hpp>

#include "rail_planner/timing/route_timing.hpp"

namespace rail_planner::routing {

using common::StationIndex;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();

// Boost's Dijkstra has no stop condition; the documented way to end it early
// is to throw from the visitor. The exception never leaves this file.
struct GoalReached {
  std::uint32_t vertex;
};

template <class IsGoal>
class StopAtGoal : public boost::default_dijkstra_visitor {
 public:
  explicit StopAtGoal(IsGoal is_goal) : is_goal_(is_goal) {}
  // A vertex's distance is final when it is examined (popped).
  template <class Graph>
  void examine_vertex(std::uint32_t v, const Graph&) const {
    if (is_goal_(v)) throw GoalReached{v};
  }

 private:
  IsGoal is_goal_;
};

/// Runs boost::dijkstra_shortest_paths from `source` until is_goal(v) pops.
/// @return the goal vertex reached, or kNoVertex
template <class Graph, class WeightMap, class IsGoal>
std::uint32_t runDijkstra(const Graph& graph, std::uint32_t source, WeightMap weights,
                          IsGoal is_goal, std::vector<double>& distance,
                          std::vector<std::uint32_t>& predecessor) {
  const std::size_t n = boost::num_vertices(graph);
  distance.assign(n, kInfinity);
  predecessor.resize(n);
  try {
    boost::dijkstra_shortest_paths(
        graph, source,
        boost::predecessor_map(boost::make_iterator_property_map(
                                   predecessor.begin(), boost::get(boost::vertex_index, graph)))
            .distance_map(boost::make_iterator_property_map(
                distance.begin(), boost::get(boost::vertex_index, graph)))
            .weight_map(weights)
            .distance_inf(kInfinity)
            .visitor(StopAtGoal<IsGoal>(is_goal)));
  } catch (const GoalReached& reached) {
    // Boost queues every discovered vertex, even one whose relaxation failed
    // (a +inf weight): the goal popped at +inf is unreachable.
    if (distance[reached.vertex] == kInfinity) return kNoVertex;
    return reached.vertex;
  }
  return kNoVertex;
}

}  // namespace

ClassicDijkstra::ClassicDijkstra(const track::TrackMap& map, const track::Kinematics& kinematics)
    : graph_(map), model_(kinematics) {
  const double minimum = kinematics.minimumSegmentLength();
  for (std::size_t i = 0; i < map.segmentCount(); ++i) {
    const auto& segment = map.segments()[i];
    if (!(segment.length_m >= minimum)) {
      std::ostringstream message;
      message << "[ClassicDijkstra::ClassicDijkstra] segment " << map.station(segment.a).id
              << "-" << map.station(segment.b).id << " is " << segment.length_m
              << " m long, shorter than L_a + L_n = " << minimum << " m";
      throw std::invalid_argument(message.str());
    }
  }

  const std::size_t arcs = graph_.arcCount();
  const std::size_t stations = graph_.stationCount();
  // allowed[a]: arc a may be driven (not against a one-way segment).
  std::vector<bool> allowed(arcs);
  for (ArcIndex a = 0; a < arcs; ++a) {
    allowed[a] = map.segments()[graph_.arcSegment(a)].allowsFrom(graph_.arcSource(a));
  }
  arc_lengths_.resize(arcs);
  // An arc against a one-way segment weighs +inf: never relaxed.
  for (ArcIndex a = 0; a < arcs; ++a) {
    arc_lengths_[a] = allowed[a] ? graph_.arcLength(a) : kInfinity;
  }

  // Arc-state graph, rows in vertex order so the CSR keeps the numbering.
  // Transitions only between allowed arcs (from the start states: onto them).
  std::size_t transitions = 0;
  for (ArcIndex a = 0; a < arcs; ++a) {
    if (!allowed[a]) continue;
    ++transitions;  // the start-state edge onto a
    const auto range = graph_.arcsFrom(graph_.arcTarget(a));
    for (ArcIndex b = range.first; b < range.second; ++b) transitions += allowed[b] ? 1 : 0;
  }
  if (arcs + stations >= kNoVertex || transitions >= kNoVertex) {
    throw std::length_error("[ClassicDijkstra::ClassicDijkstra] map too large for 32-bit indices");
  }
  const double v_s = kinematics.straight_speed_mps;
  const double turn_surcharge = model_.turnPass() - model_.straightPass();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<TransitionProperties> properties;
  edges.reserve(transitions);
  properties.reserve(transitions);
  for (ArcIndex a = 0; a < arcs; ++a) {
    const StationIndex previous = graph_.arcSource(a);
    const StationIndex via = graph_.arcTarget(a);
    const auto range = graph_.arcsFrom(via);
    if (!allowed[a]) continue;
    for (ArcIndex b = range.first; b < range.second; ++b) {
      if (!allowed[b]) continue;
      const bool turn =
          map.isTurn(previous, via, graph_.arcTarget(b), kinematics.turn_angle_deg);
      edges.emplace_back(a, b);
      properties.push_back(
          TransitionProperties{graph_.arcLength(b) / v_s + (turn ? turn_surcharge : 0.0)});
    }
  }
  for (StationIndex s = 0; s < stations; ++s) {
    const auto range = graph_.arcsFrom(s);
    for (ArcIndex b = range.first; b < range.second; ++b) {
      if (!allowed[b]) continue;
      edges.emplace_back(static_cast<std::uint32_t>(arcs + s), b);
      properties.push_back(TransitionProperties{graph_.arcLength(b) / v_s});
    }
  }
  arc_states_ = ArcStateGraph(boost::edges_are_sorted, edges.begin(), edges.end(),
                              properties.begin(), static_cast<std::uint32_t>(arcs + stations));
}

void ClassicDijkstra::checkStations(const char* method, StationIndex from, StationIndex to) const {
  const std::size_t n = graph_.stationCount();
  for (const StationIndex s : {from, to}) {
    if (s >= n) {
      throw std::out_of_range(std::string("[ClassicDijkstra::") + method + "] station index " +
                              std::to_string(s) + " out of range (" + std::to_string(n) +
                              " stations)");
    }
  }
}

Route ClassicDijkstra::finishRoute(std::vector<StationIndex> stations, double cost) const {
  const timing::RouteTiming timing = timing::computeRouteTiming(
      graph_.map(), model_, stations, 0.0, {}, /*park_at_goal=*/false);
  Route route;
  route.found = true;
  route.stations = std::move(stations);
  route.length_m = timing.distance_m;
  route.travel_time_s = timing.travel_time;
  route.turns = timing.turns;
  route.cost = cost;
  return route;
}

Route ClassicDijkstra::searchStations(StationIndex from, StationIndex to,
                                      const std::vector<double>& arc_weights) const {
  if (from == to) return finishRoute({from}, 0.0);
  const StationGraph& graph = graph_.graph();
  std::vector<double> distance;
  std::vector<std::uint32_t> predecessor;
  const auto weights =
      boost::make_iterator_property_map(arc_weights.begin(), boost::get(boost::edge_index, graph));
  const std::uint32_t reached = runDijkstra(
      graph, from, weights, [to](std::uint32_t v) { return v == to; }, distance, predecessor);
  if (reached == kNoVertex) return Route{};
  std::vector<StationIndex> stations;
  for (std::uint32_t v = to; v != from; v = predecessor[v]) stations.push_back(v);
  stations.push_back(from);
  std::reverse(stations.begin(), stations.end());
  return finishRoute(std::move(stations), distance[to]);
}

Route ClassicDijkstra::shortestByLength(StationIndex from, StationIndex to) const {
  checkStations("shortestByLength", from, to);
  return searchStations(from, to, arc_lengths_);
}

Route ClassicDijkstra::shortestByWeights(StationIndex from, StationIndex to,
                                         const EdgeWeightFunction& weight) const {
  checkStations("shortestByWeights", from, to);
  if (!weight) {
    throw std::invalid_argument("[ClassicDijkstra::shortestByWeights] empty weight function");
  }
  std::vector<double> weights(graph_.arcCount());
  for (ArcIndex a = 0; a < weights.size(); ++a) {
    const double w = weight(graph_.arcView(a));
    if (std::isnan(w) || w < 0.0) {
      std::ostringstream message;
      message << "[ClassicDijkstra::shortestByWeights] weight of the arc from station "
              << graph_.map().station(graph_.arcSource(a)).id << " to "
              << graph_.map().station(graph_.arcTarget(a)).id << " is " << w
              << "; weights must be >= 0 (or +inf)";
      throw std::invalid_argument(message.str());
    }
    // Never against a one-way segment, whatever the weighting says.
    const bool allowed = graph_.map().segments()[graph_.arcSegment(a)].allowsFrom(graph_.arcSource(a));
    weights[a] = allowed ? w : kInfinity;
  }
  return searchStations(from, to, weights);
}

Route ClassicDijkstra::fastest(StationIndex from, StationIndex to) const {
  checkStations("fastest", from, to);
  if (from == to) return finishRoute({from}, 0.0);
  const auto arcs = static_cast<std::uint32_t>(graph_.arcCount());
  const std::uint32_t source = arcs + from;
  std::vector<double> distance;
  std::vector<std::uint32_t> predecessor;
  const TrackGraph& graph = graph_;
  const std::uint32_t reached = runDijkstra(
      arc_states_, source, boost::get(&TransitionProperties::time_s, arc_states_),
      [&graph, arcs, to](std::uint32_t v) { return v < arcs && graph.arcTarget(v) == to; },
      distance, predecessor);
  if (reached == kNoVertex) return Route{};
  std::vector<StationIndex> stations;
  for (std::uint32_t v = reached; v != source; v = predecessor[v]) {
    stations.push_back(graph_.arcTarget(v));
  }
  stations.push_back(from);
  std::reverse(stations.begin(), stations.end());
  return finishRoute(std::move(stations), distance[reached]);
}

}  // namespace rail_planner::routing
