#include "stand_in_line/sim/base_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace stand_in_line::sim {
namespace {

constexpr const char* kSection = "base_motion";
constexpr int kRaysPerRing = 72;        // 5 deg apart: 2.7 cm between rays at the rim
constexpr double kCheckSpacing = 0.01;  // [m] of rim travel between contact checks in a step

// A velocity ramping from `from` towards `to` at `accel`: its value at time t >= 0.
double Ramp(double from, double to, double accel, double t) {
  const double step = std::min(accel * t, std::abs(to - from));
  return to >= from ? from + step : from - step;
}

}  // namespace

BaseMotionOptions BaseMotionOptions::Load(OptionReader& reader) {
  BaseMotionOptions o;
  reader.Get("max_v", &o.max_v);
  reader.Get("max_w", &o.max_w);
  reader.Get("max_accel_v", &o.max_accel_v);
  reader.Get("max_accel_w", &o.max_accel_w);
  reader.Get("odom_noise_per_m", &o.odom_noise_per_m);
  reader.Get("odom_noise_per_rad", &o.odom_noise_per_rad);
  int seed = static_cast<int>(o.seed);
  reader.Get("seed", &seed);
  RequireNonNegative(seed, kSection, "seed");
  o.seed = static_cast<std::uint32_t>(seed);
  reader.Finish();
  o.Validate();
  return o;
}

void BaseMotionOptions::Validate() const {
  RequireInRange(max_v, 1e-6, 2.0, kSection, "max_v");
  RequireInRange(max_w, 1e-6, 2.0 * M_PI, kSection, "max_w");
  RequirePositive(max_accel_v, kSection, "max_accel_v");
  RequirePositive(max_accel_w, kSection, "max_accel_w");
  RequireInRange(odom_noise_per_m, 0.0, 1.0, kSection, "odom_noise_per_m");
  RequireInRange(odom_noise_per_rad, 0.0, 1.0, kSection, "odom_noise_per_rad");
}

Pose2 Arc(const Pose2& from, double d, double a) {
  Pose2 to = from;
  if (std::abs(a) < 1e-12) {
    to.x += d * std::cos(from.yaw);
    to.y += d * std::sin(from.yaw);
  } else {
    const double r = d / a;
    to.x += r * (std::sin(from.yaw + a) - std::sin(from.yaw));
    to.y -= r * (std::cos(from.yaw + a) - std::cos(from.yaw));
  }
  to.yaw = WrapAngle(from.yaw + a);
  return to;
}

Base::Base(const RobotModel& model, BaseMotionOptions options, Pose2 start)
    : model_(&model), options_(options), pose_(start), odometry_(start), rng_(options.seed) {
  options_.Validate();
  pose_.yaw = WrapAngle(pose_.yaw);
  odometry_ = pose_;
}

void Base::Command(double v, double w) {
  if (!std::isfinite(v) || !std::isfinite(w)) {
    throw std::invalid_argument("Base::Command: non-finite velocity");
  }
  command_.v = std::clamp(v, -options_.max_v, options_.max_v);
  command_.w = std::clamp(w, -options_.max_w, options_.max_w);
  bumped_ = false;
}

bool Base::Touches(const World& world, const Pose2& pose) const {
  const double reach = model_->BaseRadius() + kContactMargin;
  for (const double h : kRingHeights) {
    const Eigen::Vector3d from(pose.x, pose.y, h);
    for (int k = 0; k < kRaysPerRing; ++k) {
      const double angle = pose.yaw + 2.0 * M_PI * k / kRaysPerRing;
      const Eigen::Vector3d to =
          from + reach * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      if (world.RayCast(from, to)) return true;
    }
  }
  return false;
}

StepResult Base::Step(const World& world, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("Base::Step: dt must be positive and finite");
  }
  const Velocity v0 = velocity_;
  const double t_v = std::abs(command_.v - v0.v) / options_.max_accel_v;
  const double t_w = std::abs(command_.w - v0.w) / options_.max_accel_w;
  std::array<double, 4> times = {0.0, std::min(t_v, dt), std::min(t_w, dt), dt};
  std::sort(times.begin(), times.end());

  // Within each piece both velocities change linearly (or not at all): the mean velocity gives
  // the exact distance and angle; the arc through them is exact when (v, w) is constant or one
  // of them is zero, and a close approximation while both ramp at once.
  const double radius = model_->BaseRadius();
  Pose2 pose = pose_;
  Pose2 odometry = odometry_;
  Eigen::Matrix3d covariance = odometry_covariance_;
  bool touched = false;
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i + 1 < static_cast<int>(times.size()) && !touched; ++i) {
    const double ta = times[i];
    const double tb = times[i + 1];
    if (tb <= ta) continue;
    const double d = 0.5 *
                     (Ramp(v0.v, command_.v, options_.max_accel_v, ta) +
                      Ramp(v0.v, command_.v, options_.max_accel_v, tb)) *
                     (tb - ta);
    const double a = 0.5 *
                     (Ramp(v0.w, command_.w, options_.max_accel_w, ta) +
                      Ramp(v0.w, command_.w, options_.max_accel_w, tb)) *
                     (tb - ta);
    if (d == 0.0 && a == 0.0) continue;
    // Contact checks along the piece, no more than kCheckSpacing of rim travel apart.
    const int checks = std::max(
        1, static_cast<int>(std::ceil((std::abs(d) + std::abs(a) * radius) / kCheckSpacing)));
    for (int k = 1; k <= checks && !touched; ++k) {
      const double f = static_cast<double>(k) / checks;
      touched = Touches(world, Arc(pose, f * d, f * a));
    }
    if (touched) break;
    pose = Arc(pose, d, a);
    double d_odo = d;
    double a_odo = a;
    if (options_.odom_noise_per_m > 0.0) {
      d_odo += options_.odom_noise_per_m * std::sqrt(std::abs(d)) * normal(rng_);
    }
    if (options_.odom_noise_per_rad > 0.0) {
      a_odo += options_.odom_noise_per_rad * std::sqrt(std::abs(a)) * normal(rng_);
    }
    // First-order propagation through the arc, at its mid heading: the state's Jacobian F and
    // the noise's G (distance and angle errors, variances k^2 |d| and k^2 |a|).
    const double mid = odometry.yaw + 0.5 * a;
    const double c = std::cos(mid), s = std::sin(mid);
    Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
    f(0, 2) = -d * s;
    f(1, 2) = d * c;
    Eigen::Matrix<double, 3, 2> g;
    g << c, -0.5 * d * s, s, 0.5 * d * c, 0.0, 1.0;
    const Eigen::Vector2d q(
        options_.odom_noise_per_m * options_.odom_noise_per_m * std::abs(d),
        options_.odom_noise_per_rad * options_.odom_noise_per_rad * std::abs(a));
    covariance = f * covariance * f.transpose() + g * q.asDiagonal() * g.transpose();
    odometry = Arc(odometry, d_odo, a_odo);
  }

  StepResult result;
  if (touched) {
    velocity_ = Velocity{};
    command_ = Velocity{};
    bumped_ = true;
    result.bumped = true;
  } else {
    pose_ = pose;
    odometry_ = odometry;
    odometry_covariance_ = covariance;
    velocity_.v = Ramp(v0.v, command_.v, options_.max_accel_v, dt);
    velocity_.w = Ramp(v0.w, command_.w, options_.max_accel_w, dt);
  }
  result.pose = pose_;
  result.velocity = velocity_;
  return result;
}

}  // namespace stand_in_line::sim
