#pragma once

// Xavier as the simulator sees it, read from urdf/xavier.urdf with urdfdom and from the sensor
// parameters in urdf/xavier_sensors.yaml. Nothing here is a constant of the robot: change the URDF
// and the sensor moves. All poses are in base_link (REP-103: origin on the floor under the centre
// of the base, x forward, y left, z up) [m, rad].
//
// What the URDF must contain (Load throws std::runtime_error naming the file and what is wrong):
//   base_link      the root, with a <cylinder> collision (or visual) geometry: the base's radius
//   sonar_0..N-1   the sonar ring (N >= 1, consecutive names), each facing along its own +x
//   laser          the laser light strip, facing along its own +x
//   pan_joint      revolute, base_link -> pan_link, with limits
//   tilt_joint     revolute, pan_link -> tilt_link, with limits
//   camera_left, camera_right   children of tilt_link (camera body frames, x along the view)

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace stand_in_line::sim {

// A range sensor's mounting in base_link: origin and heading of its +x axis in the x-y plane.
struct SensorMount {
  std::string link;                                    // URDF link name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] base_link
  double yaw = 0.0;                                    // [rad] heading about +z, base_link
};

struct JointLimits {
  double lower = 0.0;  // [rad]
  double upper = 0.0;  // [rad]
};

// Sonar model (xavier_sensors.yaml: sonar).
struct SonarOptions {
  double cone_deg = 30.0;      // [deg] full beam cone
  int rays_per_beam = 5;       // rays cast across the cone; the reading is the nearest hit
  double max_range_m = 6.5;    // [m] reading when nothing is in the cone
  double noise_sigma_m = 0.0;  // [m] Gaussian range noise, 0 = off
};

// Laser light strip model (xavier_sensors.yaml: laser).
struct LaserOptions {
  double fov_deg = 30.0;       // [deg] field of view (paper, Sec. 4)
  int beams = 61;              // beams evenly across the field of view, first at -fov/2 (right)
  double max_range_m = 4.0;    // [m]
  double noise_sigma_m = 0.0;  // [m]
};

struct RangeSensorOptions {
  SonarOptions sonar;
  LaserOptions laser;
};

// Reads and validates xavier_sensors.yaml (unknown keys and bad values throw OptionError naming
// the key).
RangeSensorOptions LoadRangeSensorOptions(const std::string& yaml_path);

class RobotModel {
 public:
  // Throws std::runtime_error (or OptionError for the YAML) with the file and the problem.
  static RobotModel Load(const std::string& urdf_path, const std::string& sensors_yaml_path);

  double BaseRadius() const { return base_radius_; }                  // [m]
  const std::vector<SensorMount>& Sonars() const { return sonars_; }  // sonar_0, sonar_1, ...
  const SensorMount& Laser() const { return laser_; }
  const RangeSensorOptions& SensorOptions() const { return sensor_options_; }

  const JointLimits& PanLimits() const { return pan_limits_; }
  const JointLimits& TiltLimits() const { return tilt_limits_; }
  // Camera body frames in base_link with the head at pan/tilt [rad] (positive tilt pitches down,
  // REP-103). Angles outside the limits throw std::out_of_range.
  Eigen::Isometry3d CameraLeft(double pan = 0.0, double tilt = 0.0) const;
  Eigen::Isometry3d CameraRight(double pan = 0.0, double tilt = 0.0) const;
  // [m] distance between the two camera frames: the stereo baseline.
  double StereoBaseline() const {
    return (right_in_tilt_.translation() - left_in_tilt_.translation()).norm();
  }
  // The cup holder link's frame in base_link (the top of the holder is at its z + half its
  // height; the URDF draws it as a 0.10 m cylinder centred on the frame).
  const Eigen::Isometry3d& CupHolder() const { return cup_holder_; }

 private:
  Eigen::Isometry3d Head(double pan, double tilt) const;  // tilt_link in base_link

  double base_radius_ = 0.0;
  std::vector<SensorMount> sonars_;
  SensorMount laser_;
  RangeSensorOptions sensor_options_;
  Eigen::Isometry3d pan_origin_ = Eigen::Isometry3d::Identity();  // base_link -> pan joint
  Eigen::Vector3d pan_axis_ = Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d tilt_origin_ = Eigen::Isometry3d::Identity();  // pan_link -> tilt joint
  Eigen::Vector3d tilt_axis_ = Eigen::Vector3d::UnitY();
  Eigen::Isometry3d left_in_tilt_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d right_in_tilt_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d cup_holder_ = Eigen::Isometry3d::Identity();
  JointLimits pan_limits_;
  JointLimits tilt_limits_;
};

}  // namespace stand_in_line::sim
