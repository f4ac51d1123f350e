#include "rail_planner/localization/rail_localizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace rail_planner::localization {

const char* toString(FixOutcome outcome) {
  switch (outcome) {
    case FixOutcome::Initialised: return "initialised";
    case FixOutcome::Accepted: return "accepted";
    case FixOutcome::RejectedOutlier: return "rejected_outlier";
    case FixOutcome::RejectedOffTrack: return "rejected_off_track";
    case FixOutcome::Reinitialised: return "reinitialised";
  }
  return "unknown";
}

RailLocalizer::RailLocalizer(const track::TrackMap& map, PlannedRoute route, RailLocalizerOptions options)
    : RailLocalizer(std::make_shared<const TrackSnapper>(map), std::move(route), options) {}

RailLocalizer::RailLocalizer(std::shared_ptr<const TrackSnapper> snapper, PlannedRoute route,
                             RailLocalizerOptions options)
    : map_(snapper ? &snapper->map() : nullptr),
      route_(std::move(route)),
      options_(options),
      snapper_(std::move(snapper)) {
  if (!snapper_) throw std::invalid_argument("[RailLocalizer::RailLocalizer] the snapper is null");
  if (!(options_.acceleration_noise > 0.0) || !(options_.gate_mahalanobis2 > 0.0) ||
      !(options_.lateral_gate_sigmas > 0.0) || !(options_.rail_tolerance_m >= 0.0) ||
      !(options_.snap_preference_m >= 0.0) || !(options_.preferred_window_m >= 0.0) ||
      options_.reinitialise_after < 1 || !(options_.initial_speed_std_mps > 0.0)) {
    throw std::invalid_argument("[RailLocalizer::RailLocalizer] noise, gates and counts must be positive");
  }
  if (route_.legs().empty()) {
    throw std::invalid_argument("[RailLocalizer::RailLocalizer] the planned route has no driven segment");
  }
}

void RailLocalizer::predict(common::Time t, Eigen::Vector2d& state, Eigen::Matrix2d& covariance) const {
  const double dt = t - time_;
  if (dt <= 0.0) return;
  Eigen::Matrix2d transition;
  transition << 1.0, dt, 0.0, 1.0;
  Eigen::Matrix2d noise;
  noise << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
  state = transition * state;
  covariance = transition * covariance * transition.transpose() + options_.acceleration_noise * noise;
}

void RailLocalizer::start(common::Time t, double s_m, double variance) {
  initialised_ = true;
  time_ = t;
  state_ << s_m, route_.expectedSpeed(t);
  covariance_ << variance, 0.0, 0.0, options_.initial_speed_std_mps * options_.initial_speed_std_mps;
  consecutive_rejections_ = 0;
}

RailEstimate RailLocalizer::makeEstimate(common::Time t, const Eigen::Vector2d& state,
                                         const Eigen::Matrix2d& covariance) const {
  RailEstimate estimate;
  estimate.time = t;
  estimate.arc_length_m = std::clamp(state[0], 0.0, route_.length_m());
  estimate.speed_mps = state[1];
  estimate.covariance = covariance;
  const PlannedRoute::Leg& leg = route_.legAt(estimate.arc_length_m);
  const double along = std::clamp((estimate.arc_length_m - leg.s_begin_m) / (leg.s_end_m - leg.s_begin_m), 0.0, 1.0);
  estimate.segment = leg.segment;
  estimate.segment_fraction = leg.from == map_->segment(leg.segment).a ? along : 1.0 - along;
  estimate.position_m = route_.pointAt(estimate.arc_length_m);
  estimate.ahead_m = estimate.arc_length_m - route_.expectedArcLength(t);
  estimate.delay_s = route_.delay(t, estimate.arc_length_m);
  return estimate;
}

std::optional<RailEstimate> RailLocalizer::estimate(common::Time t) const {
  if (!initialised_) return std::nullopt;
  Eigen::Vector2d state = state_;
  Eigen::Matrix2d covariance = covariance_;
  predict(std::max(t, time_), state, covariance);
  return makeEstimate(std::max(t, time_), state, covariance);
}

FixUpdate RailLocalizer::update(common::Time t, const common::Point2& fix_m, const Eigen::Matrix2d& fix_covariance) {
  if (!std::isfinite(t) || (initialised_ && t < time_)) {
    throw std::invalid_argument("[RailLocalizer::update] fix time goes backwards or is not finite");
  }
  if (!fix_m.allFinite() || !fix_covariance.allFinite() ||
      (fix_covariance - fix_covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * fix_covariance.norm() ||
      Eigen::LLT<Eigen::Matrix2d>(fix_covariance).info() != Eigen::Success) {
    throw std::invalid_argument("[RailLocalizer::update] non-finite fix or covariance not SPD");
  }
  FixUpdate out;
  Eigen::Vector2d state = state_;
  Eigen::Matrix2d covariance = covariance_;
  if (initialised_) predict(t, state, covariance);
  const double s_predicted = initialised_ ? state[0] : route_.expectedArcLength(t);
  // Before the first fix any planned segment is plausible.
  const double window = initialised_ ? options_.preferred_window_m + 3.0 * std::sqrt(covariance(0, 0))
                                     : std::numeric_limits<double>::infinity();
  out.snap = snapper_->snap(fix_m, route_.segmentsNear(s_predicted, window), options_.snap_preference_m);

  const auto reject = [&](FixOutcome outcome) {
    ++rejected_;
    ++consecutive_rejections_;
    out.outcome = outcome;
    if (initialised_) {
      state_ = state;
      covariance_ = covariance;
      time_ = t;
      out.estimate = makeEstimate(t, state_, covariance_);
    }
    return out;
  };
  if (!out.snap) return reject(FixOutcome::RejectedOffTrack);
  out.lateral_m = out.snap->distance_m;
  const track::Segment& segment = map_->segment(out.snap->segment);
  const common::Point2 chord = map_->station(segment.b).position_m - map_->station(segment.a).position_m;
  const double chord_length = chord.norm();
  const Eigen::Vector2d along_unit = chord / chord_length;
  const Eigen::Vector2d across_unit(-along_unit.y(), along_unit.x());
  const double lateral_variance = across_unit.dot(fix_covariance * across_unit) +
                                  options_.rail_tolerance_m * options_.rail_tolerance_m;
  if (out.lateral_m * out.lateral_m >
      options_.lateral_gate_sigmas * options_.lateral_gate_sigmas * lateral_variance) {
    return reject(FixOutcome::RejectedOffTrack);
  }
  const std::optional<double> s_measured = route_.arcLengthOn(out.snap->segment, out.snap->fraction, s_predicted);
  if (!s_measured) return reject(FixOutcome::RejectedOffTrack);  // nearest rail is not on the route
  // Along-track variance, in the route's arc length (a segment's length may differ from its chord).
  const double scale = segment.length_m / chord_length;
  const double measurement_variance = scale * scale * along_unit.dot(fix_covariance * along_unit);

  if (!initialised_) {
    start(t, *s_measured, measurement_variance);
    ++accepted_;
    out.outcome = FixOutcome::Initialised;
    out.estimate = makeEstimate(t, state_, covariance_);
    return out;
  }
  const double innovation = *s_measured - state[0];
  const double innovation_variance = covariance(0, 0) + measurement_variance;
  out.mahalanobis2 = innovation * innovation / innovation_variance;
  if (out.mahalanobis2 > options_.gate_mahalanobis2) {
    if (consecutive_rejections_ + 1 >= options_.reinitialise_after) {
      // The filter, not the fixes, is wrong: restart at this one.
      start(t, *s_measured, measurement_variance);
      ++accepted_;
      out.outcome = FixOutcome::Reinitialised;
      out.estimate = makeEstimate(t, state_, covariance_);
      return out;
    }
    return reject(FixOutcome::RejectedOutlier);
  }
  const Eigen::Vector2d gain = covariance.col(0) / innovation_variance;
  state += gain * innovation;
  covariance -= gain * covariance.row(0);
  covariance = 0.5 * (covariance + covariance.transpose()).eval();
  state_ = state;
  covariance_ = covariance;
  time_ = t;
  consecutive_rejections_ = 0;
  ++accepted_;
  out.outcome = FixOutcome::Accepted;
  out.estimate = makeEstimate(t, state_, covariance_);
  return out;
}

}  // namespace rail_planner::localization
