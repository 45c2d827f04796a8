#pragma once

// Stereo calibration from ROS camera_info YAML files (the format camera_calibration and
// camera_info_manager write), and the camera's mounting on the robot.

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace stand_in_line::perception {

// One camera_info file, as ROS stores it (row-major matrices).
struct CameraInfo {
  std::string camera_name;
  int width = 0;   // [px]
  int height = 0;  // [px]
  std::string distortion_model = "plumb_bob";
  std::vector<double> K = std::vector<double>(9, 0.0);   // 3x3 camera matrix
  std::vector<double> D;                                 // distortion coefficients
  std::vector<double> R = {1, 0, 0, 0, 1, 0, 0, 0, 1};   // 3x3 rectification
  std::vector<double> P = std::vector<double>(12, 0.0);  // 3x4 projection (rectified)
};

// Reads a camera_info YAML file; throws std::runtime_error naming the file and the bad field.
CameraInfo LoadCameraInfo(const std::string& path);
// Writes a camera_info YAML file readable by LoadCameraInfo and by camera_info_manager.
void SaveCameraInfo(const std::string& path, const CameraInfo& info);

// One camera's rectified pinhole intrinsics: a depth camera's (REP-118 depth/camera_info), or the
// left camera of a rectified pair.
struct PinholeCamera {
  int width = 0;    // [px]
  int height = 0;   // [px]
  double fx = 0.0;  // [px]
  double fy = 0.0;  // [px]
  double cx = 0.0;  // [px]
  double cy = 0.0;  // [px]

  // From a camera_info record: its projection matrix P (the rectified image's intrinsics, which
  // is what depth/image_rect is in); K when P is all zero. Throws std::runtime_error when the
  // focal lengths are not > 0 or the image size is not positive.
  static PinholeCamera FromCameraInfo(const CameraInfo& info);
  // Loads one camera_info YAML file.
  static PinholeCamera Load(const std::string& path);
};

// The rectified pair as the distance map needs it.
struct StereoCalibration {
  int width = 0;    // [px]
  int height = 0;   // [px]
  double fx = 0.0;  // [px] rectified focal length (P[0,0] of both cameras)
  double fy = 0.0;  // [px]
  double cx = 0.0;  // [px] left principal point
  double cy = 0.0;  // [px]
  // [px] cx_left - cx_right: added to a measured disparity to get the true one (0 when the
  // rectification used zero-disparity alignment).
  double cx_offset = 0.0;
  double baseline = 0.0;  // [m] from the right projection matrix: Tx = -fx * baseline

  // Builds from the two files' projection matrices; throws std::runtime_error when the pair is
  // not rectified (different image sizes, focal lengths, rows, or no horizontal baseline).
  static StereoCalibration FromCameraInfo(const CameraInfo& left, const CameraInfo& right);
  // Loads `dir`/left.yaml and `dir`/right.yaml.
  static StereoCalibration Load(const std::string& dir);
  // The left camera's intrinsics.
  PinholeCamera Left() const { return {width, height, fx, fy, cx, cy}; }
  // The two camera_info records of an ideal rectified pair with these parameters.
  CameraInfo LeftInfo() const;
  CameraInfo RightInfo() const;
};

// Where the stereo head sits on the robot. The robot-frame origin is on the floor under the left
// camera's optical centre: x forward (the robot's forward, unaffected by pan), y left, z up
// (REP-103).
struct CameraMount {
  double height_m = 1.4;  // [m] optical centre above the floor (Xavier's head, roughly)
  double pan_rad = 0.0;   // [rad] about +z, positive = looking left
  double tilt_rad = 0.0;  // [rad] positive = looking down
  // [rad] about the optical axis after the tilt: the world's down is seen in the optical frame
  // (x right, y down, z forward) as (sin roll cos tilt, cos roll cos tilt, sin tilt). 0 for a
  // level head; a floor fit (perception/floor.h) measures it on a hand-held or cart-borne rig.
  double roll_rad = 0.0;
};

// The mounts the distance map can be built for: a finite height in (0, 10] m, a finite pan within
// +-2 pi, and a tilt and a roll strictly within +-pi/2 (a camera looking straight down or up has
// no forward direction in the level view frame). Throws std::invalid_argument naming the field
// and its value otherwise; every entry point that is handed a mount (DistanceMapBuilder,
// PeopleDetector) checks it, so that a NaN angle is an error, not an out-of-bounds cell.
void CheckMount(const CameraMount& mount);

// The mount of a camera from its optical frame's pose in the robot's level base frame (REP-103:
// base x forward, y left, z up on the floor; the optical frame z along the optical axis, x right,
// y down), e.g. tf's base_link -> camera_left_optical: the height is the pose's z, and pan, tilt
// and roll are the angles whose rotation (the distance map's: perception/distance_map.cpp) maps
// the optical frame onto the base's. This is what lets a fixed camera tilted on a mast and a
// pan-tilt head be handled alike. Throws std::invalid_argument when the pose is not a rotation
// (not orthonormal to 1e-3, or a reflection) or gives a mount CheckMount refuses (a camera
// looking straight down, rolled past 90 degrees, or below the floor), naming what is wrong.
CameraMount MountFromOpticalPose(const Eigen::Isometry3d& optical_in_base);

}  // namespace stand_in_line::perception
