// Two processes of a udpm:// round trip (udpm_round_trip.sh runs them inside
// test/netns_run.sh):
//   lcm_udpm_peer echo URL SECONDS  republishes everything on our channels to ECHO/<channel>
//   lcm_udpm_peer ping URL SECONDS  publishes the samples on our channels until each comes
//                                   back on ECHO/<channel> byte for byte; exit 0, or 1 on time out
// Both refuse to run outside a network namespace with only the loopback
// interface: multicast must never reach the host's network.
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "lcm_channels.hpp"
#include "lcm_samples.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using Bytes = std::vector<std::uint8_t>;

constexpr const char* kEchoPrefix = "ECHO/";

/// True when this process's network namespace has no interface but lo.
bool onlyLoopback() {
  std::ifstream dev("/proc/self/net/dev");
  std::string line;
  int interfaces = 0;
  bool other = false;
  while (std::getline(dev, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;  // the two header lines
    const std::string name = line.substr(line.find_first_not_of(' '), colon - line.find_first_not_of(' '));
    ++interfaces;
    other = other || name != "lo";
  }
  return interfaces > 0 && !other;
}

/// Our three channels and the sample each carries.
std::map<std::string, Bytes> samples() {
  using namespace rail_planner_lcm;
  return {{kRobotStateChannel, test::encoded(test::sampleRobotState())},
          {kTdoaChannel, test::encoded(test::sampleTdoaCycle())},
          {reservationChannel(test::sampleReservation().robot_id), test::encoded(test::sampleReservation())}};
}

class Echo {
 public:
  explicit Echo(lcm::LCM& lcm) : lcm_(lcm) {}
  void onMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    lcm_.publish(kEchoPrefix + channel, buffer->data, buffer->data_size);
  }

 private:
  lcm::LCM& lcm_;
};

class Ping {
 public:
  explicit Ping(std::map<std::string, Bytes> expected) : expected_(std::move(expected)) {}
  void onEcho(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const std::string original = channel.substr(std::string(kEchoPrefix).size());
    const auto it = expected_.find(original);
    if (it == expected_.end()) return;
    const auto* data = static_cast<const std::uint8_t*>(buffer->data);
    if (Bytes(data, data + buffer->data_size) == it->second) {
      back_.insert(original);
    } else {
      std::cerr << "ping: " << channel << " came back changed\n";
      changed_ = true;
    }
  }
  bool done() const { return back_.size() == expected_.size(); }
  bool changed() const { return changed_; }

 private:
  std::map<std::string, Bytes> expected_;
  std::set<std::string> back_;
  bool changed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 || (std::string(argv[1]) != "echo" && std::string(argv[1]) != "ping")) {
    std::cerr << "usage: lcm_udpm_peer echo|ping URL SECONDS\n";
    return 2;
  }
  const std::string mode = argv[1];
  const std::string url = argv[2];
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::stod(argv[3]));
  if (url.rfind("udpm://", 0) == 0 && !onlyLoopback()) {
    std::cerr << mode << ": refusing " << url << " outside a loopback-only network namespace (test/netns_run.sh)\n";
    return 2;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << mode << ": LCM cannot start on " << url << "\n";
    return 1;
  }
  const auto channels = samples();
  if (mode == "echo") {
    Echo echo(lcm);
    for (const auto& entry : channels) lcm.subscribe(entry.first, &Echo::onMessage, &echo);
    while (Clock::now() < deadline) lcm.handleTimeout(100);
    return 0;
  }
  Ping ping(channels);
  lcm.subscribe(std::string(kEchoPrefix) + ".*", &Ping::onEcho, &ping);
  // Publish until everything came back: the echo may start after us.
  while (!ping.done() && !ping.changed() && Clock::now() < deadline) {
    for (const auto& [channel, bytes] : channels) lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
    const auto next = Clock::now() + std::chrono::milliseconds(200);
    while (!ping.done() && Clock::now() < next) lcm.handleTimeout(50);
  }
  if (!ping.done()) {
    std::cerr << "ping: " << (ping.changed() ? "a message came back changed" : "timed out") << "\n";
    return 1;
  }
  std::cout << "ping: all " << channels.size() << " messages came back unchanged over " << url << "\n";
  return 0;
}
