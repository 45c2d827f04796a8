// Conversions core <-> ROS messages (include/stand_in_line/ros/conversions.h): round trips, the
// error model, and the image and camera_info mappings. No master needed.

#include "stand_in_line/ros/conversions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/LinearMath/Quaternion.h>
#include <opencv2/imgproc.hpp>

namespace stand_in_line_ros {
namespace {

using stand_in_line::perception::DetectedPerson;
using stand_in_line::perception::PersonErrorModel;

DetectedPerson SomePerson() {
  DetectedPerson p;
  p.x = 2.5;
  p.y = -0.4;
  p.facing = 2.9;
  p.head_height = 1.72;
  p.chest_height = 1.31;
  p.points = 3100;
  p.ellipse_theta = 1.2;
  p.head_x = 2.53;
  p.head_y = -0.41;
  p.score = 30.0;
  return p;
}

PersonErrorModel Model() {
  PersonErrorModel m;
  m.fx = 400.0;
  m.baseline = 0.2;
  return m;
}

TEST(PersonConversion, RoundTripKeepsTheDetectorsFields) {
  const DetectedPerson p = SomePerson();
  const DetectedPerson back = FromRos(ToRos(p, Model()));
  EXPECT_DOUBLE_EQ(back.x, p.x);
  EXPECT_DOUBLE_EQ(back.y, p.y);
  EXPECT_DOUBLE_EQ(back.facing, p.facing);
  EXPECT_DOUBLE_EQ(back.head_height, p.head_height);
  EXPECT_DOUBLE_EQ(back.chest_height, p.chest_height);
  EXPECT_EQ(back.points, p.points);
  EXPECT_DOUBLE_EQ(back.ellipse_theta, p.ellipse_theta);
  EXPECT_DOUBLE_EQ(back.head_x, p.head_x);
  EXPECT_DOUBLE_EQ(back.head_y, p.head_y);
}

TEST(PersonConversion, ThePoseWithCovarianceCarriesPositionFacingAndThePlanarCovariance) {
  const DetectedPerson p = SomePerson();
  const stand_in_line_msgs::Person msg = ToRos(p, Model());
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.x, p.x);
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.y, p.y);
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.z, 0.0);
  EXPECT_NEAR(FromRos(msg.pose.pose).yaw, p.facing, 1e-9);
  // (x, y, facing) at rows/columns 0, 1, 5 of the 6x6, the same numbers as the 3x3.
  const int index[3] = {0, 1, 5};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_DOUBLE_EQ(msg.pose.covariance[6 * index[r] + index[c]], msg.covariance[3 * r + c])
          << r << ", " << c;
    }
  }
  EXPECT_GT(msg.covariance[0], 0.0);  // the error model gives one
  for (const int axis : {2, 3, 4}) EXPECT_EQ(msg.pose.covariance[6 * axis + axis], 99999.0);
  // Unknown (an error model of zeros, as a consumer without one sends): all zeros in both.
  PersonErrorModel none;
  none.disparity_sigma_px = none.min_position_sigma_m = none.facing_sigma_rad = 0.0;
  const stand_in_line_msgs::Person unknown = ToRos(p, none);
  for (const double c : unknown.covariance) EXPECT_EQ(c, 0.0);
  for (const double c : unknown.pose.covariance) EXPECT_EQ(c, 0.0);
}

TEST(PersonConversion, ArrayKeepsHeaderAndOrder) {
  std_msgs::Header h;
  h.frame_id = "base_link";
  h.stamp = ros::Time(12.5);
  DetectedPerson a = SomePerson();
  DetectedPerson b = SomePerson();
  b.x = 4.0;
  const auto msg = ToRos(std::vector<DetectedPerson>{a, b}, h, Model());
  EXPECT_EQ(msg.header.frame_id, "base_link");
  EXPECT_EQ(msg.header.stamp, ros::Time(12.5));
  const auto back = FromRos(msg);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[1].x, 4.0);
}

TEST(LineStateConversion, PeopleInLineOrderFromTheHead) {
  std::vector<DetectedPerson> people(3, SomePerson());
  people[0].x = 3.0;  // in line, second
  people[1].x = 9.0;  // not in line
  people[2].x = 2.0;  // in line, the head
  stand_in_line::social::LineQuery query;
  query.service = Eigen::Vector2d(1.0, 0.0);
  query.direction = 0.0;
  stand_in_line::social::LineResult result;
  result.line = {2, 0};
  result.end = 0;
  result.not_in_line = {1};
  result.join = {3.8, 0.0, M_PI};
  result.direction = 0.1;
  std_msgs::Header h;
  h.frame_id = "map";
  const auto msg = ToRos(people, query, result, h, -1, "look", Model());
  EXPECT_EQ(msg.header.frame_id, "map");
  ASSERT_EQ(msg.people.size(), 2u);
  EXPECT_DOUBLE_EQ(msg.people[0].position.x, 2.0);
  EXPECT_DOUBLE_EQ(msg.people[1].position.x, 3.0);
  EXPECT_EQ(msg.end, 1);
  EXPECT_DOUBLE_EQ(msg.join.x, 3.8);
  EXPECT_DOUBLE_EQ(msg.join.theta, M_PI);
  EXPECT_DOUBLE_EQ(msg.service.x, 1.0);
  EXPECT_DOUBLE_EQ(msg.direction, 0.1);
  EXPECT_EQ(msg.robot_place, -1);
  EXPECT_EQ(msg.robot_state, "look");
  EXPECT_EQ(msg.robot_server, -1);  // no server (0 would be the first)
  // Nobody in line.
  result.line.clear();
  result.end.reset();
  EXPECT_EQ(ToRos(people, query, result, h, -1, "look", Model()).end, -1);
  // An index outside the people is refused.
  result.line = {5};
  EXPECT_THROW(ToRos(people, query, result, h, -1, "look", Model()), std::out_of_range);
}

stand_in_line_msgs::LineServers Line(double x, double y, std::vector<std::array<double, 2>> servers,
                                     std::vector<bool> free) {
  stand_in_line_msgs::LineServers l;
  l.service.x = x;
  l.service.y = y;
  for (const auto& s : servers) {
    geometry_msgs::Pose2D p;
    p.x = s[0];
    p.y = s[1];
    l.servers.push_back(p);
  }
  for (const bool f : free) l.free.push_back(f);
  return l;
}

TEST(ServersFreeConversion, EachServerOfTheNearestLineByItsNearestPose) {
  stand_in_line_msgs::ServersFree msg;
  // Two lines; the robot's is at (10, 0), its tills listed in the other order than the goal's.
  msg.lines.push_back(Line(0.0, 0.0, {{1.0, 1.0}}, {true}));
  msg.lines.push_back(Line(10.2, 0.1, {{12.0, -1.0}, {12.0, 1.0}}, {false, true}));
  stand_in_line::behavior::ServicePoint sp;
  sp.point = Eigen::Vector2d(10.0, 0.0);
  sp.servers = {{12.1, 1.0, 0.0}, {11.9, -1.1, 0.0}};
  EXPECT_EQ(ServersFreeFor(msg, sp), (std::vector<bool>{true, false}));
  msg.lines[1].free = {true, false};
  EXPECT_EQ(ServersFreeFor(msg, sp), (std::vector<bool>{false, true}));
}

TEST(ServersFreeConversion, WhatTheMessageDoesNotShowIsNotFree) {
  stand_in_line_msgs::ServersFree msg;
  msg.lines.push_back(Line(10.0, 0.0, {{12.0, 1.0}}, {true}));
  stand_in_line::behavior::ServicePoint sp;
  sp.point = Eigen::Vector2d(10.0, 0.0);
  // The second till is not in the message (nothing within 0.5 m of it): not free.
  sp.servers = {{12.0, 1.0, 0.0}, {12.0, -1.0, 0.0}};
  EXPECT_EQ(ServersFreeFor(msg, sp), (std::vector<bool>{true, false}));
  // No line within 0.5 m of the service point: none free.
  sp.point = Eigen::Vector2d(10.6, 0.0);
  EXPECT_EQ(ServersFreeFor(msg, sp), (std::vector<bool>{false, false}));
  // A free list shorter than the poses (a malformed message) is not read past its end.
  sp.point = Eigen::Vector2d(10.0, 0.0);
  msg.lines[0].free.clear();
  EXPECT_EQ(ServersFreeFor(msg, sp), (std::vector<bool>{false, false}));
  // No servers asked for: nothing to say.
  sp.servers.clear();
  EXPECT_TRUE(ServersFreeFor(msg, sp).empty());
}

TEST(ImageConversion, MonoRoundTripAndColourToGrey) {
  cv::Mat grey(4, 6, CV_8UC1);
  cv::randu(grey, 0, 255);
  std_msgs::Header h;
  const auto msg = ToRos(grey, h);
  EXPECT_EQ(msg.encoding, sensor_msgs::image_encodings::MONO8);
  const cv::Mat back = GreyFromRos(msg);
  EXPECT_EQ(cv::norm(back, grey, cv::NORM_INF), 0.0);

  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  const cv::Mat from_bgr = GreyFromRos(ToRos(bgr, h));
  EXPECT_LE(cv::norm(from_bgr, grey, cv::NORM_INF), 1.0);

  auto rgb = ToRos(bgr, h);
  rgb.encoding = sensor_msgs::image_encodings::RGB8;  // grey pixels: same in either order
  EXPECT_LE(cv::norm(GreyFromRos(rgb), grey, cv::NORM_INF), 1.0);
}

TEST(ImageConversion, BadEncodingOrSizeThrowsNamingIt) {
  std_msgs::Header h;
  auto msg = ToRos(cv::Mat(4, 6, CV_32FC1, cv::Scalar(1.0f)), h);
  try {
    GreyFromRos(msg);
    FAIL() << "32FC1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("32FC1"), std::string::npos);
  }
  msg = ToRos(cv::Mat(4, 6, CV_8UC1, cv::Scalar(1)), h);
  msg.data.resize(10);  // shorter than step * height
  EXPECT_THROW(GreyFromRos(msg), std::invalid_argument);
  msg = ToRos(cv::Mat(4, 6, CV_8UC1, cv::Scalar(1)), h);
  msg.step = 3;  // less than a row
  EXPECT_THROW(GreyFromRos(msg), std::invalid_argument);
}

TEST(CameraInfoConversion, RoundTripAndCalibration) {
  stand_in_line::perception::StereoCalibration calib;
  calib.width = 640;
  calib.height = 480;
  calib.fx = calib.fy = 400.0;
  calib.cx = 320.0;
  calib.cy = 240.0;
  calib.baseline = 0.2;
  std_msgs::Header h;
  h.frame_id = "camera_left";
  const auto left = ToRos(calib.LeftInfo(), h);
  const auto right = ToRos(calib.RightInfo(), h);
  EXPECT_EQ(left.width, 640u);
  EXPECT_EQ(left.header.frame_id, "camera_left");
  const auto back = FromRos(left);
  EXPECT_EQ(back.K, calib.LeftInfo().K);
  EXPECT_EQ(back.P, calib.LeftInfo().P);
  EXPECT_EQ(back.R, calib.LeftInfo().R);
  EXPECT_EQ(back.D, calib.LeftInfo().D);
  const auto again = CalibrationFromRos(left, right);
  EXPECT_DOUBLE_EQ(again.baseline, 0.2);
  EXPECT_DOUBLE_EQ(again.fx, 400.0);
  EXPECT_EQ(again.width, 640);
  // A pair that is not rectified side by side is refused.
  auto rotated = right;
  rotated.P[3] = 0.0;  // no baseline
  EXPECT_THROW(CalibrationFromRos(left, rotated), std::runtime_error);
  // A core record with a wrong-sized matrix is refused.
  auto bad = calib.LeftInfo();
  bad.K.pop_back();
  EXPECT_THROW(ToRos(bad, h), std::invalid_argument);
}

// The map as map_server would serve it: cell (i, j) at data[j * width + i], free 0, occupied 100,
// unknown -1, with the metadata's resolution and origin.
TEST(MapConversion, CellsAndGeometryAsMapServer) {
  using stand_in_line::navigation::CellState;
  stand_in_line::navigation::OccupancyMap map(4, 3, 0.05, Eigen::Vector3d(-1.0, 2.0, 0.3));
  map.Set(1, 0, CellState::kOccupied);
  map.Set(3, 2, CellState::kUnknown);
  std_msgs::Header header;
  header.frame_id = "map";
  const nav_msgs::OccupancyGrid grid = ToRos(map, header);
  EXPECT_EQ(grid.header.frame_id, "map");
  EXPECT_EQ(grid.info.width, 4u);
  EXPECT_EQ(grid.info.height, 3u);
  EXPECT_FLOAT_EQ(grid.info.resolution, 0.05F);
  const stand_in_line::Pose2 origin = FromRos(grid.info.origin);
  EXPECT_DOUBLE_EQ(origin.x, -1.0);
  EXPECT_DOUBLE_EQ(origin.y, 2.0);
  EXPECT_NEAR(origin.yaw, 0.3, 1e-12);
  ASSERT_EQ(grid.data.size(), 12u);
  EXPECT_EQ(grid.data[1], 100);
  EXPECT_EQ(grid.data[2 * 4 + 3], -1);
  EXPECT_EQ(grid.data[0], 0);
  EXPECT_EQ(std::count(grid.data.begin(), grid.data.end(), 0), 10);
  // And back (base_control's map): the same cells and geometry.
  const stand_in_line::navigation::OccupancyMap back = MapFromRos(grid);
  ASSERT_EQ(back.Width(), 4);
  ASSERT_EQ(back.Height(), 3);
  EXPECT_DOUBLE_EQ(back.Resolution(), static_cast<double>(0.05F));
  EXPECT_NEAR(back.Origin().z(), 0.3, 1e-12);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(back.State(i, j), map.State(i, j)) << i << ", " << j;
  }
  // Probabilities between the thresholds, or beyond 100, are unknown; 19 is free, 65 occupied.
  nav_msgs::OccupancyGrid graded = grid;
  graded.data[0] = 19;
  graded.data[1] = 65;
  graded.data[2] = 50;
  graded.data[3] = 101;
  const stand_in_line::navigation::OccupancyMap g = MapFromRos(graded);
  EXPECT_EQ(g.State(0, 0), CellState::kFree);
  EXPECT_EQ(g.State(1, 0), CellState::kOccupied);
  EXPECT_EQ(g.State(2, 0), CellState::kUnknown);
  EXPECT_EQ(g.State(3, 0), CellState::kUnknown);
  // Data that does not fill the grid, or no resolution, is refused.
  nav_msgs::OccupancyGrid short_data = grid;
  short_data.data.pop_back();
  EXPECT_THROW(MapFromRos(short_data), std::invalid_argument);
  nav_msgs::OccupancyGrid flat = grid;
  flat.info.resolution = 0.0F;
  EXPECT_THROW(MapFromRos(flat), std::invalid_argument);
}

TEST(PoseConversion, RoundTripAndYawOnly) {
  const stand_in_line::Pose2 p{1.5, -2.0, -2.8};
  const geometry_msgs::Pose m = ToRos(p);
  EXPECT_DOUBLE_EQ(m.position.z, 0.0);
  EXPECT_NEAR(m.orientation.x, 0.0, 1e-12);
  EXPECT_NEAR(m.orientation.y, 0.0, 1e-12);
  const stand_in_line::Pose2 back = FromRos(m);
  EXPECT_DOUBLE_EQ(back.x, 1.5);
  EXPECT_DOUBLE_EQ(back.y, -2.0);
  EXPECT_NEAR(back.yaw, -2.8, 1e-12);
  const geometry_msgs::Pose2D flat = ToPose2D(p);
  EXPECT_DOUBLE_EQ(flat.theta, -2.8);
  const stand_in_line::Pose2 flat_back = FromRos(flat);
  EXPECT_DOUBLE_EQ(flat_back.x, 1.5);
  EXPECT_DOUBLE_EQ(flat_back.y, -2.0);
  EXPECT_DOUBLE_EQ(flat_back.yaw, -2.8);
}

// Each pose of a path faces the next point; the last keeps the last segment's heading.
// tf's base_link -> camera_left_optical of the robot's URDF (pan 0.4 rad, tilt 0.2 rad down)
// gives the detector's mount; a broken transform is an error.
TEST(CameraPoseConversion, TransformToMount) {
  tf2::Quaternion pan_tilt;
  pan_tilt.setRPY(0.0, 0.2, 0.4);
  tf2::Quaternion optical;  // the URDF's camera -> optical rotation (rpy -pi/2, 0, -pi/2)
  optical.setRPY(-M_PI / 2.0, 0.0, -M_PI / 2.0);
  const tf2::Quaternion q = pan_tilt * optical;
  geometry_msgs::Transform t;
  t.translation.x = 0.1;
  t.translation.y = 0.1;
  t.translation.z = 1.3;
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  const auto mount = stand_in_line::perception::MountFromOpticalPose(IsometryFromRos(t));
  EXPECT_NEAR(mount.height_m, 1.3, 1e-9);
  EXPECT_NEAR(mount.pan_rad, 0.4, 1e-9);
  EXPECT_NEAR(mount.tilt_rad, 0.2, 1e-9);
  EXPECT_NEAR(mount.roll_rad, 0.0, 1e-9);
  t.rotation.w = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(IsometryFromRos(t), std::invalid_argument);
  t.rotation = geometry_msgs::Quaternion();  // all zero
  EXPECT_THROW(IsometryFromRos(t), std::invalid_argument);
}

// stereo_image_proc's disparity: float pixels kept, invalid ones (below min_disparity, NaN)
// zeroed, the calibration from the left camera_info and T; inconsistent messages name the field.
TEST(DisparityConversion, ValidPixelsKeptAndTheCalibrationFromInfoAndT) {
  stand_in_line::perception::StereoCalibration pair;
  pair.width = 8;
  pair.height = 4;
  pair.fx = pair.fy = 200.0;
  pair.cx = 4.0;
  pair.cy = 2.0;
  pair.baseline = 0.2;
  std_msgs::Header h;
  h.frame_id = "camera_left_optical";
  const sensor_msgs::CameraInfo info = ToRos(pair.LeftInfo(), h);
  cv::Mat px(4, 8, CV_32FC1, cv::Scalar(10.0F));
  px.at<float>(1, 2) = -1.0F;
  px.at<float>(2, 3) = std::numeric_limits<float>::quiet_NaN();
  px.at<float>(3, 4) = 0.5F;  // below min_disparity
  stereo_msgs::DisparityImage d;
  d.header = h;
  d.image = ToRos(px, h);
  d.f = 200.0F;
  d.T = 0.2F;
  d.min_disparity = 1.0F;
  d.max_disparity = 64.0F;
  const DisparityInput in = DisparityFromRos(d, info);
  ASSERT_EQ(in.disparity.type(), CV_32FC1);
  EXPECT_EQ(in.disparity.at<float>(0, 0), 10.0F);
  EXPECT_EQ(in.disparity.at<float>(1, 2), 0.0F);
  EXPECT_EQ(in.disparity.at<float>(2, 3), 0.0F);
  EXPECT_EQ(in.disparity.at<float>(3, 4), 0.0F);
  EXPECT_EQ(cv::countNonZero(in.disparity), 32 - 3);
  EXPECT_DOUBLE_EQ(in.calibration.fx, 200.0);
  EXPECT_DOUBLE_EQ(in.calibration.cx, 4.0);
  EXPECT_NEAR(in.calibration.baseline, 0.2, 1e-6);
  EXPECT_EQ(in.calibration.cx_offset, 0.0);
  EXPECT_EQ(in.calibration.width, 8);

  const auto refused = [&](stereo_msgs::DisparityImage bad, const std::string& field) {
    try {
      DisparityFromRos(bad, info);
      ADD_FAILURE() << "accepted a disparity with a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  stereo_msgs::DisparityImage bad = d;
  bad.T = 0.0F;
  refused(bad, "T =");
  bad = d;
  bad.f = std::numeric_limits<float>::infinity();
  refused(bad, "f =");
  bad = d;
  bad.f = 150.0F;
  refused(bad, "fx");
  bad = d;
  bad.image.encoding = "mono8";
  refused(bad, "encoding");
  bad = d;
  bad.image.data.resize(10);
  refused(bad, "too little data");
  bad = d;
  bad.image = ToRos(cv::Mat(5, 8, CV_32FC1, cv::Scalar(3.0F)), h);
  refused(bad, "differs from camera_info");
}

TEST(PersonConversion, PoseArrayKeepsOrderPlaceAndFacing) {
  stand_in_line_msgs::PersonArray people;
  people.header.frame_id = "base_link";
  people.header.stamp = ros::Time(12.5);
  for (const auto& [x, y, facing] : {std::tuple{2.0, 0.5, M_PI}, std::tuple{3.0, -1.0, 0.3}}) {
    stand_in_line_msgs::Person p;
    p.position.x = x;
    p.position.y = y;
    p.facing = facing;
    people.people.push_back(p);
  }
  const geometry_msgs::PoseArray poses = PosesToRos(people);
  EXPECT_EQ(poses.header.frame_id, "base_link");
  EXPECT_EQ(poses.header.stamp, ros::Time(12.5));
  ASSERT_EQ(poses.poses.size(), 2U);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(poses.poses[i].position.x, people.people[i].position.x);
    EXPECT_EQ(poses.poses[i].position.y, people.people[i].position.y);
    EXPECT_NEAR(std::remainder(FromRos(poses.poses[i]).yaw - people.people[i].facing, 2 * M_PI),
                0.0, 1e-9);
  }
}

TEST(PathConversion, PosesFaceTheNextPoint) {
  std_msgs::Header header;
  header.frame_id = "map";
  const nav_msgs::Path path =
      PathToRos({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1)}, header);
  ASSERT_EQ(path.poses.size(), 3u);
  EXPECT_EQ(path.poses[2].header.frame_id, "map");
  EXPECT_NEAR(FromRos(path.poses[0].pose).yaw, 0.0, 1e-12);
  EXPECT_NEAR(FromRos(path.poses[1].pose).yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(FromRos(path.poses[2].pose).yaw, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(path.poses[2].pose.position.y, 1.0);
  EXPECT_TRUE(PathToRos({}, header).poses.empty());
}

}  // namespace
}  // namespace stand_in_line_ros
