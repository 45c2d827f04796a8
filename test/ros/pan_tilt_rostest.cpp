// Node-interface test of pan_tilt: a command beyond the URDF's limits ends at the
// limit, reached at no more than the speed limit, on joint_states (test/ros/pan_tilt.test, wall
// time); under use_sim_time with a /clock coarser than the node's rate, one joint_states per
// stamp (test/ros/pan_tilt_sim_time.test, where this node publishes /clock).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "rostest_util.h"

namespace stand_in_line_ros {
namespace {

using testing::SpinUntil;

// urdf/xavier.urdf: pan_joint [-2.775, 2.775], tilt_joint [-0.541, 0.820]; config: 1 rad/s.
constexpr double kPanUpper = 2.775;
constexpr double kTiltLower = -0.541;
constexpr double kSpeed = 1.0;

TEST(PanTilt, CommandIsClampedToTheUrdfLimitsAndRateLimited) {
  ros::NodeHandle nh;
  std::vector<sensor_msgs::JointState> states;
  auto sub = nh.subscribe<sensor_msgs::JointState>(
      "joint_states", 100,
      [&](const sensor_msgs::JointState::ConstPtr& m) { states.push_back(*m); });
  auto pub = nh.advertise<sensor_msgs::JointState>("pan_tilt/command", 1);
  ASSERT_TRUE(SpinUntil([&] { return pub.getNumSubscribers() > 0 && !states.empty(); }, 30.0));
  ASSERT_EQ(states.back().name, (std::vector<std::string>{"pan_joint", "tilt_joint"}));
  EXPECT_DOUBLE_EQ(states.back().position[0], 0.0);

  sensor_msgs::JointState command;
  command.name = {"pan_joint", "tilt_joint"};
  command.position = {10.0, -5.0};  // both beyond the limits
  states.clear();
  pub.publish(command);
  ASSERT_TRUE(SpinUntil(
      [&] {
        return !states.empty() && states.back().position[0] == kPanUpper &&
               states.back().position[1] == kTiltLower;
      },
      20.0))
      << "the head did not reach the limits";
  // Never beyond the limits, never faster than the speed limit (5 % for stamp jitter).
  for (size_t i = 0; i < states.size(); ++i) {
    EXPECT_LE(states[i].position[0], kPanUpper);
    EXPECT_GE(states[i].position[1], kTiltLower);
    if (i == 0) continue;
    const double dt = (states[i].header.stamp - states[i - 1].header.stamp).toSec();
    ASSERT_GT(dt, 0.0);
    EXPECT_LE(std::abs(states[i].position[0] - states[i - 1].position[0]) / dt, kSpeed * 1.05);
    EXPECT_LE(std::abs(states[i].velocity[0]), kSpeed + 1e-9);
  }
  // 2.775 rad at 1 rad/s takes 2.8 s: the motion was spread over many steps.
  const double took = (states.back().header.stamp - states.front().header.stamp).toSec();
  EXPECT_GT(took, 2.5);
}

// pan_tilt_sim_time.test: this node owns /clock and steps it by 0.1 s (the sim's control
// period) while pan_tilt runs its 20 Hz timer. Every joint_states must carry a stamp of its own
// (robot_state_publisher turns a repeated stamp into repeated transforms: TF_REPEATED_DATA),
// a stamp that /clock has shown, and the head must still move at its speed.
TEST(PanTiltSimTime, OneJointStatesPerClockStep) {
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::Time::isSimTime()) << "run by pan_tilt_sim_time.test (use_sim_time)";
  std::vector<sensor_msgs::JointState> states;
  auto sub = nh.subscribe<sensor_msgs::JointState>(
      "joint_states", 1000,
      [&](const sensor_msgs::JointState::ConstPtr& m) { states.push_back(*m); });
  auto clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  auto command_pub = nh.advertise<sensor_msgs::JointState>("pan_tilt/command", 1);
  constexpr double kStep = 0.1;  // [s] of sim time per /clock message
  std::vector<ros::Time> ticks;
  double t = 0.0;
  // Steps /clock once every 20 ms of wall time (5x real time) and spins.
  auto tick = [&] {
    t += kStep;
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(t);
    ticks.push_back(clock.clock);
    clock_pub.publish(clock);
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(0.02);
    while (ros::WallTime::now() < until) {
      ros::spinOnce();
      ros::WallDuration(0.002).sleep();
    }
  };
  // Until pan_tilt is connected both ways and publishing (bounded: 30 s of wall time).
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(30.0);
  while ((states.empty() || command_pub.getNumSubscribers() == 0) && ros::WallTime::now() < end) {
    tick();
  }
  ASSERT_FALSE(states.empty()) << "no joint_states from pan_tilt";
  ASSERT_GT(command_pub.getNumSubscribers(), 0U);
  states.clear();
  sensor_msgs::JointState command;
  command.name = {"pan_joint"};
  command.position = {1.0};  // [rad] 1 s of motion at 1 rad/s
  command_pub.publish(command);
  const size_t first_tick = ticks.size();
  for (int i = 0; i < 40; ++i) tick();  // 4 s of sim time
  ros::WallDuration(0.2).sleep();
  ros::spinOnce();

  ASSERT_GE(states.size(), 20U) << "pan_tilt should publish on most 0.1 s clock steps";
  for (size_t i = 1; i < states.size(); ++i) {
    EXPECT_GT(states[i].header.stamp, states[i - 1].header.stamp)
        << "joint_states " << i << " repeats or reverses stamp " << states[i].header.stamp;
  }
  for (const auto& s : states) {
    EXPECT_NE(std::find(ticks.begin() + static_cast<std::ptrdiff_t>(first_tick) - 1, ticks.end(),
                        s.header.stamp),
              ticks.end())
        << "stamp " << s.header.stamp << " is no /clock time";
  }
  EXPECT_NEAR(states.back().position[0], 1.0, 1e-9) << "the head did not reach its target";
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pan_tilt_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
