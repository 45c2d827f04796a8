// Node-interface test of sim: /clock advances, odometry, laser, the sonar ring, bump
// and the stereo pair come on their topics in the URDF's frames, base/cmd_vel moves the base, a
// non-finite Twist is logged and ignored, and a scenario with a misspelled key stops the node
// with one logged line. Run by test/ros/sim.test (the empty foyer: the robot at (31.0, 6.2),
// facing east, nothing within 4 m ahead).

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>

#include "rostest_util.h"
#include "stand_in_line_msgs/LineState.h"
#include "stand_in_line_msgs/ServersFree.h"

namespace stand_in_line_ros {
namespace {

using testing::SpinUntil;

constexpr char kNode[] = "/sim";

class SimTest : public ::testing::Test {
 protected:
  SimTest() : log_(nh_) {
    clock_sub_ = nh_.subscribe<rosgraph_msgs::Clock>(
        "/clock", 10, [this](const rosgraph_msgs::ClockConstPtr& m) { clock_ = *m; });
    odom_sub_ = nh_.subscribe<nav_msgs::Odometry>(
        "odom", 10, [this](const nav_msgs::OdometryConstPtr& m) { odom_ = *m; });
    scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
        "scan", 10, [this](const sensor_msgs::LaserScanConstPtr& m) { scan_ = *m; });
    bump_sub_ = nh_.subscribe<std_msgs::Bool>(
        "bump", 10, [this](const std_msgs::BoolConstPtr& m) { bump_ = *m; });
    for (int i = 0; i < 24; ++i) {
      sonar_subs_.push_back(nh_.subscribe<sensor_msgs::Range>(
          "sonar/" + std::to_string(i), 10,
          [this, i](const sensor_msgs::RangeConstPtr& m) { sonar_[i] = *m; }));
    }
    left_sub_ = nh_.subscribe<sensor_msgs::Image>(
        "stereo/left/image_rect", 2, [this](const sensor_msgs::ImageConstPtr& m) { left_ = *m; });
    info_sub_ = nh_.subscribe<sensor_msgs::CameraInfo>(
        "stereo/right/camera_info", 2,
        [this](const sensor_msgs::CameraInfoConstPtr& m) { right_info_ = *m; });
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("base/cmd_vel", 10);
  }

  // Publishes `twist` at 10 Hz of sim time for `duration` [s] of sim time.
  void Drive(double v, double w, double duration) {
    geometry_msgs::Twist twist;
    twist.linear.x = v;
    twist.angular.z = w;
    const ros::Time end = ros::Time::now() + ros::Duration(duration);
    while (ros::ok() && ros::Time::now() < end) {
      cmd_pub_.publish(twist);
      SpinUntil([] { return false; }, 0.05);
    }
  }

  ros::NodeHandle nh_;
  testing::LogRecorder log_;
  std::optional<rosgraph_msgs::Clock> clock_;
  std::optional<nav_msgs::Odometry> odom_;
  std::optional<sensor_msgs::LaserScan> scan_;
  std::optional<std_msgs::Bool> bump_;
  std::map<int, sensor_msgs::Range> sonar_;
  std::optional<sensor_msgs::Image> left_;
  std::optional<sensor_msgs::CameraInfo> right_info_;
  ros::Subscriber clock_sub_, odom_sub_, scan_sub_, bump_sub_, left_sub_, info_sub_;
  std::vector<ros::Subscriber> sonar_subs_;
  ros::Publisher cmd_pub_;
};

TEST_F(SimTest, PublishesClockAndSensors) {
  ASSERT_TRUE(SpinUntil(
      [this] {
        return clock_ && odom_ && scan_ && bump_ && sonar_.size() == 24u && left_ && right_info_;
      },
      30.0))
      << "clock " << clock_.has_value() << " odom " << odom_.has_value() << " scan "
      << scan_.has_value() << " bump " << bump_.has_value() << " sonars " << sonar_.size()
      << " left " << left_.has_value() << " camera_info " << right_info_.has_value();
  const ros::Time t0 = clock_->clock;
  ASSERT_TRUE(SpinUntil([&] { return clock_->clock.toSec() > t0.toSec() + 1.0; }, 10.0))
      << "/clock does not advance";

  EXPECT_EQ(odom_->header.frame_id, "odom");
  EXPECT_EQ(odom_->child_frame_id, "base_link");
  EXPECT_NEAR(odom_->pose.pose.position.x, 31.0, 0.05);  // odometry starts at the start pose
  EXPECT_NEAR(odom_->pose.pose.position.y, 6.2, 0.05);

  // The URDF's laser strip: 61 beams over 30 deg; the foyer east of the robot is empty to 4 m.
  EXPECT_EQ(scan_->header.frame_id, "laser");
  EXPECT_EQ(scan_->ranges.size(), 61u);
  EXPECT_NEAR(scan_->angle_max - scan_->angle_min, 30.0 * M_PI / 180.0, 1e-4);
  EXPECT_FALSE(std::isfinite(scan_->ranges[30])) << scan_->ranges[30];

  for (const auto& [i, range] : sonar_) {
    EXPECT_EQ(range.header.frame_id, "sonar_" + std::to_string(i));
    EXPECT_EQ(range.radiation_type, sensor_msgs::Range::ULTRASOUND);
    EXPECT_GT(range.range, 0.0F);
    EXPECT_LE(range.range, range.max_range);
  }
  // The north wall is 0.8 m from the base's centre: some sonar facing north hears it.
  double nearest = 1e9;
  for (const auto& [i, range] : sonar_) nearest = std::min(nearest, double{range.range});
  EXPECT_LT(nearest, 1.0);
  EXPECT_FALSE(bump_->data);

  EXPECT_EQ(left_->encoding, "mono8");
  EXPECT_EQ(left_->width, 320u);
  EXPECT_EQ(left_->height, 240u);
  EXPECT_EQ(left_->header.frame_id, "camera_left_optical");
  EXPECT_LT(right_info_->P[3], 0.0);  // Tx = -fx * baseline
}

// The simulator's health (ros/diagnostics.h): the real-time factor it achieves, against the 2
// this test asks for, on /diagnostics.
TEST_F(SimTest, ReportsTheAchievedRealTimeFactor) {
  std::optional<diagnostic_msgs::DiagnosticStatus> status;
  ros::Subscriber sub = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [&status](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        for (const auto& s : array->status) {
          if (s.name == "sim: simulation" && s.message != "starting") status = s;
        }
      });
  ASSERT_TRUE(SpinUntil([&] { return status.has_value(); }, 30.0)) << "no sim: simulation status";
  EXPECT_EQ(status->hardware_id, "simulator");
  std::map<std::string, std::string> values;
  for (const auto& kv : status->values) values[kv.key] = kv.value;
  ASSERT_EQ(values.count("real-time factor achieved"), 1u);
  EXPECT_GT(std::stod(values["real-time factor achieved"]), 0.1);
  EXPECT_LT(std::stod(values["real-time factor achieved"]), 5.0);  // paced, not free-running
  EXPECT_EQ(std::stod(values["real-time factor asked (0: as fast as possible)"]), 2.0);
}

TEST_F(SimTest, BaseMovesOnCmdVelAndIgnoresNan) {
  ASSERT_TRUE(SpinUntil([this] { return odom_ && cmd_pub_.getNumSubscribers() > 0; }, 30.0));
  const double x0 = odom_->pose.pose.position.x;
  const double var0 = odom_->pose.covariance[0];
  Drive(0.15, 0.0, 3.0);
  // ~0.45 m less the acceleration ramp (0.5 m/s^2: 0.02 m) and odometry noise.
  EXPECT_GT(odom_->pose.pose.position.x - x0, 0.3);
  EXPECT_LT(odom_->pose.pose.position.x - x0, 0.55);
  // The pose covariance grows with the distance (along x here: k^2 * d, k = 2 %/sqrt(m)).
  const double dvar = odom_->pose.covariance[0] - var0;
  EXPECT_GT(dvar, 0.5 * 0.02 * 0.02 * 0.3);
  EXPECT_LT(dvar, 2.0 * 0.02 * 0.02 * 0.55);
  EXPECT_EQ(odom_->pose.covariance[6 * 2 + 2], 1e-9);

  geometry_msgs::Twist bad;
  bad.linear.x = std::numeric_limits<double>::quiet_NaN();
  cmd_pub_.publish(bad);
  EXPECT_TRUE(SpinUntil(
      [this] { return log_.Count(kNode, rosgraph_msgs::Log::ERROR, "not finite") > 0; }, 10.0))
      << "no error for the NaN Twist";
  EXPECT_TRUE(testing::NodeAlive(kNode));
  // Without commands the base stops within the command timeout.
  SpinUntil([] { return false; }, 1.5);
  const double x1 = odom_->pose.pose.position.x;
  SpinUntil([] { return false; }, 1.0);
  EXPECT_NEAR(odom_->pose.pose.position.x, x1, 0.01);
  EXPECT_TRUE(std::isfinite(odom_->pose.pose.position.x));
}

// The head looking down at the cup holder (URDF tilt 0.82 rad) brings the holder view; stereo
// images stop while stereo/enable is false and come back when it is true.
TEST_F(SimTest, HolderViewWhenLookingDownAndStereoEnable) {
  std::optional<sensor_msgs::Image> holder;
  auto holder_sub = nh_.subscribe<sensor_msgs::Image>(
      "cup_holder/image_raw", 2, [&](const sensor_msgs::ImageConstPtr& m) { holder = *m; });
  auto joints_pub = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  auto enable_pub = nh_.advertise<std_msgs::Bool>("stereo/enable", 1, true);
  ASSERT_TRUE(SpinUntil([&] { return joints_pub.getNumSubscribers() > 0 && left_; }, 30.0));
  // Level head: no holder view within two camera periods (1.6 s of sim time).
  const ros::Time level = ros::Time::now();
  while (ros::Time::now() < level + ros::Duration(1.6)) SpinUntil([] { return false; }, 0.05);
  EXPECT_FALSE(holder.has_value());

  sensor_msgs::JointState down;
  down.name = {"pan_joint", "tilt_joint"};
  down.position = {0.0, 0.82};
  joints_pub.publish(down);
  ASSERT_TRUE(SpinUntil([&] { return holder.has_value(); }, 10.0)) << "no cup-holder view";
  EXPECT_EQ(holder->encoding, "mono8");
  EXPECT_GT(holder->width, 0u);  // the part of the left image around the holder
  EXPECT_GT(holder->height, 0u);
  EXPECT_LE(holder->width, 320u);

  std_msgs::Bool off;
  off.data = false;
  enable_pub.publish(off);
  SpinUntil([] { return false; }, 1.0);  // let a frame in flight arrive
  left_.reset();
  const ros::Time t = ros::Time::now();
  while (ros::Time::now() < t + ros::Duration(2.0)) SpinUntil([] { return false; }, 0.05);
  EXPECT_FALSE(left_.has_value()) << "stereo rendered while disabled";
  std_msgs::Bool on;
  on.data = true;
  enable_pub.publish(on);
  EXPECT_TRUE(SpinUntil([&] { return left_.has_value(); }, 10.0));
  down.position = {0.0, 0.0};
  joints_pub.publish(down);
}

// The person asked "are you in line?" answers on speech/answer after speaking time and the
// answer delay (config/sim.yaml: 2.5 words/s, 1.5 s); a person in line says yes. (A second sim,
// in namespace ask, with its own clock topic: the answer comes in its sim time.)
TEST_F(SimTest, ThePersonAskedAnswers) {
  std::optional<std::string> answer;
  auto answer_sub = nh_.subscribe<std_msgs::String>(
      "/ask/speech/answer", 2, [&](const std_msgs::StringConstPtr& m) { answer = m->data; });
  auto say_pub = nh_.advertise<std_msgs::String>("/ask/speech/say", 1);
  ASSERT_TRUE(SpinUntil(
      [&] { return say_pub.getNumSubscribers() > 0 && answer_sub.getNumPublishers() > 0; }, 30.0));
  std_msgs::String say;
  say.data = "Excuse me, are you in line?";
  say_pub.publish(say);
  // 5 words (2 s) + 1.5 s of sim time at 2x real time: ~2 s of wall time.
  ASSERT_TRUE(SpinUntil([&] { return answer.has_value(); }, 15.0)) << "no answer";
  EXPECT_EQ(*answer, "yes");
}

// A line that feeds two tills (a third sim, in namespace feeds): servers_free names its post and
// both tills; a line_state that puts the robot in that line with people ahead of it and asks
// for a till is refused with a warning, and the till stays as it was.
TEST_F(SimTest, ServersFreeAndNoTillWithPeopleAhead) {
  std::optional<stand_in_line_msgs::ServersFree> free;
  auto free_sub = nh_.subscribe<stand_in_line_msgs::ServersFree>(
      "/feeds/servers_free", 5,
      [&](const stand_in_line_msgs::ServersFreeConstPtr& m) { free = *m; });
  auto line_pub = nh_.advertise<stand_in_line_msgs::LineState>("/feeds/line_state", 1);
  ASSERT_TRUE(SpinUntil([&] { return free.has_value() && line_pub.getNumSubscribers() > 0; }, 30.0))
      << "no servers_free from /feeds/sim";
  EXPECT_EQ(free->header.frame_id, "map");
  ASSERT_EQ(free->lines.size(), 1U);
  EXPECT_DOUBLE_EQ(free->lines[0].service.x, 33.4);  // feeds.yaml's post
  ASSERT_EQ(free->lines[0].servers.size(), 2U);
  EXPECT_DOUBLE_EQ(free->lines[0].servers[1].y, 2.5);  // kiosk2
  ASSERT_EQ(free->lines[0].free.size(), 2U);
  stand_in_line_msgs::LineState state;
  state.robot_place = 3;
  state.robot_server = 1;
  line_pub.publish(state);
  ASSERT_TRUE(SpinUntil(
      [&] {
        return log_.Count("/feeds/sim_feeds", rosgraph_msgs::Log::WARN, "people still ahead") > 0;
      },
      15.0))
      << "no warning for a till asked for with people ahead";
  EXPECT_EQ(log_.Count("/feeds/sim_feeds", rosgraph_msgs::Log::INFO, "leaves the head"), 0);
}

// The same binary with a scenario that has a misspelled key exits non-zero after one FATAL line
// naming the key.
TEST_F(SimTest, UnknownScenarioKeyStopsTheNode) {
  std::string bad;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("bad_scenario", bad));
  // The node's binary sits beside this test's (catkin's devel/lib/stand_in_line).
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  const std::string sim = (self.parent_path() / "sim").string();
  const std::string command =
      sim + " __name:=sim_bad __ns:=/bad _scenario:=" + bad + " 2>&1 < /dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[512];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_NE(WEXITSTATUS(status), 0) << output;
  int fatal = 0;
  for (size_t at = output.find("FATAL"); at != std::string::npos;
       at = output.find("FATAL", at + 1)) {
    ++fatal;
  }
  EXPECT_EQ(fatal, 1) << output;
  EXPECT_NE(output.find("people_in_lin"), std::string::npos) << output;
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
