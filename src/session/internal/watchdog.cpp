// The per-call deadline: a thread that raises the coordinator's interrupt flag.
#include "session/internal/watchdog.hpp"

namespace rail_planner::session::internal {

Watchdog::Watchdog(std::atomic<bool>& flag) : flag_(flag), thread_([this] { run(); }) {}

Watchdog::~Watchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Watchdog::arm(Clock::time_point deadline) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    armed_ = true;
    fired_ = false;
    deadline_ = deadline;
  }
  wake_.notify_all();
}

bool Watchdog::disarm() {
  std::lock_guard<std::mutex> lock(mutex_);
  armed_ = false;
  const bool fired = fired_;
  fired_ = false;
  return fired;
}

void Watchdog::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (!armed_) {
      wake_.wait(lock, [this] { return stop_ || armed_; });
      continue;
    }
    const Clock::time_point deadline = deadline_;
    if (wake_.wait_until(lock, deadline, [&] { return stop_ || !armed_ || deadline_ != deadline; })) {
      continue;  // stopped, disarmed or re-armed
    }
    flag_.store(true, std::memory_order_relaxed);
    fired_ = true;
    armed_ = false;
  }
}

}  // namespace rail_planner::session::internal
