#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace rail_planner::session::internal {

/**
 * Raises a flag at a deadline: the wall-clock budget of one session call. One
 * thread waits for the armed deadline; disarm() before it says whether it fired.
 */
class Watchdog {
 public:
  using Clock = std::chrono::steady_clock;

  /// @param flag raised at the deadline (must outlive the watchdog)
  explicit Watchdog(std::atomic<bool>& flag);
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  /// Raises the flag at `deadline` unless disarm() comes first.
  void arm(Clock::time_point deadline);
  /// Stops waiting. @return whether the flag was raised since arm()
  bool disarm();

 private:
  void run();

  std::atomic<bool>& flag_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool armed_ = false;
  bool fired_ = false;
  bool stop_ = false;
  Clock::time_point deadline_{};
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace rail_planner::session::internal
