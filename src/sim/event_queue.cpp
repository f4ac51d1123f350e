#include "rail_planner/sim/event_queue.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rail_planner::sim {

const char* toString(EventKind kind) {
  switch (kind) {
    case EventKind::Sample: return "sample";
    case EventKind::Notification: return "notification";
    case EventKind::Roll: return "roll";
    case EventKind::Fault: return "fault";
    case EventKind::Repair: return "repair";
    case EventKind::Delay: return "delay";
  }
  return "?";
}

void EventQueue::schedule(SimEvent event) {
  if (!std::isfinite(event.time) || event.time < last_) {
    throw std::invalid_argument("[EventQueue::schedule] time " + std::to_string(event.time) +
                                " is not finite or before the current event at " + std::to_string(last_));
  }
  event.sequence = next_sequence_++;
  queue_.push(event);
}

common::Time EventQueue::nextTime() const {
  return queue_.empty() ? common::kInfiniteTime : queue_.top().time;
}

SimEvent EventQueue::pop() {
  if (queue_.empty()) throw std::logic_error("[EventQueue::pop] the queue is empty");
  SimEvent event = queue_.top();
  queue_.pop();
  last_ = event.time;
  return event;
}

}  // namespace rail_planner::sim
