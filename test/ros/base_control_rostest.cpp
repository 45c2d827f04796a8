// Node-interface test of base_control: a request over the speed limits comes out
// clipped on base/cmd_vel, a return close ahead stops the translation (base/blocked), a request
// that stops coming times out to a stop, and a scan with NaN ranges is logged and the node stays
// up; given the map (latched on map) and map -> base_link, a return on the map's wall keeps the
// walls' 5 cm, not people's 0.15 m. Run by test/ros/base_control.test; config/navigation.yaml:
// max_v 0.20 m/s, max_w 0.8 rad/s, radius 0.305 m, clearance 0.15 m. The laser sits 0.30 m ahead of
// base_link (urdf/xavier.urdf).

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "rostest_util.h"

namespace stand_in_line_ros {
namespace {

using testing::SpinUntil;

constexpr char kNode[] = "/base_control";

class BaseControlTest : public ::testing::Test {
 protected:
  BaseControlTest() : log_(nh_) {
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    for (int i = 0; i < 24; ++i) {
      sonar_pubs_.push_back(nh_.advertise<sensor_msgs::Range>("sonar/" + std::to_string(i), 10));
    }
    out_sub_ = nh_.subscribe<geometry_msgs::Twist>(
        "base/cmd_vel", 10, [this](const geometry_msgs::TwistConstPtr& m) { out_ = *m; });
    blocked_sub_ = nh_.subscribe<std_msgs::Bool>(
        "base/blocked", 10, [this](const std_msgs::BoolConstPtr& m) { blocked_ = m->data; });
    // The sensors at 20 Hz: the laser's centre beam reads scan_range_ (inf: nothing), the sonar
    // ring hears nothing.
    timer_ = nh_.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
      sensor_msgs::LaserScan scan;
      scan.header.stamp = ros::Time::now();
      scan.header.frame_id = "laser";
      scan.angle_min = static_cast<float>(-15.0 * M_PI / 180.0);
      scan.angle_increment = static_cast<float>(0.5 * M_PI / 180.0);
      scan.angle_max = -scan.angle_min;
      scan.range_max = 4.0F;
      scan.ranges.assign(61, std::numeric_limits<float>::infinity());
      for (int k = 28; k <= 32; ++k) scan.ranges[k] = scan_range_;
      if (nan_) scan.ranges[10] = std::numeric_limits<float>::quiet_NaN();
      scan_pub_.publish(scan);
      for (int i = 0; i < 24; ++i) {
        sensor_msgs::Range r;
        r.header.stamp = scan.header.stamp;
        r.header.frame_id = "sonar_" + std::to_string(i);
        r.radiation_type = sensor_msgs::Range::ULTRASOUND;
        r.max_range = 6.5F;
        r.range = 6.5F;
        sonar_pubs_[i].publish(r);
      }
      if (command_) cmd_pub_.publish(*command_);
    });
  }

  void Request(double v, double w) {
    geometry_msgs::Twist t;
    t.linear.x = v;
    t.angular.z = w;
    command_ = t;
  }
  bool OutputIs(double v, double w, double timeout) {
    return SpinUntil(
        [&] {
          return out_ && std::abs(out_->linear.x - v) < 1e-9 &&
                 std::abs(out_->angular.z - w) < 1e-9;
        },
        timeout);
  }

  ros::NodeHandle nh_;
  testing::LogRecorder log_;
  ros::Publisher scan_pub_, cmd_pub_;
  std::vector<ros::Publisher> sonar_pubs_;
  ros::Subscriber out_sub_, blocked_sub_;
  ros::WallTimer timer_;
  std::optional<geometry_msgs::Twist> command_;
  float scan_range_ = std::numeric_limits<float>::infinity();
  bool nan_ = false;
  std::optional<geometry_msgs::Twist> out_;
  std::optional<bool> blocked_;
};

TEST_F(BaseControlTest, ClipsStopsForAnObstacleAndTimesOut) {
  ASSERT_TRUE(log_.WaitConnected(20.0));
  Request(1.0, 3.0);  // five times the speed limit, over four times the turn limit
  // 0.7: base_control/max_w as the launch file sets it over navigation.yaml's 0.8.
  EXPECT_TRUE(OutputIs(0.20, 0.7, 20.0))
      << "base/cmd_vel " << (out_ ? out_->linear.x : NAN) << ", " << (out_ ? out_->angular.z : NAN);
  EXPECT_FALSE(blocked_.value_or(true));

  // Someone 0.35 m ahead of the laser: 0.345 m from the rim, within the slow-down ramp.
  Request(0.2, 0.0);
  scan_range_ = 0.35F;
  EXPECT_TRUE(SpinUntil([&] { return out_ && out_->linear.x > 0 && out_->linear.x < 0.2; }, 10.0))
      << "not slowed: " << (out_ ? out_->linear.x : NAN);
  // ... 0.1 m ahead of the laser (0.095 m from the rim, inside the 0.15 m clearance): stop.
  scan_range_ = 0.10F;
  EXPECT_TRUE(OutputIs(0.0, 0.0, 10.0)) << "not stopped: " << (out_ ? out_->linear.x : NAN);
  EXPECT_TRUE(SpinUntil([&] { return blocked_.value_or(false); }, 5.0));
  // The way clears: full speed again.
  scan_range_ = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(OutputIs(0.2, 0.0, 10.0));

  // The requests stop coming: after the 0.5 s timeout the base stops.
  command_.reset();
  EXPECT_TRUE(OutputIs(0.0, 0.0, 5.0));
}

TEST_F(BaseControlTest, NanScanIsLoggedAndTheNodeStaysUp) {
  ASSERT_TRUE(log_.WaitConnected(20.0));
  nan_ = true;
  Request(0.1, 0.0);
  EXPECT_TRUE(
      SpinUntil([&] { return log_.Count(kNode, rosgraph_msgs::Log::WARN, "NaN") > 0; }, 10.0))
      << "no warning for the NaN range";
  EXPECT_TRUE(testing::NodeAlive(kNode));
  // The other beams still count: the command goes through, and a return ahead still stops it.
  EXPECT_TRUE(OutputIs(0.1, 0.0, 10.0));
  scan_range_ = 0.10F;
  EXPECT_TRUE(OutputIs(0.0, 0.0, 10.0));
}

TEST_F(BaseControlTest, ItsLimitsAreTunedLiveAndABadValueIsRefused) {
  ASSERT_TRUE(log_.WaitConnected(20.0));
  // What the server shows at start is what the node loaded (base_control/max_w over the file).
  // (The server is made last in the node's constructor: wait for it.)
  double shown = 0;
  ASSERT_TRUE(
      SpinUntil([&] { return ros::param::get(std::string(kNode) + "/max_w", shown); }, 20.0));
  EXPECT_NEAR(shown, 0.7, 1e-9);
  EXPECT_EQ(testing::Reconfigure(kNode, "max_v", 0.12), std::optional<double>(0.12));
  Request(1.0, 0.0);
  EXPECT_TRUE(OutputIs(0.12, 0.0, 10.0)) << "base/cmd_vel " << (out_ ? out_->linear.x : NAN);
  // Below the slow-down ramp's creep speed (approach_v 0.05 m/s): BaseControlOptions::Validate
  // refuses it, the limit in use stays and the server says so.
  EXPECT_EQ(testing::Reconfigure(kNode, "max_v", 0.02), std::optional<double>(0.12));
  EXPECT_TRUE(SpinUntil(
      [&] { return log_.Count(kNode, rosgraph_msgs::Log::ERROR, "change refused") > 0; }, 10.0));
  EXPECT_TRUE(OutputIs(0.12, 0.0, 10.0));
  EXPECT_EQ(testing::Reconfigure(kNode, "max_v", 0.2), std::optional<double>(0.2));
  EXPECT_TRUE(OutputIs(0.2, 0.0, 10.0));
}

// Last (it leaves the map and its transform up): a return 0.135 m ahead of the rim stops the base
// (inside the 0.15 m clearance); once the map puts a wall there, and tf says where base_link is on
// it, the base creeps on (5 cm from the wall, less the stop margin, leaves room to move).
TEST_F(BaseControlTest, AReturnOnTheMapsWallKeepsTheWallsClearance) {
  ASSERT_TRUE(log_.WaitConnected(20.0));
  Request(0.2, 0.0);
  scan_range_ = 0.14F;  // 0.3 + 0.14 = 0.44 m ahead of base_link
  EXPECT_TRUE(OutputIs(0.0, 0.0, 10.0)) << "not stopped: " << (out_ ? out_->linear.x : NAN);
  // A 2 m x 2 m map round base_link with a wall across x in [0.45, 0.5].
  nav_msgs::OccupancyGrid map;
  map.header.frame_id = "map";
  map.header.stamp = ros::Time::now();
  map.info.resolution = 0.05F;
  map.info.width = 40;
  map.info.height = 40;
  map.info.origin.position.x = -1.0;
  map.info.origin.position.y = -1.0;
  map.info.origin.orientation.w = 1.0;
  map.data.assign(40 * 40, 0);
  for (int j = 0; j < 40; ++j) map.data[j * 40 + 29] = 100;
  ros::Publisher map_pub = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  map_pub.publish(map);
  tf2_ros::StaticTransformBroadcaster tf;
  geometry_msgs::TransformStamped at;
  at.header.stamp = ros::Time::now();
  at.header.frame_id = "map";
  at.child_frame_id = "base_link";
  at.transform.rotation.w = 1.0;
  tf.sendTransform(at);
  EXPECT_TRUE(SpinUntil([&] { return out_ && out_->linear.x > 0.0; }, 20.0))
      << "the map's wall still stops the base: " << (out_ ? out_->linear.x : NAN);
  EXPECT_LE(out_ ? out_->linear.x : 1.0, 0.05 + 1e-9);  // a creep, not full speed
  EXPECT_TRUE(SpinUntil(
      [&] { return log_.Count(kNode, rosgraph_msgs::Log::INFO, "map 40 x 40") > 0; }, 10.0));
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "base_control_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
