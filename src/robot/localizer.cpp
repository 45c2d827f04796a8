#include "stand_in_line/robot/localizer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace stand_in_line::robot {

OdometryGate::OdometryGate(OdometryGateOptions options) : options_(options) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(options_.max_speed_m_s) || !positive(options_.max_turn_rad_s) ||
      !(std::isfinite(options_.slack_m) && options_.slack_m >= 0.0) ||
      !(std::isfinite(options_.slack_rad) && options_.slack_rad >= 0.0) ||
      options_.reanchor_after < 1) {
    throw std::invalid_argument(
        "odometry gate: speeds must be finite and > 0, slacks >= 0, reanchor_after >= 1");
  }
}

bool OdometryGate::Reachable(const Pose2& from, double from_time, const Pose2& to, double to_time,
                             std::string* why) const {
  // A reading stamped before the last one (a clock reset) is judged as simultaneous.
  const double dt = std::max(0.0, to_time - from_time);
  const double distance = std::hypot(to.x - from.x, to.y - from.y);
  const double turn = std::abs(WrapAngle(to.yaw - from.yaw));
  const double max_distance = options_.slack_m + options_.max_speed_m_s * dt;
  const double max_turn = options_.slack_rad + options_.max_turn_rad_s * dt;
  if (distance <= max_distance && turn <= max_turn) return true;
  std::ostringstream s;
  s << "a jump of " << distance << " m and " << turn << " rad in " << dt
    << " s (the base can do at most " << max_distance << " m and " << max_turn << " rad)";
  *why = s.str();
  return false;
}

OdometryGate::Verdict OdometryGate::Check(const Pose2& odometry, double time, std::string* why) {
  if (!std::isfinite(odometry.x) || !std::isfinite(odometry.y) || !std::isfinite(odometry.yaw) ||
      !std::isfinite(time)) {
    std::ostringstream s;
    s << "(" << odometry.x << ", " << odometry.y << ", " << odometry.yaw << ") at " << time
      << " s is not finite";
    *why = s.str();
    return Verdict::kRefuse;
  }
  if (!started_ || Reachable(last_, last_time_, odometry, time, why)) {
    started_ = true;
    last_ = odometry;
    last_time_ = time;
    refused_in_row_ = 0;
    return Verdict::kAccept;
  }
  // Refused; readings that keep agreeing with each other are a restarted source.
  std::string ignored;
  if (refused_in_row_ > 0 && Reachable(refused_, refused_time_, odometry, time, &ignored)) {
    ++refused_in_row_;
  } else {
    refused_in_row_ = 1;
  }
  refused_ = odometry;
  refused_time_ = time;
  if (refused_in_row_ >= options_.reanchor_after) {
    last_ = odometry;
    last_time_ = time;
    refused_in_row_ = 0;
    return Verdict::kReanchor;
  }
  return Verdict::kRefuse;
}

Localizer::Localizer(const navigation::OccupancyMap& map, navigation::ParticleFilterOptions options,
                     bool use_filter, Eigen::Vector3d spread)
    : spread_(std::move(spread)) {
  if (use_filter) filter_.emplace(map, options);
}

void Localizer::Initialize(const Pose2& pose, const Eigen::Vector3d& sigma) {
  if (filter_) filter_->Initialize(pose, sigma);
  uniform_on_release_ = false;
  if (held_) {
    anchor_ = pose;
    anchor_odometry_ = odometry_;
  }
}

void Localizer::InitializeUniform() {
  if (!filter_) return;
  if (held_) {
    uniform_on_release_ = true;
    return;
  }
  filter_->InitializeUniform();
}

void Localizer::Update(const Pose2& odometry, const RangeReadings* readings, bool hold) {
  if (!started_) {
    odometry_ = odometry;
    started_ = true;
  }
  if (hold && !held_) {
    anchor_ = EstimateAt(odometry);
    anchor_odometry_ = odometry;
    held_ = true;
  } else if (!hold && held_) {
    const Pose2 here = EstimateAt(odometry);
    held_ = false;
    if (filter_ && uniform_on_release_) {
      filter_->InitializeUniform();
    } else if (filter_) {
      filter_->Initialize(here, spread_);
    }
    uniform_on_release_ = false;
  }
  if (filter_ && !held_) {
    filter_->Predict(odometry_, odometry);
    if (readings) filter_->Update(*readings);
  }
  odometry_ = odometry;
}

void Localizer::Reanchor(const Pose2& odometry) {
  if (!started_) {
    odometry_ = odometry;
    started_ = true;
    return;
  }
  if (held_) {
    anchor_ = EstimateAt(odometry_);
    anchor_odometry_ = odometry;
  }
  odometry_ = odometry;
}

Pose2 Localizer::Estimate() const { return EstimateAt(odometry_); }

Pose2 Localizer::EstimateAt(const Pose2& odometry) const {
  if (held_) return DeadReckon(anchor_, anchor_odometry_, odometry);
  if (filter_) return filter_->Estimate().pose;
  return odometry;
}

Eigen::Matrix3d Localizer::Covariance() const {
  return filter_ ? filter_->Estimate().covariance : Eigen::Matrix3d::Zero();
}

}  // namespace stand_in_line::robot
