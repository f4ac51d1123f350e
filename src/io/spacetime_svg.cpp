#include "rail_planner/io/spacetime_svg.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rail_planner/io/svg_document.hpp"
#include "rail_planner/timing/route_timing.hpp"
#include "rail_planner/timing/window_model.hpp"

namespace rail_planner::io {
namespace {

using common::kInfiniteTime;
using common::Time;

/// A "nice" tick step (1, 2 or 5 × 10^k) for about `target` ticks over `span`.
double niceStep(double span, int target) {
  if (!(span > 0.0)) return 1.0;
  const double raw = span / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

std::string tickLabel(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// The curve of one itinerary: (time, position) of the robot's centre.
struct Curve {
  std::vector<double> position_of_visit;  // cumulative distance at each visit
  std::vector<std::pair<Time, double>> points;
  Time end_time = 0.0;  // last finite time on the curve
  bool parked = false;  // open-ended at the end
};

Curve makeCurve(const track::TrackMap& map, const timing::WindowModel& model,
                const timing::Itinerary& itinerary) {
  Curve curve;
  const auto& visits = itinerary.visits;
  if (visits.empty()) return curve;
  const auto route = itinerary.route();
  double s = 0.0;
  for (std::size_t i = 0; i < visits.size(); ++i) {
    if (i > 0) {
      const auto segment = map.findSegment(visits[i - 1].station, visits[i].station);
      if (!segment) throw std::invalid_argument("[renderSpaceTimeSvg] visits are not joined");
      s += map.segment(*segment).length_m;
    }
    curve.position_of_visit.push_back(s);
    const auto pass = timing::passKindAt(map, model.kinematics(), route, i);
    const double half = model.passDuration(pass) / 2.0;
    Time arrive = visits[i].t_in;   // centred at the station
    Time leave = visits[i].t_out;
    switch (pass) {
      case timing::PassKind::Start: leave = visits[i].t_out - model.startExit(); break;
      case timing::PassKind::Goal: arrive = visits[i].t_in + model.goalEntry(); break;
      case timing::PassKind::Only: break;
      default:
        arrive = visits[i].t_in + half;
        leave = visits[i].t_out - half;
        break;
    }
    curve.points.emplace_back(arrive, s);
    if (leave == kInfiniteTime) {
      curve.parked = true;
      curve.end_time = arrive;
    } else {
      curve.points.emplace_back(std::max(arrive, leave), s);
      curve.end_time = std::max(arrive, leave);
    }
  }
  return curve;
}

}  // namespace

std::string renderSpaceTimeSvg(const track::TrackMap& map, const track::Kinematics& kinematics,
                               const std::vector<timing::Itinerary>& itineraries,
                               const std::vector<timing::Conflict>& conflicts,
                               const SpaceTimeOptions& options) {
  const timing::WindowModel model(kinematics);
  std::vector<Curve> curves;
  double t_min = kInfiniteTime;
  double t_end = 0.0;
  double s_max = 0.0;
  for (const auto& itinerary : itineraries) {
    curves.push_back(makeCurve(map, model, itinerary));
    const Curve& c = curves.back();
    if (!c.points.empty()) {
      t_min = std::min(t_min, c.points.front().first);
      t_end = std::max(t_end, c.end_time);
      s_max = std::max(s_max, c.position_of_visit.back());
    }
  }
  for (const auto& conflict : conflicts) {
    if (std::isfinite(conflict.t_begin)) t_end = std::max(t_end, conflict.t_begin);
  }
  if (!std::isfinite(t_min)) t_min = 0.0;
  t_min = std::min(t_min, 0.0);
  const double t_max = options.t_max > 0.0 ? options.t_max : t_min + (t_end - t_min) * 1.08 + 1.0;
  s_max = std::max(s_max, 1.0) * 1.04;

  // Layout: title on top, axes, legend on the right.
  const double left = 64.0;
  const double right = 170.0;
  const double top = options.title.empty() ? 24.0 : 48.0;
  const double bottom = 52.0;
  const double plot_w = options.width_px - left - right;
  const double plot_h = options.height_px - top - bottom;
  const auto X = [&](double t) { return left + (std::min(t, t_max) - t_min) / (t_max - t_min) * plot_w; };
  const auto Y = [&](double s) { return top + plot_h - s / s_max * plot_h; };

  SvgDocument svg(options.width_px, options.height_px);
  if (!options.title.empty()) svg.text(left, 28.0, options.title, 15.0, "start", "#111", "font-weight=\"bold\"");
  // Grid and ticks.
  const double t_step = niceStep(t_max - t_min, 10);
  for (double t = std::ceil(t_min / t_step) * t_step; t <= t_max + 1e-9; t += t_step) {
    svg.line(X(t), top, X(t), top + plot_h, "#e6e6e6", 1.0);
    svg.line(X(t), top + plot_h, X(t), top + plot_h + 5, "#333", 1.0);
    svg.text(X(t), top + plot_h + 18, tickLabel(t), 11.0, "middle");
  }
  const double s_step = niceStep(s_max, 8);
  for (double s = 0.0; s <= s_max + 1e-9; s += s_step) {
    svg.line(left, Y(s), left + plot_w, Y(s), "#e6e6e6", 1.0);
    svg.line(left - 5, Y(s), left, Y(s), "#333", 1.0);
    svg.text(left - 8, Y(s) + 4, tickLabel(s), 11.0, "end");
  }
  svg.rect(left, top, plot_w, plot_h, "none", "#333", 1.0);
  svg.text(left + plot_w / 2, options.height_px - 12, "time (s)", 12.0, "middle");
  svg.text(16, top + plot_h / 2, "distance along its route (m)", 12.0, "middle", "#222",
           "transform=\"rotate(-90 16 " + SvgDocument::num(top + plot_h / 2) + ")\"");

  const auto colourOf = [&](std::size_t i) -> std::string {
    if (i < options.colours.size() && !options.colours[i].empty()) return options.colours[i];
    return seriesColour(i);
  };

  // Conflicts first, under the curves: a dashed line at the time with the
  // kind and place on top, and a box on every robot's curve involved.
  std::size_t labelled = 0;
  for (const auto& conflict : conflicts) {
    const Time t0 = conflict.t_begin;
    const Time t1 = std::isfinite(conflict.t_end) ? std::max(conflict.t_end, t0) : t_max;
    if (t0 > t_max) continue;
    svg.line(X(t0), top, X(t0), top + plot_h, "#d62728", 0.8, "stroke-dasharray=\"3,3\" opacity=\"0.6\"");
    if (labelled < 10) {
      std::string place;
      if (conflict.atStation()) {
        place = std::to_string(map.station(conflict.station).id);
      } else if (conflict.from != common::kNoStation) {
        place = std::to_string(map.station(conflict.from).id) + "-" + std::to_string(map.station(conflict.to).id);
      }
      svg.text(X(t0) + 3, top + 12 + 11.0 * static_cast<double>(labelled % 5),
               std::string(timing::toString(conflict.kind)) + " @" + place, 9.0, "start", "#b01a1a");
      ++labelled;
    }
    for (std::size_t p = 0; p < conflict.itineraries.size(); ++p) {
      const std::size_t k = conflict.itineraries[p];
      if (k >= curves.size() || curves[k].position_of_visit.empty()) continue;
      const auto& visits = itineraries[k].visits;
      std::size_t v = p < conflict.visits.size() ? conflict.visits[p] : timing::kNoVisit;
      if (!conflict.atStation() && v == timing::kNoVisit) {
        // Find the visit the segment is driven from.
        for (std::size_t i = 0; i + 1 < visits.size(); ++i) {
          if (map.findSegment(visits[i].station, visits[i + 1].station) == conflict.segment &&
              visits[i].t_out <= t1 + 1e-6 && visits[i + 1].t_in >= t0 - 1e-6) {
            v = i;
            break;
          }
        }
      }
      if (v == timing::kNoVisit || v >= visits.size()) continue;
      const double s0 = curves[k].position_of_visit[v];
      const double s1 =
          conflict.atStation() || v + 1 >= visits.size() ? s0 : curves[k].position_of_visit[v + 1];
      const double y_top = std::min(Y(std::max(s0, s1)), Y(std::min(s0, s1)) - 10.0) - 2.0;
      const double y_bottom = std::max(Y(std::min(s0, s1)), y_top + 10.0) + 2.0;
      const double x0 = X(t0) - 2.0;
      const double x1 = std::max(X(t1) + 2.0, x0 + 10.0);
      svg.rect(x0, y_top, x1 - x0, y_bottom - y_top, "#d62728", "#d62728", 2.0, "fill-opacity=\"0.22\"");
    }
  }

  // The curves.
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const Curve& c = curves[k];
    if (c.points.empty()) continue;
    std::ostringstream points;
    for (const auto& [t, s] : c.points) points << SvgDocument::num(X(t)) << ',' << SvgDocument::num(Y(s)) << ' ';
    if (c.parked) points << SvgDocument::num(X(t_max)) << ',' << SvgDocument::num(Y(c.points.back().second));
    svg.polyline(points.str(), colourOf(k), 2.2);
    const auto& first = c.points.front();
    svg.polygon(SvgDocument::num(X(first.first)) + "," + SvgDocument::num(Y(first.second) - 6) + " " +
                    SvgDocument::num(X(first.first) - 5) + "," + SvgDocument::num(Y(first.second) + 4) + " " +
                    SvgDocument::num(X(first.first) + 5) + "," + SvgDocument::num(Y(first.second) + 4),
                colourOf(k));
    const auto& visits = itineraries[k].visits;
    const Time arrival_centre = c.parked ? c.end_time : kInfiniteTime;
    if (c.parked && arrival_centre <= t_max) {
      svg.circle(X(arrival_centre), Y(c.points.back().second), 4.5, colourOf(k), "white", 1.0);
    }
    // Station numbers at the start and the end of the curve.
    const double stagger = 11.0 * static_cast<double>(k % 4);
    svg.text(X(first.first) + 6, Y(first.second) - 6 - stagger,
             std::to_string(map.station(visits.front().station).id), 9.0, "start", colourOf(k));
    if (visits.size() > 1) {
      svg.text(X(c.end_time) + 6, Y(c.points.back().second) - 6 - stagger,
               std::to_string(map.station(visits.back().station).id), 9.0, "start", colourOf(k));
    }
  }

  // Markers (faults, delays).
  for (const auto& marker : options.markers) {
    if (marker.itinerary >= curves.size() || curves[marker.itinerary].points.empty()) continue;
    const Curve& c = curves[marker.itinerary];
    // Position at that time: interpolate along the curve.
    double s = c.points.back().second;
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const auto& [ta, sa] = c.points[i];
      const auto& [tb, sb] = c.points[i + 1];
      if (marker.time >= ta && marker.time <= tb) {
        s = tb > ta ? sa + (sb - sa) * (marker.time - ta) / (tb - ta) : sa;
        break;
      }
      if (marker.time < ta) {
        s = sa;
        break;
      }
    }
    const double x = X(marker.time);
    const double y = Y(s);
    svg.polygon(SvgDocument::num(x) + "," + SvgDocument::num(y - 7) + " " + SvgDocument::num(x + 7) + "," +
                    SvgDocument::num(y) + " " + SvgDocument::num(x) + "," + SvgDocument::num(y + 7) + " " +
                    SvgDocument::num(x - 7) + "," + SvgDocument::num(y),
                "#111", "white", 1.0);
    svg.text(x + 9, y + 14, marker.label, 10.0, "start", "#111");
  }

  // Legend.
  double ly = top + 8;
  const double lx = left + plot_w + 16;
  for (std::size_t k = 0; k < itineraries.size(); ++k) {
    const std::string label = k < options.labels.size() && !options.labels[k].empty()
                                  ? options.labels[k]
                                  : "robot " + std::to_string(itineraries[k].robot);
    svg.line(lx, ly, lx + 22, ly, colourOf(k), 3.0);
    svg.text(lx + 28, ly + 4, label, 11.0);
    ly += 18;
  }
  ly += 6;
  svg.rect(lx, ly - 6, 22, 12, "#d62728", "#d62728", 2.0, "fill-opacity=\"0.22\"");
  svg.text(lx + 28, ly + 4, "conflict (" + std::to_string(conflicts.size()) + ")", 11.0);
  ly += 18;
  svg.polygon(SvgDocument::num(lx + 11) + "," + SvgDocument::num(ly - 6) + " " + SvgDocument::num(lx + 5) + "," +
                  SvgDocument::num(ly + 4) + " " + SvgDocument::num(lx + 17) + "," + SvgDocument::num(ly + 4),
              "#555");
  svg.text(lx + 28, ly + 4, "start", 11.0);
  ly += 18;
  svg.circle(lx + 11, ly, 4.5, "#555", "white", 1.0);
  svg.text(lx + 28, ly + 4, "parked at target", 11.0);
  ly += 18;
  svg.text(lx, ly + 8, "flat = waiting", 10.0, "start", "#555");
  return svg.str();
}

}  // namespace rail_planner::io
