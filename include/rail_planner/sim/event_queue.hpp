#pragma once

#include <cstddef>
#include <cstdint>
#include <queue>
#include <vector>

#include "rail_planner/common/types.hpp"

namespace rail_planner::sim {

/// What happens at a simulated instant.
enum class EventKind {
  Sample,        ///< every robot moves on, reports its position, the safety check runs
  Notification,  ///< notifications are released (a tasks file's, or the Poisson stream's)
  Roll,          ///< the session's planning window rolls on
  Fault,         ///< a robot breaks down
  Repair,        ///< a robot's fault is cleared
  Delay          ///< a robot is held at a station longer than planned
};

/// "sample", "notification", "roll", "fault", "repair", "delay".
const char* toString(EventKind kind);

/// One scheduled event.
struct SimEvent {
  common::Time time = 0.0;
  EventKind kind = EventKind::Sample;
  common::RobotId robot = 0;   ///< Fault, Repair, Delay
  std::size_t index = 0;       ///< Notification: the first of its batch; Delay: the draw's number
  std::uint64_t sequence = 0;  ///< set by the queue: ties in time go in the order of scheduling
};

/**
 * The discrete-event clock: events in time order, ties in the order they were
 * scheduled (so a run is deterministic).
 */
class EventQueue {
 public:
  /**
   * @param event the event (its sequence is set here)
   * @throw std::invalid_argument on a time that is not finite or before the last popped event
   */
  void schedule(SimEvent event);
  /// @return true when no event is left
  bool empty() const { return queue_.empty(); }
  /// @return the next event's time (+inf when empty)
  common::Time nextTime() const;
  /// Removes and returns the next event. @throw std::logic_error when empty
  SimEvent pop();
  std::size_t size() const { return queue_.size(); }

 private:
  struct Later {
    bool operator()(const SimEvent& a, const SimEvent& b) const {
      return a.time != b.time ? a.time > b.time : a.sequence > b.sequence;
    }
  };
  std::priority_queue<SimEvent, std::vector<SimEvent>, Later> queue_;
  std::uint64_t next_sequence_ = 0;
  common::Time last_ = -common::kInfiniteTime;
};

}  // namespace rail_planner::sim
