#pragma once

// The pan-tilt head (the Pan/Tilt module of the paper's Figure 12): joint targets kept within
// the joints' limits, reached at no more than a speed limit. Time is handed in [s]; nothing here
// reads a clock.

#include <string>

#include "stand_in_line/common/options.h"

namespace stand_in_line::control {

// One revolute joint's limits (from the URDF's <limit>).
struct JointRange {
  double lower = 0.0;         // [rad]
  double upper = 0.0;         // [rad]
  double max_velocity = 0.0;  // [rad/s] 0 = none given (the speed option alone limits)
};

struct PanTiltOptions {
  // [rad/s] the head's speed (the URDF's velocity limit applies when it is smaller). Chosen, the
  // paper gives none: half of urdf/xavier.urdf's 2 rad/s, so the head turns at most 0.05 rad
  // between two 20 Hz control steps while the camera looks for people.
  double max_speed_rad_s = 1.0;
  double rate_hz = 20.0;  // [Hz] control and joint_states rate of the node

  static PanTiltOptions Load(OptionReader& reader);
  void Validate() const;  // throws OptionError naming the key
};

class PanTiltController {
 public:
  // Throws std::invalid_argument when a range is empty (lower > upper) or the speed is not > 0.
  PanTiltController(JointRange pan, JointRange tilt, double max_speed_rad_s);

  // Sets the target, clamped into the limits [rad]; returns false when it had to be clamped.
  bool SetTarget(double pan, double tilt);
  // Sets only one joint's target (the other keeps its own).
  bool SetPanTarget(double pan);
  bool SetTiltTarget(double tilt);

  // Moves towards the target for dt [s] (>= 0) at no more than each joint's speed limit.
  void Step(double dt);

  double pan() const { return pan_; }                      // [rad]
  double tilt() const { return tilt_; }                    // [rad]
  double pan_velocity() const { return pan_velocity_; }    // [rad/s] over the last step
  double tilt_velocity() const { return tilt_velocity_; }  // [rad/s]
  double pan_target() const { return pan_target_; }
  double tilt_target() const { return tilt_target_; }
  double pan_speed_limit() const { return pan_speed_; }    // [rad/s]
  double tilt_speed_limit() const { return tilt_speed_; }  // [rad/s]
  bool AtTarget() const { return pan_ == pan_target_ && tilt_ == tilt_target_; }

 private:
  JointRange pan_range_;
  JointRange tilt_range_;
  double pan_speed_ = 0.0;
  double tilt_speed_ = 0.0;
  double pan_ = 0.0;
  double tilt_ = 0.0;
  double pan_target_ = 0.0;
  double tilt_target_ = 0.0;
  double pan_velocity_ = 0.0;
  double tilt_velocity_ = 0.0;
};

}  // namespace stand_in_line::control
