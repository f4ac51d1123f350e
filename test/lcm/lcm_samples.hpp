#pragma once

// One message of each LCM type with every field set (negative numbers,
// non-round doubles, nested arrays, the OPEN_ENDED sentinel), their wire
// bytes, and a canonical text dump that LcmInterop.java prints identically
// (integers in decimal, doubles as the hex of their bits), so that two
// implementations can be compared value for value.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "rail_planner_lcm/reservation_t.hpp"
#include "rail_planner_lcm/robot_state_t.hpp"
#include "rail_planner_lcm/tdoa_cycle_t.hpp"

namespace rail_planner_lcm::test {

inline robot_state_t sampleRobotState() {
  robot_state_t msg;
  msg.utime = 1700000042250001;
  msg.robot_id = -7;
  msg.status = robot_state_t::LATE;
  msg.location = robot_state_t::ON_SEGMENT;
  msg.station = 0;
  msg.segment_from = 387;
  msg.segment_to = 339;
  msg.offset_m = 2.718281828459045;
  msg.speed_mps = 0.1;
  msg.delay_s = 6.25;
  return msg;
}

inline reservation_t sampleReservation() {
  reservation_t msg;
  msg.utime = 1700000041000000;
  msg.robot_id = 3;
  msg.priority = 2;
  msg.plan_id = 1234567890123;
  msg.status = reservation_t::PLANNED;
  msg.strategy = reservation_t::REPLANNING;
  const auto visit = [](std::int64_t station, std::int64_t t_in, std::int64_t t_out, std::vector<std::int64_t> after) {
    station_visit_t v;
    v.station = station;
    v.t_in_utime = t_in;
    v.t_out_utime = t_out;
    v.num_after = static_cast<std::int32_t>(after.size());
    v.after_robots = std::move(after);
    return v;
  };
  msg.visits = {visit(339, 1700000000250000, 1700000001750000, {}),
                visit(387, 1700000003750000, 1700000006750000, {5, -2}),
                visit(435, 1700000008750000, station_visit_t::OPEN_ENDED, {})};
  msg.num_visits = static_cast<std::int32_t>(msg.visits.size());
  msg.distance_m = 10.000000000000002;
  msg.arrival_utime = 1700000010250000;
  msg.valid_until_utime = reservation_t::NONE;
  return msg;
}

inline tdoa_cycle_t sampleTdoaCycle() {
  tdoa_cycle_t msg;
  msg.utime = 1700000042260000;
  msg.robot_id = 3;
  msg.anchor_a = {0, 1, 2};
  msg.anchor_b = {1, 2, 3};
  msg.range_diff_m = {-1.309002, 0.07976, 1e-300};
  msg.num_pairs = 3;
  msg.covariance_m2 = {0.01, 0.005, 0.0, 0.005, 0.01, -0.0025, 0.0, -0.0025, 0.01};
  msg.num_covariance = 9;
  return msg;
}

/// The wire bytes of a message (fingerprint included), as LCM publishes them.
template <typename Message>
std::vector<std::uint8_t> encoded(const Message& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  const int written = msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  if (written != static_cast<int>(bytes.size())) bytes.clear();
  return bytes;
}

/// "0x<hex of the bits>", as Java's Long.toHexString(Double.doubleToRawLongBits(x)).
inline std::string bits(double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  std::ostringstream text;
  text << "0x" << std::hex << u;
  return text.str();
}

inline std::string hashOf(std::int64_t hash) {
  std::ostringstream text;
  text << "0x" << std::hex << static_cast<std::uint64_t>(hash);
  return text.str();
}

inline std::string dump(const robot_state_t& m) {
  std::ostringstream t;
  t << "robot_state_t " << hashOf(robot_state_t::getHash()) << "\n"
    << "utime=" << m.utime << " robot_id=" << m.robot_id << " status=" << int{m.status}
    << " location=" << int{m.location} << " station=" << m.station << " segment_from=" << m.segment_from
    << " segment_to=" << m.segment_to << " offset_m=" << bits(m.offset_m) << " speed_mps=" << bits(m.speed_mps)
    << " delay_s=" << bits(m.delay_s) << "\n";
  return t.str();
}

inline std::string dump(const reservation_t& m) {
  std::ostringstream t;
  t << "reservation_t " << hashOf(reservation_t::getHash()) << "\n"
    << "utime=" << m.utime << " robot_id=" << m.robot_id << " priority=" << m.priority << " plan_id=" << m.plan_id
    << " status=" << int{m.status} << " strategy=" << int{m.strategy} << " num_visits=" << m.num_visits << "\n";
  for (const auto& v : m.visits) {
    t << " visit station=" << v.station << " t_in_utime=" << v.t_in_utime << " t_out_utime=" << v.t_out_utime
      << " after=";
    for (const auto robot : v.after_robots) t << robot << ",";
    t << "\n";
  }
  t << "distance_m=" << bits(m.distance_m) << " arrival_utime=" << m.arrival_utime
    << " valid_until_utime=" << m.valid_until_utime << "\n";
  return t.str();
}

inline std::string dump(const tdoa_cycle_t& m) {
  std::ostringstream t;
  t << "tdoa_cycle_t " << hashOf(tdoa_cycle_t::getHash()) << "\n"
    << "utime=" << m.utime << " robot_id=" << m.robot_id << " num_pairs=" << m.num_pairs << "\n";
  for (std::size_t k = 0; k < m.anchor_a.size(); ++k) {
    t << " pair " << m.anchor_a[k] << "," << m.anchor_b[k] << " " << bits(m.range_diff_m[k]) << "\n";
  }
  t << "num_covariance=" << m.num_covariance << "\n";
  for (const double q : m.covariance_m2) t << " " << bits(q);
  t << "\n";
  return t.str();
}

}  // namespace rail_planner_lcm::test
