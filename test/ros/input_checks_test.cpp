// The nodes' checks on what arrives on their topics (include/stand_in_line/ros/input_checks.h):
// every bad field is refused, named, and changes nothing. No master needed.

#include "stand_in_line/ros/input_checks.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tf2/LinearMath/Quaternion.h>

namespace stand_in_line_ros {
namespace {

using stand_in_line::control::JointRange;
using stand_in_line::perception::CameraMount;

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const JointRange kPan{-2.775, 2.775, 2.0};  // urdf/xavier.urdf
const JointRange kTilt{-0.541, 0.820, 2.0};

sensor_msgs::JointState Joints(std::vector<std::string> names, std::vector<double> positions) {
  sensor_msgs::JointState j;
  j.name = std::move(names);
  j.position = std::move(positions);
  return j;
}

TEST(HeadFromJointState, BadPositionsAreRefusedAndChangeNothing) {
  CameraMount mount;
  mount.pan_rad = 0.1;
  mount.tilt_rad = 0.2;
  std::string why;
  const std::vector<sensor_msgs::JointState> bad = {
      Joints({"pan_joint", "tilt_joint"}, {0.0, kNan}),
      Joints({"pan_joint", "tilt_joint"}, {kNan, 0.0}),
      Joints({"pan_joint", "tilt_joint"}, {kInf, 0.0}),
      Joints({"pan_joint", "tilt_joint"}, {0.0, -kInf}),
      Joints({"pan_joint", "tilt_joint"}, {1e300, 0.0}),
      Joints({"pan_joint", "tilt_joint"}, {0.0, M_PI / 2}),   // +90 deg: beyond the URDF's 0.82
      Joints({"pan_joint", "tilt_joint"}, {0.0, -M_PI / 2}),  // -90 deg
      Joints({"pan_joint", "tilt_joint"}, {0.3}),             // sizes differ
      Joints({"tilt_joint"}, {}),
  };
  for (const auto& j : bad) {
    why.clear();
    EXPECT_FALSE(HeadFromJointState(j, "pan_joint", kPan, "tilt_joint", kTilt, &mount, &why));
    EXPECT_NE(why.find("position"), std::string::npos) << why;
    EXPECT_EQ(mount.pan_rad, 0.1);
    EXPECT_EQ(mount.tilt_rad, 0.2);
  }
  // Sound: the joints named are taken, the others ignored.
  ASSERT_TRUE(HeadFromJointState(Joints({"wheel", "tilt_joint"}, {kNan, 0.82}), "pan_joint", kPan,
                                 "tilt_joint", kTilt, &mount, &why));
  EXPECT_EQ(mount.pan_rad, 0.1);
  EXPECT_EQ(mount.tilt_rad, 0.82);
  ASSERT_TRUE(HeadFromJointState(Joints({"pan_joint", "tilt_joint"}, {-2.775, -0.541}), "pan_joint",
                                 kPan, "tilt_joint", kTilt, &mount, &why));
  EXPECT_EQ(mount.pan_rad, -2.775);
  EXPECT_EQ(mount.tilt_rad, -0.541);
  EXPECT_NO_THROW(stand_in_line::perception::CheckMount(mount));
}

// A map of 10 m x 10 m, free but for a wall along x = 5 m.
stand_in_line::navigation::OccupancyMap Room() {
  stand_in_line::navigation::OccupancyMap map(200, 200, 0.05, Eigen::Vector3d::Zero());
  for (int j = 0; j < 200; ++j) map.Set(100, j, stand_in_line::navigation::CellState::kOccupied);
  return map;
}

geometry_msgs::PoseWithCovarianceStamped InitialPose(double x, double y, double yaw) {
  geometry_msgs::PoseWithCovarianceStamped m;
  m.header.frame_id = "map";
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  tf2::Quaternion q;
  q.setRPY(0, 0, yaw);
  m.pose.pose.orientation.x = q.x();
  m.pose.pose.orientation.y = q.y();
  m.pose.pose.orientation.z = q.z();
  m.pose.pose.orientation.w = q.w();
  m.pose.covariance[0] = 0.25;
  m.pose.covariance[7] = 0.25;
  m.pose.covariance[35] = 0.07;
  return m;
}

TEST(CheckInitialPose, RefusesWhatIsNoPoseOnTheMapNamingTheField) {
  const auto map = Room();
  stand_in_line::Pose2 pose;
  Eigen::Vector3d variance;
  std::string why;
  ASSERT_TRUE(CheckInitialPose(InitialPose(2.0, 3.0, 0.5), "map", map, &pose, &variance, &why));
  EXPECT_DOUBLE_EQ(pose.x, 2.0);
  EXPECT_NEAR(pose.yaw, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(variance.x(), 0.25);
  EXPECT_DOUBLE_EQ(variance.z(), 0.07);
  geometry_msgs::PoseWithCovarianceStamped no_frame = InitialPose(2.0, 3.0, 0.5);
  no_frame.header.frame_id.clear();  // counts as the map frame
  EXPECT_TRUE(CheckInitialPose(no_frame, "map", map, &pose, &variance, &why)) << why;
  struct Case {
    geometry_msgs::PoseWithCovarianceStamped msg;
    std::string field;
  };
  std::vector<Case> cases;
  cases.push_back({InitialPose(kNan, 3.0, 0.0), "position"});
  cases.push_back({InitialPose(2.0, kInf, 0.0), "position"});
  cases.push_back({InitialPose(1e6, 1e6, 0.0), "off the map"});
  cases.push_back({InitialPose(1e300, 3.0, 0.0), "off the map"});
  cases.push_back({InitialPose(-1.0, 3.0, 0.0), "off the map"});
  cases.push_back({InitialPose(5.02, 3.0, 0.0), "in a wall"});
  Case c{InitialPose(2.0, 3.0, 0.0), "variance of x"};
  c.msg.pose.covariance[0] = 1e300;
  cases.push_back(c);
  c.msg = InitialPose(2.0, 3.0, 0.0);
  c.msg.pose.covariance[7] = -1.0;
  c.field = "variance of y";
  cases.push_back(c);
  c.msg = InitialPose(2.0, 3.0, 0.0);
  c.msg.pose.covariance[35] = kNan;
  c.field = "variance of yaw";
  cases.push_back(c);
  c.msg = InitialPose(2.0, 3.0, 0.0);
  c.msg.pose.covariance[0] = 101.0;
  c.field = "variance of x";
  cases.push_back(c);
  c.msg = InitialPose(2.0, 3.0, 0.0);
  c.msg.pose.pose.orientation.w = 0.0;  // not a unit quaternion
  c.field = "orientation";
  cases.push_back(c);
  c.msg = InitialPose(2.0, 3.0, 0.0);
  c.msg.header.frame_id = "odom";
  c.field = "frame_id 'odom'";
  cases.push_back(c);
  for (const Case& k : cases) {
    pose = {7.0, 7.0, 7.0};
    EXPECT_FALSE(CheckInitialPose(k.msg, "map", map, &pose, &variance, &why)) << k.field;
    EXPECT_NE(why.find(k.field), std::string::npos) << why;
    EXPECT_EQ(pose.x, 7.0);
  }
}

sensor_msgs::LaserScan Scan(std::vector<float> ranges) {
  sensor_msgs::LaserScan s;
  s.angle_min = -0.5F;
  s.angle_increment = 0.5F;
  s.range_min = 0.05F;
  s.range_max = 8.0F;
  s.ranges = std::move(ranges);
  return s;
}

TEST(ScanToPoints, AScanThatTellsNothingIsRefusedNotClear) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<Eigen::Vector2d> points;
  int nans = 0;
  std::string why;
  EXPECT_FALSE(ScanToPoints(Scan({}), {}, &points, &nans, &why));
  EXPECT_NE(why.find("ranges: empty"), std::string::npos) << why;
  EXPECT_FALSE(ScanToPoints(Scan({nan, nan, nan}), {}, &points, &nans, &why));
  EXPECT_NE(why.find("none of the 3"), std::string::npos) << why;
  EXPECT_FALSE(ScanToPoints(Scan({0.01F, nan}), {}, &points, &nans, &why));  // below range_min
  sensor_msgs::LaserScan s = Scan({1.0F});
  s.angle_increment = nan;
  EXPECT_FALSE(ScanToPoints(s, {}, &points, &nans, &why));
  EXPECT_NE(why.find("angle_increment"), std::string::npos) << why;
  s = Scan({1.0F});
  s.range_max = inf;
  EXPECT_FALSE(ScanToPoints(s, {}, &points, &nans, &why));
  // All +inf: a clear view (REP-117 "no return"), sound and empty.
  ASSERT_TRUE(ScanToPoints(Scan({inf, inf, inf}), {}, &points, &nans, &why));
  EXPECT_TRUE(points.empty());
  // -inf: too near to measure, a return at range_min (the guard must see it); NaN skipped.
  ASSERT_TRUE(ScanToPoints(Scan({-inf, nan, 2.0F}), {1.0, 0.0, 0.0}, &points, &nans, &why));
  EXPECT_EQ(nans, 1);
  ASSERT_EQ(points.size(), 2U);
  EXPECT_NEAR(points[0].x(), 1.0 + 0.05 * std::cos(-0.5), 1e-6);
  EXPECT_NEAR(points[1].x(), 1.0 + 2.0 * std::cos(0.5), 1e-6);
}

TEST(CheckOdometryPose, NonFinitePosesAndBadQuaternionsAreRefused) {
  geometry_msgs::Pose p;
  p.orientation.w = 1.0;
  stand_in_line::Pose2 out;
  std::string why;
  EXPECT_TRUE(CheckOdometryPose(p, &out, &why));
  p.position.x = kNan;
  EXPECT_FALSE(CheckOdometryPose(p, &out, &why));
  p.position.x = 0.0;
  p.orientation.w = kInf;
  EXPECT_FALSE(CheckOdometryPose(p, &out, &why));
  p.orientation.w = 0.0;
  EXPECT_FALSE(CheckOdometryPose(p, &out, &why));
  EXPECT_NE(why.find("orientation"), std::string::npos) << why;
}

// The doorway fault of issue 20: a respawned navigation started at its estimate of up to half a
// second (wall) ago while the base had driven on, and took the door's jambs for obstacles.
TEST(RespawnStart, CarriesTheSavedEstimateByTheOdometrySinceItWasSaved) {
  using stand_in_line::Pose2;
  const Pose2 estimate{3.0, 14.0, M_PI / 2};  // map: facing +y
  const Pose2 odom_then{1.0, 0.0, 0.0};       // odom: facing +x
  // Since the save the base drove 0.4 m ahead and turned 0.1 rad left.
  const Pose2 odom_now{1.4, 0.0, 0.1};
  const std::vector<double> saved{estimate.x,  estimate.y,  estimate.yaw,
                                  odom_then.x, odom_then.y, odom_then.yaw};
  std::string why;
  const Pose2 start = RespawnStart(estimate, saved, odom_now, 5.0, &why);
  EXPECT_TRUE(why.empty()) << why;
  EXPECT_NEAR(start.x, 3.0, 1e-9);  // 0.4 m ahead in the map is +y
  EXPECT_NEAR(start.y, 14.4, 1e-9);
  EXPECT_NEAR(start.yaw, M_PI / 2 + 0.1, 1e-9);
  // Not moved: the estimate itself.
  const Pose2 still = RespawnStart(estimate, saved, odom_then, 5.0, &why);
  EXPECT_NEAR(still.y, 14.0, 1e-9);
}

TEST(RespawnStart, AnyOtherInitialPoseOrAnOdometryRestartStartsAtTheInitialPose) {
  using stand_in_line::Pose2;
  const Pose2 estimate{3.0, 14.0, 0.0};
  const std::vector<double> saved{3.0, 14.0, 0.0, 1.0, 0.0, 0.0};
  std::string why;
  // Nothing saved: no message, the initial pose.
  Pose2 start = RespawnStart(estimate, {}, Pose2{9.0, 9.0, 0.0}, 5.0, &why);
  EXPECT_TRUE(why.empty());
  EXPECT_EQ(start.x, 3.0);
  // Someone set ~initial_pose since (a relaunch, by hand): the saved odometry is not its own.
  start = RespawnStart(Pose2{5.0, 2.0, 0.0}, saved, Pose2{1.2, 0.0, 0.0}, 5.0, &why);
  EXPECT_EQ(start.x, 5.0);
  EXPECT_NE(why.find("another ~initial_pose"), std::string::npos) << why;
  // The odometry restarted (back at its origin, 1 m from where it was) with a 0.5 m bound.
  start = RespawnStart(estimate, saved, Pose2{0.0, 0.0, 0.0}, 0.5, &why);
  EXPECT_EQ(start.x, 3.0);
  EXPECT_NE(why.find("restarted"), std::string::npos) << why;
  // Malformed: five numbers, or a NaN.
  start = RespawnStart(estimate, {3.0, 14.0, 0.0, 1.0, 0.0}, Pose2{1.2, 0.0, 0.0}, 5.0, &why);
  EXPECT_EQ(start.x, 3.0);
  EXPECT_NE(why.find("6 finite numbers"), std::string::npos) << why;
  start = RespawnStart(estimate, {3.0, 14.0, 0.0, kNan, 0.0, 0.0}, Pose2{1.2, 0.0, 0.0}, 5.0, &why);
  EXPECT_EQ(start.x, 3.0);
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace stand_in_line_ros
