#pragma once

// Core <-> ROS message conversions, all in one place (DESIGN.md; cartographer_ros's ToRos/FromRos).
// Free functions, no node handle, no clock: each is a pure mapping with a round-trip test in
// test/ros/conversions_test.cpp.

#include <cmath>
#include <string>
#include <vector>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/Marker.h>
#include <opencv2/core.hpp>

#include "stand_in_line/LineState.h"
#include "stand_in_line/PersonArray.h"
#include "stand_in_line/ServersFree.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/navigation/geometry.h"
#include "stand_in_line/navigation/occupancy_map.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/perception/person.h"
#include "stand_in_line/social/line_model.h"

namespace stand_in_line_ros {

// How sure a detection is and how far off it may be: what a stand_in_line/Person carries beyond
// the detector's own output. The paper gives no error model; the defaults are chosen as follows.
struct PersonErrorModel {
  // [px] disparity noise after sub-pixel refinement (stereo_matcher.h's refine step); stereo
  // range noise then grows as range^2 * sigma_d / (fx * baseline).
  double disparity_sigma_px = 0.25;
  // [m] floor under the position noise in every direction: the end-to-end test puts 24 of 25
  // rendered people within 5 cm (README, "Performance").
  double min_position_sigma_m = 0.05;
  // [rad] facing noise: the same test's bound of 20 deg.
  double facing_sigma_rad = 20.0 * M_PI / 180.0;
  // Stereo geometry, for the range term (from the calibration).
  double fx = 0.0;        // [px]
  double baseline = 0.0;  // [m]
  // The chest model, for the confidence: the ellipse's semi-axes [m] and the width of one slice
  // column [m] (perception/hough.h, landmarks.h).
  double ellipse_a_m = 0.21;
  double ellipse_b_m = 0.12;
  double slice_column_m = 0.01;
};

// Confidence in [0, 1]: the chest ellipse's Hough score (the chest-slice points on its rim) over
// the number of slice columns a chest of the model's size would show the camera at that bearing
// and inclination. 1 = the whole visible rim voted.
double DetectionConfidence(const stand_in_line::perception::DetectedPerson& person,
                           const PersonErrorModel& model);

// Row-major 3x3 covariance of (x, y, facing): range noise along the camera's bearing to the
// person (floored by min_position_sigma_m), min_position_sigma_m across it, facing_sigma_rad^2.
std::vector<double> DetectionCovariance(const stand_in_line::perception::DetectedPerson& person,
                                        const PersonErrorModel& model);

stand_in_line::Person ToRos(const stand_in_line::perception::DetectedPerson& person,
                            const PersonErrorModel& model);
stand_in_line::PersonArray ToRos(
    const std::vector<stand_in_line::perception::DetectedPerson>& people,
    const std_msgs::Header& header, const PersonErrorModel& model);
// The detector's fields back (the Hough score is not carried: it comes back as 0).
stand_in_line::perception::DetectedPerson FromRos(const stand_in_line::Person& person);
std::vector<stand_in_line::perception::DetectedPerson> FromRos(
    const stand_in_line::PersonArray& people);

// The line of people as LineModel found it among `people` (LineResult's indices point into
// them): the people in line from the head, end = the last of them (-1: nobody in line), the join
// pose, the query's service point and direction (the end's local direction when two or more are
// in line), and the robot's place and behaviour state as given.
stand_in_line::LineState ToRos(const std::vector<stand_in_line::perception::DetectedPerson>& people,
                               const stand_in_line::social::LineQuery& query,
                               const stand_in_line::social::LineResult& result,
                               const std_msgs::Header& header, int robot_place,
                               const std::string& robot_state, const PersonErrorModel& model);

// Which of `service`'s servers are free by `msg` (both in one frame): the line whose point of
// service lies within `tolerance_m` of service.point, and for each of service.servers the
// nearest of that line's servers within `tolerance_m`. A server not found (no such line in the
// message, no server near it) is not free: the robot then waits at the post, as for a busy one.
// Returns one flag per service.servers.
std::vector<bool> ServersFreeFor(const stand_in_line::ServersFree& msg,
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

// The map as map_server serves it: free 0, occupied 100, unknown -1, row 0 at the origin (the
// grid's j = 0), the metadata's resolution and origin (x, y, yaw).
nav_msgs::OccupancyGrid ToRos(const stand_in_line::navigation::OccupancyMap& map,
                              const std_msgs::Header& header);

// A planar pose [m, m, rad] as a geometry_msgs/Pose (z = 0, yaw about +z) and back (the yaw of
// the quaternion; roll and pitch are dropped).
geometry_msgs::Pose ToRos(const stand_in_line::navigation::Pose2& pose);
stand_in_line::navigation::Pose2 FromRos(const geometry_msgs::Pose& pose);
// The same as a geometry_msgs/Pose2D (theta = yaw) and back.
geometry_msgs::Pose2D ToPose2D(const stand_in_line::navigation::Pose2& pose);
stand_in_line::navigation::Pose2 FromRos(const geometry_msgs::Pose2D& pose);

// A plan's points (map frame) as a nav_msgs/Path; each pose faces the next point.
nav_msgs::Path PathToRos(const std::vector<Eigen::Vector2d>& points,
                         const std_msgs::Header& header);

// A marker to fill in: `header`, `ns`, `id`, `type`, action ADD, identity orientation, opaque
// (colour alpha 1). Every node's rviz markers start from it.
visualization_msgs::Marker NewMarker(const std_msgs::Header& header, const std::string& ns, int id,
                                     int type);
geometry_msgs::Point ToPoint(double x, double y, double z);

}  // namespace stand_in_line_ros
