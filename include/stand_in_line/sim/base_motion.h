#pragma once

// Xavier's synchronous-drive base (paper Sec. 4: an RWI B24 base; Sec. 5: top speed 20 cm/s).
// A synchronous drive turns and translates independently: the command is a translational
// velocity v [m/s] along the base's heading and a rotational velocity w [rad/s] about +z.
// Commands are clipped to the speed limits; the actual velocity ramps towards the command at the
// acceleration limits. Between velocity changes the pose follows the exact arc of constant
// (v, w). Wheel odometry integrates the same motion with seeded noise on the distance travelled
// and the angle turned. The bump test refuses any step that would make the base's cylinder (its
// radius from the RobotModel, i.e. the URDF) touch a person or a box of the world.
//
// No clock: time is handed in as dt [s] to Step. No ROS.

#include <array>
#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "stand_in_line/common/geometry.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/sim/range_sensors.h"
#include "stand_in_line/sim/robot_model.h"
#include "stand_in_line/sim/world.h"

namespace stand_in_line::sim {

struct BaseMotionOptions {
  // [m/s] the paper's top speed (Sec. 5: "a maximum speed of 20 cm/s").
  double max_v = 0.20;
  // [rad/s] chosen: at 0.8 rad/s the rim of the 0.61 m base moves at 0.24 m/s, about the top
  // translational speed, so turning in place is no more startling to a bystander than driving;
  // a quarter turn takes ~2 s, quick enough to face the line without hurrying.
  double max_w = 0.8;
  // [m/s^2] chosen: top speed in 0.4 s (a heavy, slow indoor base; well under the ~1 m/s^2 at
  // which a standing load such as a cup starts to slide).
  double max_accel_v = 0.5;
  // [rad/s^2] chosen: full turn rate in ~0.5 s, the same gentleness for the rotation.
  double max_accel_w = 1.5;
  // Odometry noise, 0 = off. The error of the distance travelled has std
  // odom_noise_per_m * sqrt(distance / 1 m) [m]: a fraction of 1 m per metre travelled, growing as
  // a random walk (so it does not depend on the step size). The same for the angle turned
  // [rad per sqrt(rad)]. Chosen defaults: 2 % per metre, 3 % per radian (wheel slip of a
  // synchronous drive on a hard floor is a few percent).
  double odom_noise_per_m = 0.02;
  double odom_noise_per_rad = 0.03;
  std::uint32_t seed = 1;  // seeds the odometry noise

  // Keys as the member names; unknown keys and bad values throw OptionError naming the key.
  static BaseMotionOptions Load(OptionReader& reader);
  void Validate() const;
};

struct StepResult {
  bool bumped = false;  // the step was refused: the base would have touched something
  Pose2 pose;           // true pose after the step
  Velocity velocity;    // velocity after the step
};

class Base {
 public:
  // The model must outlive this object. Throws OptionError for invalid options.
  Base(const RobotModel& model, BaseMotionOptions options, Pose2 start);

  // The commanded velocity, clipped to [-max_v, max_v] and [-max_w, max_w]. Clears Bumped().
  void Command(double v, double w);

  // Advances dt [s] (> 0; throws std::invalid_argument otherwise). If the base would touch a
  // person or box anywhere along the motion, the step is refused: the pose and odometry stay,
  // the velocity and the command become zero, and Bumped() is true until the next Command().
  StepResult Step(const World& world, double dt);

  Pose2 TruePose() const { return pose_; }
  Pose2 Odometry() const { return odometry_; }  // starts at the start pose
  // Covariance of the odometry's error (x [m], y [m], yaw [rad]) from the noise model above,
  // propagated along the motion: zero at the start, growing with the distance travelled and the
  // angle turned (the yaw error spreads into x, y). Draws no random numbers.
  const Eigen::Matrix3d& OdometryCovariance() const { return odometry_covariance_; }
  Velocity Current() const { return velocity_; }
  Velocity Commanded() const { return command_; }
  bool Bumped() const { return bumped_; }

  // Whether the base's cylinder at `pose` touches a person or box: rings of horizontal rays from
  // the centre out to radius + contact_margin at several heights up the base (bump panels at
  // 0.05-0.1 m, and up to the top of the body).
  bool Touches(const World& world, const Pose2& pose) const;

  static constexpr double kContactMargin = 0.005;  // [m] beyond the radius counts as contact
  // [m] heights of Touches' rings: the bump panels (0-0.15 m in the URDF) and up the body (the
  // URDF's base cylinder is 0.80 m tall). The judge measures the base's clearance at them too.
  static constexpr std::array<double, 5> kRingHeights = {0.05, 0.10, 0.30, 0.50, 0.75};

 private:
  const RobotModel* model_;
  BaseMotionOptions options_;
  Pose2 pose_;
  Pose2 odometry_;
  Eigen::Matrix3d odometry_covariance_ = Eigen::Matrix3d::Zero();
  Velocity velocity_;
  Velocity command_;
  bool bumped_ = false;
  std::mt19937 rng_;
};

// The pose after moving distance d [m] while turning by angle a [rad] on a circular arc (a
// straight line when a = 0): the exact integral of constant (v, w) = (d / t, a / t).
Pose2 Arc(const Pose2& from, double d, double a);

}  // namespace stand_in_line::sim
