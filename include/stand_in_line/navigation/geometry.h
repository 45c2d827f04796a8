#pragma once

// Small planar-pose helpers shared by the navigation pieces. Poses are social::Pose2 (REP-103: x
// forward/east, y left/north, yaw CCW about +z) [m, m, rad]; a "frame" argument names which frame a
// pose is expressed in. Header-only: each is a few lines of trigonometry.

#include <cmath>

#include <Eigen/Core>

#include "stand_in_line/behavior/range_sensing.h"
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::navigation {

using social::Pose2;

// A velocity command for the synchronous-drive base: v along the heading [m/s], w about +z [rad/s].
struct Velocity2 {
  double v = 0.0;
  double w = 0.0;
};

// Wraps an angle into (-pi, pi] [rad].
inline double Wrap(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

inline Eigen::Vector2d Xy(const Pose2& p) { return {p.x, p.y}; }

// `local` (a pose in frame B) expressed in frame A, where `frame` is B's pose in A.
inline Pose2 Compose(const Pose2& frame, const Pose2& local) {
  const double c = std::cos(frame.yaw), s = std::sin(frame.yaw);
  return {frame.x + c * local.x - s * local.y, frame.y + s * local.x + c * local.y,
          Wrap(frame.yaw + local.yaw)};
}

// `to` expressed in the frame of `from` (both in the same frame): Compose(from, Relative(from,
// to)) == to.
inline Pose2 Relative(const Pose2& from, const Pose2& to) {
  const double c = std::cos(from.yaw), s = std::sin(from.yaw);
  const double dx = to.x - from.x, dy = to.y - from.y;
  return {c * dx + s * dy, -s * dx + c * dy, Wrap(to.yaw - from.yaw)};
}

// Dead reckoning from an anchor: where the robot is now (map frame) when it stood at `anchor`
// (map frame) as odometry read `anchor_odometry` and odometry now reads `odometry` (odom frame):
// the anchor moved by the odometry's motion since, in the anchor's own frame. What the trials and
// the navigation node carry the estimate on with while localization is held (in line).
inline Pose2 DeadReckon(const Pose2& anchor, const Pose2& anchor_odometry, const Pose2& odometry) {
  return Compose(anchor, Relative(anchor_odometry, odometry));
}

// The inverse of a pose: Compose(pose, Inverse(pose)) is the identity.
inline Pose2 Inverse(const Pose2& pose) { return Relative(pose, Pose2{0.0, 0.0, 0.0}); }

// A point given in the frame whose pose is `frame` -> the point in the parent frame.
inline Eigen::Vector2d TransformPoint(const Pose2& frame, const Eigen::Vector2d& local) {
  const double c = std::cos(frame.yaw), s = std::sin(frame.yaw);
  return {frame.x + c * local.x() - s * local.y(), frame.y + s * local.x() + c * local.y()};
}

// A sonar transducer's reading as behavior::RangeReadings holds it: `range` [m] from the transducer
// mounted at `mount_xy` [m] (base_link) on the ring, facing outwards along `mount_yaw` [rad],
// becomes a range from the base_link origin along that bearing.
inline behavior::SonarReading SonarFromTransducer(const Eigen::Vector2d& mount_xy, double mount_yaw,
                                                  double range) {
  return {mount_yaw, mount_xy.norm() + range};
}

}  // namespace stand_in_line::navigation
