// Bad messages at the running nodes (issue: no message can crash a node): a table of them per
// topic, each followed by a check that the node is up and still does its job — stereo_vision
// still publishes people for a valid pair after each bad joint_states (a NaN tilt once crashed it
// in the distance map), navigation's estimate stays finite and in place after bad odometry and
// initialposes and a goal is still reached, and a guard whose laser sends empty or all-NaN scans
// stops the base as for a silent laser and moves again on a valid scan. Nodes given
// out-of-range parameters stop with one FATAL line naming the parameter. Run by
// test/ros/bad_inputs.test; every wait is on a message or on sim time, bounded by wall time.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <opencv2/imgcodecs.hpp>

#include "rostest_util.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line_msgs/PersonArray.h"

namespace stand_in_line_ros {
namespace {

using testing::NodeAlive;
using testing::SpinUntil;

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const std::string kSample = std::string(SIL_SOURCE_DIR) + "/data/samples/two_people";

// Waits until `seconds` of sim time have passed (bounded by `wall` seconds of wall time).
bool SimWait(double seconds, double wall = 60.0) {
  const ros::Time end = ros::Time::now() + ros::Duration(seconds);
  return SpinUntil([&] { return ros::Time::now() >= end; }, wall);
}

// The lines of `node`'s log files (output="log") in the run's log folder.
std::string NodeLog(const std::string& node) {
  std::string run_id;
  ros::param::get("/run_id", run_id);
  const char* log_dir = std::getenv("ROS_LOG_DIR");
  const std::string dir = log_dir != nullptr ? std::string(log_dir) : RosHome() + "/log/" + run_id;
  std::string lines;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().filename().string().rfind(node + "-", 0) != 0) continue;
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line);) lines += line + "\n";
  }
  return lines;
}

TEST(BadParameters, OutOfRangeParametersStopTheNodeWithOneFatalLineNamingThem) {
  struct Case {
    std::string node, param;
  };
  for (const Case& c :
       {Case{"base_control_bad_timeout", "cmd_timeout_s"}, Case{"navigation_bad_sonars", "sonars"},
        Case{"stereo_vision_bad_config", "config"},
        Case{"navigation_bad_option", "planner/inflaton_margin_m"},
        Case{"pan_tilt_two_configs", "config"},
        Case{"stereo_vision_bad_transport", "image_transport"},
        Case{"stereo_vision_bad_pose", "pose_from_tf"}}) {
    EXPECT_TRUE(SpinUntil([&] { return !NodeAlive("/" + c.node); }, 30.0)) << c.node << " is up";
    std::string log;
    SpinUntil(
        [&] {
          log = NodeLog(c.node);
          return log.find("FATAL") != std::string::npos;
        },
        10.0);
    size_t fatal = 0;
    for (size_t at = log.find("FATAL"); at != std::string::npos; at = log.find("FATAL", at + 1)) {
      ++fatal;
    }
    EXPECT_EQ(fatal, 1U) << c.node << ":\n" << log;
    EXPECT_NE(log.find("/" + c.node + "/" + c.param), std::string::npos) << log;
  }
}

class StereoVisionInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    left_pub_ = nh_.advertise<sensor_msgs::Image>("vision/left/image_rect", 2);
    right_pub_ = nh_.advertise<sensor_msgs::Image>("vision/right/image_rect", 2);
    left_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("vision/left/camera_info", 2);
    right_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("vision/right/camera_info", 2);
    joints_pub_ = nh_.advertise<sensor_msgs::JointState>("vision/joint_states", 10);
    people_sub_ = nh_.subscribe<stand_in_line_msgs::PersonArray>(
        "vision/people", 10,
        [this](const stand_in_line_msgs::PersonArrayConstPtr& p) { people_.push_back(*p); });
    std_msgs::Header h;
    h.frame_id = "camera_left";
    left_ = ToRos(cv::imread(kSample + "/left.png", cv::IMREAD_GRAYSCALE), h);
    left_info_ = ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/left.yaml"), h);
    h.frame_id = "camera_right";
    right_ = ToRos(cv::imread(kSample + "/right.png", cv::IMREAD_GRAYSCALE), h);
    right_info_ = ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/right.yaml"), h);
    ASSERT_TRUE(SpinUntil(
        [this] {
          return left_pub_.getNumSubscribers() > 0 && right_pub_.getNumSubscribers() > 0 &&
                 left_info_pub_.getNumSubscribers() > 0 &&
                 right_info_pub_.getNumSubscribers() > 0 && joints_pub_.getNumSubscribers() > 0 &&
                 people_sub_.getNumPublishers() > 0;
        },
        60.0))
        << "stereo_vision did not connect";
  }

  // The sample pair, stamped uniquely; true when its people come.
  bool Detects() {
    const ros::Time stamp(100.0 + ++pairs_);
    sensor_msgs::Image l = left_, r = right_;
    sensor_msgs::CameraInfo li = left_info_, ri = right_info_;
    l.header.stamp = r.header.stamp = li.header.stamp = ri.header.stamp = stamp;
    left_info_pub_.publish(li);
    right_info_pub_.publish(ri);
    left_pub_.publish(l);
    right_pub_.publish(r);
    return SpinUntil(
        [&] {
          for (const auto& p : people_) {
            if (p.header.stamp == stamp) return true;
          }
          return false;
        },
        60.0);
  }

  void Joints(const std::vector<std::string>& names, const std::vector<double>& positions) {
    sensor_msgs::JointState j;
    j.header.stamp = ros::Time::now();
    j.name = names;
    j.position = positions;
    joints_pub_.publish(j);
  }

  ros::NodeHandle nh_;
  ros::Publisher left_pub_, right_pub_, left_info_pub_, right_info_pub_, joints_pub_;
  ros::Subscriber people_sub_;
  sensor_msgs::Image left_, right_;
  sensor_msgs::CameraInfo left_info_, right_info_;
  std::vector<stand_in_line_msgs::PersonArray> people_;
  int pairs_ = 0;
};

TEST_F(StereoVisionInputs, BadJointStatesAreDroppedAndPeopleStillCome) {
  ASSERT_TRUE(Detects()) << "no people for the sample pair before any bad message";
  const std::vector<std::string> head = {"pan_joint", "tilt_joint"};
  struct Case {
    const char* what;
    std::vector<std::string> names;
    std::vector<double> positions;
  };
  const std::vector<Case> cases = {
      {"tilt NaN", head, {0.0, kNan}},
      {"pan NaN", head, {kNan, 0.0}},
      {"pan inf", head, {kInf, 0.0}},
      {"tilt -inf", head, {0.0, -kInf}},
      {"tilt +90 deg", head, {0.0, M_PI / 2}},
      {"tilt -90 deg", head, {0.0, -M_PI / 2}},
      {"pan 1e300", head, {1e300, 0.0}},
      {"one position for two names", head, {0.1}},
      {"no positions", head, {}},
  };
  for (const Case& c : cases) {
    Joints(c.names, c.positions);
    EXPECT_TRUE(Detects()) << "no people after joint_states with " << c.what;
  }
  // A valid tilt is still taken (the head looking down 0.3 rad sees the pair differently, but
  // the node publishes).
  Joints(head, {0.0, 0.3});
  EXPECT_TRUE(Detects());
  Joints(head, {0.0, 0.0});
  EXPECT_TRUE(Detects());
  EXPECT_TRUE(NodeAlive("/vision/stereo_vision"));
}

class NavigationInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    initial_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("initialpose", 10);
    pose_sub_ = nh_.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
        "amcl_pose", 10,
        [this](const geometry_msgs::PoseWithCovarianceStampedConstPtr& m) { pose_ = *m; });
    map_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
        "map", 1, [this](const nav_msgs::OccupancyGridConstPtr& m) { map_ = *m; });
    ASSERT_TRUE(SpinUntil(
        [this] {
          return pose_ && map_ && odom_pub_.getNumSubscribers() > 0 &&
                 initial_pub_.getNumSubscribers() > 0;
        },
        60.0));
  }

  // A fresh estimate (one published after now), finite and within 0.5 m of (x, y).
  void ExpectEstimateNear(double x, double y, const std::string& after) {
    pose_.reset();
    ASSERT_TRUE(SpinUntil([this] { return pose_.has_value(); }, 30.0)) << "no amcl_pose";
    const auto& p = pose_->pose.pose.position;
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y)) << "after " << after;
    EXPECT_LT(std::hypot(p.x - x, p.y - y), 0.5)
        << "after " << after << ": (" << p.x << ", " << p.y << ")";
  }

  ros::NodeHandle nh_;
  ros::Publisher odom_pub_, initial_pub_;
  ros::Subscriber pose_sub_, map_sub_;
  std::optional<geometry_msgs::PoseWithCovarianceStamped> pose_;
  std::optional<nav_msgs::OccupancyGrid> map_;
};

TEST_F(NavigationInputs, BadOdometryAndInitialPosesLeaveTheEstimateAndAGoalIsStillReached) {
  const double x0 = pose_->pose.pose.position.x, y0 = pose_->pose.pose.position.y;
  struct Odom {
    const char* what;
    double x, y, qz, qw;
  };
  const std::vector<Odom> odometry = {
      {"x = 1e300", 1e300, 6.2, 0.0, 1.0},      {"y = -1e300", 31.0, -1e300, 0.0, 1.0},
      {"x NaN", kNan, 6.2, 0.0, 1.0},           {"y inf", 31.0, kInf, 0.0, 1.0},
      {"a 5 m jump", 36.0, 6.2, 0.0, 1.0},      {"quaternion NaN", 31.0, 6.2, kNan, kNan},
      {"quaternion zero", 31.0, 6.2, 0.0, 0.0}, {"a half turn at once", 31.0, 6.2, 1.0, 0.0},
  };
  for (const Odom& o : odometry) {
    nav_msgs::Odometry m;
    m.header.stamp = ros::Time::now();
    m.header.frame_id = "odom";
    m.child_frame_id = "base_link";
    m.pose.pose.position.x = o.x;
    m.pose.pose.position.y = o.y;
    m.pose.pose.orientation.z = o.qz;
    m.pose.pose.orientation.w = o.qw;
    odom_pub_.publish(m);
    ExpectEstimateNear(x0, y0, std::string("odometry with ") + o.what);
  }
  // A wall cell of the map, for an initialpose inside it.
  double wall_x = 0, wall_y = 0;
  bool found = false;
  for (size_t k = 0; k < map_->data.size() && !found; ++k) {
    if (map_->data[k] == 100) {
      wall_x = map_->info.origin.position.x +
               (static_cast<double>(k % map_->info.width) + 0.5) * map_->info.resolution;
      wall_y = map_->info.origin.position.y +
               (static_cast<double>(k / map_->info.width) + 0.5) * map_->info.resolution;
      found = true;
    }
  }
  ASSERT_TRUE(found) << "the map has no wall";
  struct Initial {
    const char* what;
    double x, y, variance;
    std::string frame;
  };
  const std::vector<Initial> initial = {
      {"x NaN", kNan, 6.2, 0.1, "map"},
      {"at (1e6, 1e6)", 1e6, 1e6, 0.1, "map"},
      {"inside a wall", wall_x, wall_y, 0.1, "map"},
      {"covariance 1e300", 33.0, 6.2, 1e300, "map"},
      {"covariance NaN", 33.0, 6.2, kNan, "map"},
      {"covariance -1", 33.0, 6.2, -1.0, "map"},
      {"covariance 101 m^2", 33.0, 6.2, 101.0, "map"},
      {"frame odom", 33.0, 6.2, 0.1, "odom"},
  };
  for (const Initial& i : initial) {
    geometry_msgs::PoseWithCovarianceStamped m;
    m.header.stamp = ros::Time::now();
    m.header.frame_id = i.frame;
    m.pose.pose.position.x = i.x;
    m.pose.pose.position.y = i.y;
    m.pose.pose.orientation.w = 1.0;
    m.pose.covariance[0] = m.pose.covariance[7] = i.variance;
    m.pose.covariance[35] = 0.05;
    initial_pub_.publish(m);
    ExpectEstimateNear(x0, y0, std::string("initialpose ") + i.what);
  }
  // Still navigates: a goal 1 m ahead is planned and reached.
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0)));
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.header.stamp = ros::Time::now();
  goal.target_pose.pose.position.x = x0 + 1.0;
  goal.target_pose.pose.position.y = y0;
  goal.target_pose.pose.orientation.w = 1.0;
  client.sendGoal(goal);
  ASSERT_TRUE(client.waitForResult(ros::Duration(60.0))) << "no result in 60 s of sim time";
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.getState().toString() << ": " << client.getState().getText();
  EXPECT_TRUE(NodeAlive("/navigation"));
}

// The second guard (ns guard, no sonar): a clear laser lets a forward request through; empty or
// all-NaN scans make the laser stale, which stops the base; a valid scan moves it again.
TEST(BaseControlInputs, EmptyOrNanScansAreStaleAndStopTheBase) {
  ros::NodeHandle nh;
  ros::Publisher cmd_pub = nh.advertise<geometry_msgs::Twist>("guard/cmd_vel", 10);
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("guard/scan", 10);
  std::optional<geometry_msgs::Twist> out;
  ros::Subscriber out_sub = nh.subscribe<geometry_msgs::Twist>(
      "guard/base/cmd_vel", 10, [&](const geometry_msgs::TwistConstPtr& t) { out = *t; });
  ASSERT_TRUE(SpinUntil(
      [&] {
        return cmd_pub.getNumSubscribers() > 0 && scan_pub.getNumSubscribers() > 0 &&
               out_sub.getNumPublishers() > 0;
      },
      60.0));
  enum class Kind { kClear, kEmpty, kNan };
  Kind kind = Kind::kClear;
  // 10 Hz of sim time: a forward request and a scan of the current kind.
  ros::Timer timer = nh.createTimer(ros::Duration(0.1), [&](const ros::TimerEvent&) {
    geometry_msgs::Twist forward;
    forward.linear.x = 0.1;
    cmd_pub.publish(forward);
    sensor_msgs::LaserScan s;
    s.header.stamp = ros::Time::now();
    s.header.frame_id = "base_link";
    s.angle_min = -1.5F;
    s.angle_increment = 0.01F;
    s.angle_max = 1.5F;
    s.range_min = 0.05F;
    s.range_max = 8.0F;
    if (kind == Kind::kClear) s.ranges.assign(301, std::numeric_limits<float>::infinity());
    if (kind == Kind::kNan) s.ranges.assign(301, std::numeric_limits<float>::quiet_NaN());
    scan_pub.publish(s);
  });
  // Moving: the last guarded command goes forward. Stopped: it stays zero for 1 s of sim time.
  const auto moving = [&] {
    out.reset();
    return SpinUntil([&] { return out && out->linear.x > 0.05; }, 30.0);
  };
  const auto stopped = [&] {
    if (!SpinUntil([&] { return out && out->linear.x == 0.0; }, 30.0)) return false;
    const ros::Time end = ros::Time::now() + ros::Duration(1.0);
    bool still = true;
    SpinUntil(
        [&] {
          still &= out->linear.x == 0.0;
          return !still || ros::Time::now() >= end;
        },
        30.0);
    return still;
  };
  ASSERT_TRUE(moving()) << "a clear laser does not let the request through";
  kind = Kind::kEmpty;
  EXPECT_TRUE(stopped()) << "empty scans read as a clear view";
  kind = Kind::kClear;
  EXPECT_TRUE(moving()) << "no motion after valid scans returned";
  kind = Kind::kNan;
  EXPECT_TRUE(stopped()) << "all-NaN scans read as a clear view";
  kind = Kind::kClear;
  EXPECT_TRUE(moving()) << "no motion after valid scans returned";
  EXPECT_TRUE(SimWait(0.5));
  EXPECT_TRUE(NodeAlive("/guard/base_control"));
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bad_inputs_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
