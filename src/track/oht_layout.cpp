#include "rail_planner/track/oht_layout.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace rail_planner::track {

namespace {

using common::StationIndex;

constexpr int kMaxBays = 1000;
constexpr int kMaxToolsPerBay = 10000;
constexpr std::size_t kMaxStations = 1000000;
constexpr int kBayPitch = 6;       ///< x distance between neighbouring bay slots (m)
constexpr double kLaneY = 2.0;     ///< the interbay lanes at y = +2 (east) and -2 (west)

/// Stations along one bay lane: two per port, one before the first, one after the last.
int laneLength(int ports_on_lane) { return 2 * ports_on_lane + 2; }
int inLanePorts(int tools) { return (tools + 1) / 2; }
int outLanePorts(int tools) { return tools / 2; }
/// Both bay lanes have the length of the longer one.
int bayLaneLength(int tools) { return laneLength(inLanePorts(tools)); }
int slotCount(int bays) { return (bays + 1) / 2; }
/// The interbay lanes run from x = 0 to x = laneEnd (one station per metre).
int laneEnd(int bays) { return kBayPitch * slotCount(bays) + 3; }

/// Builds the map; one instance per generateOhtLayout() call.
class Builder {
 public:
  explicit Builder(const OhtLayoutOptions& options) : options_(options), rng_(options.seed) {}

  WorkshopConfig build() {
    config_.name = "oht_fab_b" + std::to_string(options_.bays) + "_t" +
                   std::to_string(options_.tools_per_bay) + "_s" + std::to_string(options_.seed);
    buildInterbay();
    for (int bay = 0; bay < options_.bays; ++bay) buildBay(bay);
    buildInterbayShortcuts();
    placeFleet();
    return std::move(config_);
  }

 private:
  StationIndex station(StationKind kind, double x, double y, const std::string& name = "") {
    const auto id = static_cast<common::StationId>(config_.track.stationCount() + 1);
    return config_.track.addStation(Station{id, kind, {x, y}, name});
  }
  void oneWay(StationIndex from, StationIndex to) {
    config_.track.addSegment(from, to, std::nullopt, SegmentDirection::Forward);
  }
  /// A station on a one-way siding beside lane[i] → lane[i + 1], `side` m off the lane.
  StationIndex siding(const std::vector<StationIndex>& lane, std::size_t i, double side_x,
                      double side_y, StationKind kind, const std::string& name) {
    const common::Point2 a = config_.track.station(lane[i]).position_m;
    const common::Point2 b = config_.track.station(lane[i + 1]).position_m;
    const StationIndex s =
        station(kind, (a.x() + b.x()) / 2.0 + side_x, (a.y() + b.y()) / 2.0 + side_y, name);
    oneWay(lane[i], s);
    oneWay(s, lane[i + 1]);
    return s;
  }

  void buildInterbay() {
    const int end = laneEnd(options_.bays);
    for (int x = 0; x <= end; ++x) upper_.push_back(station(StationKind::Junction, x, kLaneY));
    for (int x = 0; x <= end; ++x) lower_.push_back(station(StationKind::Junction, x, -kLaneY));
    for (int x = 0; x < end; ++x) oneWay(upper_[x], upper_[x + 1]);   // east
    for (int x = end; x > 0; --x) oneWay(lower_[x], lower_[x - 1]);   // west
    oneWay(upper_[end], lower_[end]);
    oneWay(lower_[0], upper_[0]);
  }

  /// Bay `bay` in slot bay / 2, above the upper lane (even) or below the lower lane (odd).
  void buildBay(int bay) {
    const int slot = bay / 2;
    const bool above = bay % 2 == 0;
    const double sign = above ? 1.0 : -1.0;
    const int x0 = 3 + kBayPitch * slot;
    // Upper lane (east): leave at x0, come back at x0 + 2. Lower lane (west):
    // leave at x0 + 2, come back at x0.
    const int in_x = above ? x0 : x0 + 2;
    const int out_x = above ? x0 + 2 : x0;
    const std::vector<StationIndex>& interbay = above ? upper_ : lower_;
    const int length = bayLaneLength(options_.tools_per_bay);
    const std::string prefix = "B" + std::to_string(bay + 1);

    // Stocker: a siding beside the interbay lane, on its inner side, just upstream of the exit.
    {
      const int from_x = above ? in_x - 2 : in_x + 2;
      const int to_x = above ? in_x - 1 : in_x + 1;
      const std::vector<StationIndex> pair{interbay[from_x], interbay[to_x]};
      siding(pair, 0, 0.0, -sign * 1.0, StationKind::MaterialStation, prefix + "S");
      stocker_columns_.push_back(from_x);
      stocker_columns_.push_back(to_x);
    }
    // The bay loop: in lane away from the interbay, one station across, out lane back.
    std::vector<StationIndex> in_lane, out_lane;
    for (int d = 0; d < length; ++d) {
      in_lane.push_back(station(StationKind::Junction, in_x, sign * (kLaneY + 1.0 + d)));
    }
    const double far_y = sign * (kLaneY + length);
    const StationIndex across = station(StationKind::Junction, x0 + 1, far_y);
    for (int d = length - 1; d >= 0; --d) {
      out_lane.push_back(station(StationKind::Junction, out_x, sign * (kLaneY + 1.0 + d)));
    }
    oneWay(interbay[in_x], in_lane.front());
    for (std::size_t i = 0; i + 1 < in_lane.size(); ++i) oneWay(in_lane[i], in_lane[i + 1]);
    oneWay(in_lane.back(), across);
    oneWay(across, out_lane.front());
    for (std::size_t i = 0; i + 1 < out_lane.size(); ++i) oneWay(out_lane[i], out_lane[i + 1]);
    oneWay(out_lane.back(), interbay[out_x]);
    // Tool ports on the outer sides, 1 m off the lane, at every second lane station.
    const double in_side = in_x < out_x ? -1.0 : 1.0;
    int port = 0;
    for (int p = 0; p < inLanePorts(options_.tools_per_bay); ++p) {
      siding(in_lane, static_cast<std::size_t>(1 + 2 * p), in_side, 0.0, StationKind::Workstation,
             prefix + "T" + std::to_string(++port));
    }
    for (int p = 0; p < outLanePorts(options_.tools_per_bay); ++p) {
      siding(out_lane, static_cast<std::size_t>(1 + 2 * p), -in_side, 0.0,
             StationKind::Workstation, prefix + "T" + std::to_string(++port));
    }
    // About half the bays: a cross-link between the lanes at a seeded depth, either way.
    std::uniform_int_distribution<int> coin(0, 1);
    std::uniform_int_distribution<int> depth(1, length - 2);
    if (coin(rng_) == 1) {
      const int d = depth(rng_);
      const StationIndex in_station = in_lane[static_cast<std::size_t>(d)];
      const StationIndex out_station = out_lane[static_cast<std::size_t>(length - 1 - d)];
      if (coin(rng_) == 1) {
        oneWay(in_station, out_station);
      } else {
        oneWay(out_station, in_station);
      }
    }
  }

  /// Cross-links between the interbay lanes at seeded columns clear of the stockers.
  void buildInterbayShortcuts() {
    const int end = laneEnd(options_.bays);
    std::vector<int> columns;
    for (int x = 1; x < end; ++x) {
      if (std::find(stocker_columns_.begin(), stocker_columns_.end(), x) == stocker_columns_.end()) {
        columns.push_back(x);
      }
    }
    // A seeded partial Fisher-Yates draw (std::shuffle's algorithm is not portable).
    const std::size_t count =
        std::min(columns.size(), static_cast<std::size_t>(std::max(2, options_.bays / 4)));
    for (std::size_t i = 0; i < count; ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, columns.size() - 1);
      std::swap(columns[i], columns[pick(rng_)]);
    }
    std::sort(columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(count));
    std::uniform_int_distribution<int> coin(0, 1);
    for (std::size_t i = 0; i < count; ++i) {
      const auto x = static_cast<std::size_t>(columns[i]);
      if (coin(rng_) == 1) {
        oneWay(upper_[x], lower_[x]);
      } else {
        oneWay(lower_[x], upper_[x]);
      }
    }
  }

  void placeFleet() {
    std::vector<StationIndex> ports;
    for (std::size_t i = 0; i < config_.track.stationCount(); ++i) {
      if (config_.track.station(static_cast<StationIndex>(i)).kind == StationKind::Workstation) {
        ports.push_back(static_cast<StationIndex>(i));
      }
    }
    const auto robots = static_cast<std::size_t>(options_.robots);
    for (std::size_t i = 0; i < robots; ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, ports.size() - 1);
      std::swap(ports[i], ports[pick(rng_)]);
      RobotSpec robot;
      robot.id = static_cast<common::RobotId>(i + 1);
      robot.home = config_.track.station(ports[i]).id;
      robot.priority = static_cast<int>(i % 3) + 1;
      config_.fleet.push_back(robot);
    }
  }

  const OhtLayoutOptions& options_;
  // mt19937_64 and uniform_int_distribution: the engine is portable; the
  // distribution is libstdc++'s (deterministic for a given build).
  std::mt19937_64 rng_;
  WorkshopConfig config_;
  std::vector<StationIndex> upper_, lower_;
  std::vector<int> stocker_columns_;
};

}  // namespace

std::vector<std::string> ohtLayoutProblems(const OhtLayoutOptions& options) {
  std::vector<std::string> problems;
  if (options.bays < 1 || options.bays > kMaxBays) {
    problems.push_back("--bays must be between 1 and " + std::to_string(kMaxBays) + ", got " +
                       std::to_string(options.bays));
  }
  if (options.tools_per_bay < 1 || options.tools_per_bay > kMaxToolsPerBay) {
    problems.push_back("--tools-per-bay must be between 1 and " +
                       std::to_string(kMaxToolsPerBay) + ", got " +
                       std::to_string(options.tools_per_bay));
  }
  if (!problems.empty()) return problems;
  const std::size_t stations = ohtStationCount(options);
  if (stations > kMaxStations) {
    problems.push_back("--bays " + std::to_string(options.bays) + " --tools-per-bay " +
                       std::to_string(options.tools_per_bay) + " make " +
                       std::to_string(stations) + " stations, more than " +
                       std::to_string(kMaxStations));
  }
  const auto ports = static_cast<long long>(options.bays) * options.tools_per_bay;
  if (options.robots < 0 || options.robots > ports) {
    problems.push_back("--robots must be between 0 and the " + std::to_string(ports) +
                       " tool ports, got " + std::to_string(options.robots));
  }
  return problems;
}

std::size_t ohtStationCount(const OhtLayoutOptions& options) {
  const auto bays = static_cast<std::size_t>(std::max(options.bays, 0));
  const auto tools = static_cast<std::size_t>(std::max(options.tools_per_bay, 0));
  const auto interbay = 2 * static_cast<std::size_t>(laneEnd(options.bays) + 1);
  const auto per_bay =
      2 * static_cast<std::size_t>(bayLaneLength(options.tools_per_bay)) + 1 + tools + 1;
  return interbay + bays * per_bay;
}

WorkshopConfig generateOhtLayout(const OhtLayoutOptions& options) {
  const std::vector<std::string> problems = ohtLayoutProblems(options);
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  return Builder(options).build();
}

}  // namespace rail_planner::track
