#pragma once

#include <memory>
#include <optional>

#include <Eigen/Core>

#include "rail_planner/common/geometry.hpp"
#include "rail_planner/common/types.hpp"
#include "rail_planner/localization/planned_route.hpp"
#include "rail_planner/localization/track_snapper.hpp"
#include "rail_planner/track/track_map.hpp"

namespace rail_planner::localization {

/// Options of RailLocalizer.
struct RailLocalizerOptions {
  /// White-acceleration process noise q (m²/s³) of the constant-velocity model.
  double acceleration_noise = 0.5;
  /// Mahalanobis² gate on the along-track innovation (9 = 3σ in 1-D).
  double gate_mahalanobis2 = 9.0;
  /// A fix farther from the rail than this many standard deviations (its
  /// covariance across the rail, plus rail_tolerance_m) is off the track.
  double lateral_gate_sigmas = 4.0;
  /// Uncertainty of the rail geometry and of the tag's mounting (m).
  double rail_tolerance_m = 0.05;
  /// Snapping prefers the planned segments by this margin (m).
  double snap_preference_m = 0.5;
  /// Planned segments within this arc length of the prediction are preferred.
  double preferred_window_m = 5.0;
  /// After this many consecutive rejections the filter restarts at the fix
  /// (the robot really is elsewhere, e.g. it was moved by hand).
  int reinitialise_after = 5;
  /// Standard deviation of the initial speed around the planned speed (m/s).
  double initial_speed_std_mps = 1.0;
};

/// What update() did with a fix.
enum class FixOutcome {
  Initialised,      ///< first fix: the filter starts there
  Accepted,         ///< passed the gates and updated the filter
  RejectedOutlier,  ///< along-track Mahalanobis distance above the gate
  RejectedOffTrack, ///< too far from the rail, or nearest to a rail off the route
  Reinitialised     ///< too many rejections in a row: restarted at this fix
};

/// "initialised", "accepted", "rejected_outlier", "rejected_off_track", "reinitialised".
const char* toString(FixOutcome outcome);

/// The filtered state along the route.
struct RailEstimate {
  common::Time time = 0.0;
  double arc_length_m = 0.0;   ///< along the planned route
  double speed_mps = 0.0;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of (arc length, speed)
  common::SegmentIndex segment = common::kNoSegment;
  double segment_fraction = 0.0;  ///< a→b of the TrackMap segment
  common::Point2 position_m{0.0, 0.0};
  /// Arc length ahead of the plan (negative: behind).
  double ahead_m = 0.0;
  /// Schedule delay, PlannedRoute::delay() (positive: late).
  common::Duration delay_s = 0.0;
};

/// The result of one update().
struct FixUpdate {
  FixOutcome outcome = FixOutcome::RejectedOffTrack;
  double mahalanobis2 = 0.0;  ///< along-track innovation² / its variance (0 when not computed)
  double lateral_m = 0.0;     ///< distance of the fix from the rail
  std::optional<TrackSnap> snap;
  RailEstimate estimate;      ///< after the update (the prediction when rejected)
};

/**
 * Localises one rail robot from UWB fixes: each fix is snapped onto the track
 * (nearest segment, preferring the segments planned around the predicted
 * position), mapped to arc length along the planned route, and filtered by a
 * constant-velocity Kalman filter on arc length with Mahalanobis gating. It
 * reports how far the robot is ahead of or behind its itinerary.
 *
 * Fixes must come in non-decreasing time. The map must outlive the localizer.
 */
class RailLocalizer {
 public:
  /// @throw std::invalid_argument on non-positive noise, gates or counts
  RailLocalizer(const track::TrackMap& map, PlannedRoute route, RailLocalizerOptions options = {});

  /// As above, with a snapper shared with other localizers on the same map
  /// (one per fleet rather than one per robot: a snapper indexes the whole track).
  /// @param snapper a snapper of the route's map (not null; kept alive by the localizer)
  /// @throw std::invalid_argument as above, or on a null snapper
  RailLocalizer(std::shared_ptr<const TrackSnapper> snapper, PlannedRoute route, RailLocalizerOptions options = {});

  /// Feeds one fix (x-y, e.g. the first two coordinates of a uwb::SolverResult).
  /// @param t its time (≥ the previous fix's)
  /// @param fix_m its position
  /// @param fix_covariance its 2×2 covariance (SPD)
  /// @return what happened and the estimate after it
  /// @throw std::invalid_argument on a time earlier than the last fix, a
  ///        non-finite fix or a covariance that is not SPD
  FixUpdate update(common::Time t, const common::Point2& fix_m, const Eigen::Matrix2d& fix_covariance);

  /// The estimate predicted to time t (no fix); nullopt before the first fix.
  std::optional<RailEstimate> estimate(common::Time t) const;

  bool initialised() const { return initialised_; }
  int acceptedCount() const { return accepted_; }
  int rejectedCount() const { return rejected_; }
  const PlannedRoute& route() const { return route_; }

 private:
  RailEstimate makeEstimate(common::Time t, const Eigen::Vector2d& state, const Eigen::Matrix2d& covariance) const;
  void predict(common::Time t, Eigen::Vector2d& state, Eigen::Matrix2d& covariance) const;
  void start(common::Time t, double s_m, double variance);

  const track::TrackMap* map_;
  PlannedRoute route_;
  RailLocalizerOptions options_;
  std::shared_ptr<const TrackSnapper> snapper_;
  bool initialised_ = false;
  common::Time time_ = 0.0;
  Eigen::Vector2d state_ = Eigen::Vector2d::Zero();  ///< (arc length, speed)
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Identity();
  int consecutive_rejections_ = 0;
  int accepted_ = 0;
  int rejected_ = 0;
};

}  // namespace rail_planner::localization
