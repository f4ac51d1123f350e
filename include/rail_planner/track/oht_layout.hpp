#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rail_planner/track/workshop_config.hpp"

namespace rail_planner::track {

/// What generateOhtLayout() builds (see its comment for the layout).
struct OhtLayoutOptions {
  int bays = 8;                ///< intrabay loops, >= 1 (half above the interbay loop, half below)
  int tools_per_bay = 20;      ///< tool ports per bay, >= 1
  std::uint64_t seed = 1;      ///< picks the shortcuts and the fleet's homes
  int robots = 0;              ///< robots parked on distinct tool ports, >= 0
};

/// The problems of `options` (one message each, naming the option); empty when it is usable.
std::vector<std::string> ohtLayoutProblems(const OhtLayoutOptions& options);

/// The number of stations generateOhtLayout(options) makes (it does not depend on the seed).
std::size_t ohtStationCount(const OhtLayoutOptions& options);

/**
 * An overhead-hoist-transport (OHT) style fab, every segment one-way, 1 m
 * between neighbouring stations:
 *
 *  * an interbay loop: two parallel lanes 4 m apart (the upper driven east,
 *    the lower west) joined at both ends;
 *  * one intrabay loop per bay, hanging off the upper lane (bays 1, 3, 5, ...)
 *    or the lower lane (bays 2, 4, ...): it leaves the interbay lane, runs up
 *    the bay on one lane, crosses at the far end and comes back on a lane 2 m
 *    away, rejoining the interbay lane 2 m downstream of where it left;
 *  * tool ports (workstations) on one-way sidings beside the bay lanes: a
 *    port is entered from the lane station before it and left to the lane
 *    station after it (two one-way segments), so a vehicle standing at a port
 *    leaves the lane free and no segment needs to be two-way; ports sit at
 *    every second lane station on the outer sides of the bay;
 *  * one stocker (material station) per bay, on a siding of the same kind
 *    beside the interbay lane just upstream of the bay's exit;
 *  * shortcuts: max(2, bays / 4) cross-links between the two interbay lanes
 *    (each way at random) and, in about half the bays, a cross-link between
 *    the bay's two lanes (each way at random), at seeded places.
 *
 * Every station lies on a directed cycle through the interbay loop, so every
 * station reaches every other. Kinematics: the fab benchmarks' (v_s 1 m/s,
 * v_g 0.5 m/s, L_n 0.5 m, L_a 0.4 m, 4 robots per segment, 30 deg turns).
 * The fleet: `robots` robots on distinct tool ports drawn with the seed, ids
 * 1.., priorities 1, 2, 3, 1, ...
 *
 * Deterministic: the same options give the same map, station for station.
 *
 * @throw std::invalid_argument when ohtLayoutProblems(options) is not empty
 *        (the message is its first problem)
 */
WorkshopConfig generateOhtLayout(const OhtLayoutOptions& options);

}  // namespace rail_planner::track
