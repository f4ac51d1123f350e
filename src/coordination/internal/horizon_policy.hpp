#pragma once

// The rolling horizon of the coordinator (CoordinatorOptions::horizon_s), in
// one place: whole plans (horizon_s = +inf) or windowed resolution, as in
// WHCA* / RHCR. Windowed, the reservation table holds and the conflict
// checks see each plan only as far as it comes by the window's end; the
// rest is resolved when the window reaches it. Everything that reserves or
// checks a plan goes through apply() / cut(), so the two modes differ here
// and nowhere else.
#include <algorithm>
#include <cmath>
#include <vector>

#include "rail_planner/common/types.hpp"
#include "rail_planner/timing/itinerary.hpp"

namespace rail_planner::coordination::internal {

class HorizonPolicy {
 public:
  /// @param horizon_s the window's length, > 0; +inf: whole plans
  explicit HorizonPolicy(common::Duration horizon_s) : horizon_s_(horizon_s) {}

  /// Whether conflicts are resolved in a window (else: whole plans).
  bool windowed() const { return std::isfinite(horizon_s_); }
  /// Up to when the plans are conflict-free: +inf for whole plans.
  common::Time end() const { return end_; }

  /// A new fleet from `t` on (coordinate(): the earliest release, +inf for
  /// none; adopt(): its time): the window is [t, t + horizon_s].
  void restartAt(common::Time t) { end_ = windowed() ? t + horizon_s_ : common::kInfiniteTime; }

  /// Moves the window on to t + horizon_s, never back.
  /// @return whether it moved (always false for whole plans)
  bool rollTo(common::Time t) {
    if (!windowed()) return false;
    const common::Time end = t + horizon_s_;
    if (end <= end_) return false;
    end_ = end;
    return true;
  }

  /// Whether a held robot's open-ended stand is cut at end() by cut(): then
  /// "held for good" must be looked up on the robot, not in the table.
  bool cutsHeldStands() const { return windowed(); }

  /// The part of a plan that the table holds and conflicts are looked for
  /// in: the visits it comes into by end(). A held robot (is_held(robot))
  /// stands only until it is tried again (the next roll at the latest), not
  /// for good: others may plan past it beyond the window, and if it is still
  /// there when the window reaches them they yield then. Standing for good
  /// would cut its lane for everyone behind it at once. Whole plans: the
  /// plan as it is.
  template <class IsHeld>
  timing::Itinerary cut(const timing::Itinerary& itinerary, const IsHeld& is_held) const {
    timing::Itinerary part = itinerary;
    if (!windowed()) return part;
    std::size_t keep = 0;
    while (keep < part.visits.size() && part.visits[keep].t_in <= end_) ++keep;
    part.visits.resize(keep);
    if (!part.visits.empty() && part.visits.back().t_out == common::kInfiniteTime &&
        is_held(itinerary.robot)) {
      part.visits.back().t_out = std::max(part.visits.back().t_in, end_);
    }
    return part;
  }

  /// cut() of each plan, in place (whole plans: nothing to do, no copies).
  template <class IsHeld>
  void cutAll(std::vector<timing::Itinerary>& itineraries, const IsHeld& is_held) const {
    if (!windowed()) return;
    for (auto& itinerary : itineraries) itinerary = cut(itinerary, is_held);
  }

  /// f(the plan) for whole plans, f(cut(plan)) windowed: reserving or
  /// checking a plan without copying it when nothing is cut.
  template <class IsHeld, class F>
  decltype(auto) apply(const timing::Itinerary& itinerary, const IsHeld& is_held, F&& f) const {
    if (!windowed()) return f(itinerary);
    return f(cut(itinerary, is_held));
  }

 private:
  common::Duration horizon_s_;
  common::Time end_ = common::kInfiniteTime;
};

}  // namespace rail_planner::coordination::internal
