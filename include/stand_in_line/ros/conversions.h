#pragma once

// Core <-> ROS message conversions, all in one place (as cartographer_ros's ToRos/FromRos).
// Free functions, no node handle, no clock: each is a pure mapping with a round-trip test in
// test/ros/conversions_test.cpp.

#include <cmath>
#include <string>
#include <vector>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Header.h>
#include <stereo_msgs/DisparityImage.h>
#include <visualization_msgs/Marker.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <boost/array.hpp>
#include <opencv2/core.hpp>

#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/common/geometry.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/perception/person.h"
#include "stand_in_line/perception/person_error.h"
#include "stand_in_line/social/line_model.h"
#include "stand_in_line_msgs/LineState.h"
#include "stand_in_line_msgs/PersonArray.h"
#include "stand_in_line_msgs/ServersFree.h"

namespace stand_in_line_ros {

stand_in_line_msgs::Person ToRos(const stand_in_line::perception::DetectedPerson& person,
                                 const stand_in_line::perception::PersonErrorModel& model);
// The people as a geometry_msgs/PoseArray for consumers that know no stand_in_line message (rviz,
// trackers): each person's body centre on the floor (z = 0) and facing as a yaw, in order, with
// the array's header.
geometry_msgs::PoseArray PosesToRos(const stand_in_line_msgs::PersonArray& people);
stand_in_line_msgs::PersonArray ToRos(
    const std::vector<stand_in_line::perception::DetectedPerson>& people,
    const std_msgs::Header& header, const stand_in_line::perception::PersonErrorModel& model);
// The detector's fields back (the Hough score is not carried: it comes back as 0).
stand_in_line::perception::DetectedPerson FromRos(const stand_in_line_msgs::Person& person);
std::vector<stand_in_line::perception::DetectedPerson> FromRos(
    const stand_in_line_msgs::PersonArray& people);

// The line of people as LineModel found it among `people` (LineResult's indices point into
// them): the people in line from the head, end = the last of them (-1: nobody in line), the join
// pose, the query's service point and direction (the end's local direction when two or more are
// in line), and the robot's place and behaviour state as given.
stand_in_line_msgs::LineState ToRos(
    const std::vector<stand_in_line::perception::DetectedPerson>& people,
    const stand_in_line::social::LineQuery& query, const stand_in_line::social::LineResult& result,
    const std_msgs::Header& header, int robot_place, const std::string& robot_state,
    const stand_in_line::perception::PersonErrorModel& model);

// Which of `service`'s servers are free by `msg` (both in one frame): the line whose point of
// service lies within `tolerance_m` of service.point, and for each of service.servers the
// nearest of that line's servers within `tolerance_m`. A server not found (no such line in the
// message, no server near it) is not free: the robot then waits at the post, as for a busy one.
// Returns one flag per service.servers.
std::vector<bool> ServersFreeFor(const stand_in_line_msgs::ServersFree& msg,
                                 const stand_in_line::behavior::ServicePoint& service,
                                 double tolerance_m = 0.5);

// A sensor_msgs/Image as the 8-bit grey image the detector takes. Accepts mono8, mono16 (scaled
// by 1/256), rgb8, bgr8, rgba8, bgra8; any other encoding, or a size that does not match
// step and data, throws std::invalid_argument naming the encoding or the sizes.
cv::Mat GreyFromRos(const sensor_msgs::Image& image);
// A cv::Mat (CV_8UC1 -> mono8, CV_8UC3 -> bgr8, CV_16UC1 -> mono16, CV_32FC1 -> 32FC1) as an
// Image; other types throw std::invalid_argument.
sensor_msgs::Image ToRos(const cv::Mat& image, const std_msgs::Header& header);

// camera_info <-> the core's CameraInfo (same fields, same row-major layout).
stand_in_line::perception::CameraInfo FromRos(const sensor_msgs::CameraInfo& info);
sensor_msgs::CameraInfo ToRos(const stand_in_line::perception::CameraInfo& info,
                              const std_msgs::Header& header);
// The rectified pair from the two camera_info messages; throws std::runtime_error when it is not
// a rectified horizontal pair (perception::StereoCalibration::FromCameraInfo).
stand_in_line::perception::StereoCalibration CalibrationFromRos(
    const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right);
// stereo_image_proc's disparity (stereo_msgs/DisparityImage: 32FC1 [px], Z = f T / d, the
// principal points' offset already taken out) with the left camera_info of the same rectified
// pair, as what PeopleDetector::DetectFromDisparity takes: the disparity as CV_32FC1 [px] with
// every pixel below min_disparity or not finite set to 0 (invalid), and the pair's calibration
// (the left P's intrinsics, the baseline T, cx_offset 0). Throws std::invalid_argument naming
// the field when the encoding is not 32FC1, the sizes differ, f or T is not finite and > 0, or f
// differs from the camera_info's fx by more than 1 %.
struct DisparityInput {
  cv::Mat disparity;  // CV_32FC1 [px]
  stand_in_line::perception::StereoCalibration calibration;
};
DisparityInput DisparityFromRos(const stereo_msgs::DisparityImage& disparity,
                                const sensor_msgs::CameraInfo& left);

// The map as map_server serves it: free 0, occupied 100, unknown -1, row 0 at the origin (the
// grid's j = 0), the metadata's resolution and origin (x, y, yaw).
nav_msgs::OccupancyGrid ToRos(const stand_in_line::navigation::OccupancyMap& map,
                              const std_msgs::Header& header);
// And back: -1 unknown, [0, 19] free, [65, 100] occupied (map_server's default thresholds), any
// other value unknown. Throws std::invalid_argument when the data does not fill width x height
// or the resolution is not positive and finite.
stand_in_line::navigation::OccupancyMap MapFromRos(const nav_msgs::OccupancyGrid& grid);

// A planar pose [m, m, rad] as a geometry_msgs/Pose (z = 0, yaw about +z) and back (the yaw of
// the quaternion; roll and pitch are dropped).
geometry_msgs::Pose ToRos(const stand_in_line::Pose2& pose);
stand_in_line::Pose2 FromRos(const geometry_msgs::Pose& pose);
// A transform's planar part: its translation's x, y and the yaw of its rotation.
stand_in_line::Pose2 FromRos(const geometry_msgs::TransformStamped& transform);
// The same as a geometry_msgs/Pose2D (theta = yaw) and back.
geometry_msgs::Pose2D ToPose2D(const stand_in_line::Pose2& pose);
stand_in_line::Pose2 FromRos(const geometry_msgs::Pose2D& pose);

// A header of `frame` at `stamp`.
std_msgs::Header MakeHeader(const ros::Time& stamp, const std::string& frame);
// A rotation of `yaw` [rad] about +z.
geometry_msgs::Quaternion YawToRos(double yaw);
// A transform as a rigid motion (the quaternion normalised). Throws std::invalid_argument when a
// field is not finite or the quaternion is far from unit length (|q| outside [0.9, 1.1]).
Eigen::Isometry3d IsometryFromRos(const geometry_msgs::Transform& transform);
// A planar covariance of (x [m], y [m], yaw [rad]) as the row-major 6x6 of a pose over (x, y, z,
// roll, pitch, yaw); z, roll and pitch get `fixed_variance` on the diagonal (a base on the floor
// knows them: 0, or a small value that keeps the matrix regular), the rest 0.
boost::array<double, 36> PoseCovarianceToRos(const Eigen::Matrix3d& planar,
                                             double fixed_variance = 0.0);
// The planar block (x, y, yaw) of a 6x6 pose covariance.
Eigen::Matrix3d PlanarCovarianceFromRos(const boost::array<double, 36>& covariance);
// `pose` of frame `child` in header.frame_id as a transform (z = 0).
geometry_msgs::TransformStamped TransformToRos(const stand_in_line::Pose2& pose,
                                               const std_msgs::Header& header,
                                               const std::string& child);
// Odometry of `child` in header.frame_id: the pose, its planar covariance (z, roll and pitch
// 1e-9) and the base's velocity (forward v, turn w).
nav_msgs::Odometry OdometryToRos(const stand_in_line::Pose2& pose,
                                 const Eigen::Matrix3d& covariance,
                                 const stand_in_line::Velocity& velocity,
                                 const std_msgs::Header& header, const std::string& child);
// A planar laser scan from angle_min [rad] every angle_increment: ranges[i] [m] where hit[i],
// +inf where the beam found nothing within max_range_m (REP-117).
sensor_msgs::LaserScan LaserScanToRos(double angle_min, double angle_increment,
                                      const std::vector<double>& ranges,
                                      const std::vector<bool>& hit, double max_range_m,
                                      double scan_time_s, const std_msgs::Header& header);
// An ultrasonic range reading [m] of a transducer with cone `field_of_view_rad`.
sensor_msgs::Range SonarToRos(double range_m, double field_of_view_rad, double max_range_m,
                              const std_msgs::Header& header);
// A plan's points (map frame) as a nav_msgs/Path; each pose faces the next point.
nav_msgs::Path PathToRos(const std::vector<Eigen::Vector2d>& points,
                         const std_msgs::Header& header);

// A marker to fill in: `header`, `ns`, `id`, `type`, action ADD, identity orientation, opaque
// (colour alpha 1). Every node's rviz markers start from it.
visualization_msgs::Marker NewMarker(const std_msgs::Header& header, const std::string& ns, int id,
                                     int type);
geometry_msgs::Point ToPoint(double x, double y, double z);

}  // namespace stand_in_line_ros
