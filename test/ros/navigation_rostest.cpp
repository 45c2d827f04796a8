// Node-interface test of navigation in the simulated empty foyer: the map comes
// latched, map -> odom is on tf, a move_base goal 1 m ahead of the start is reached (the action
// succeeds and the estimate and odometry agree it is there), with a plan on `plan`. Run by
// test/ros/navigation.test (data/scenarios/empty.yaml: start (31.0, 6.2, 0), free to the east).
// Then amcl's and map_server's interfaces: particlecloud, global_localization (the particles
// spread over the map's free cells), initialpose bringing them back, map_metadata, static_map.

#include <algorithm>
#include <cmath>
#include <optional>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rostest_util.h"

namespace stand_in_line_ros {
namespace {

using testing::KeepLatest;
using testing::SpinUntil;

TEST(Navigation, MapTfAndAMoveBaseGoal) {
  ros::NodeHandle nh;
  std::optional<nav_msgs::OccupancyGrid> map;
  std::optional<nav_msgs::Odometry> odom;
  std::optional<geometry_msgs::PoseWithCovarianceStamped> pose;
  std::optional<nav_msgs::Path> plan;
  auto map_sub = KeepLatest(nh, "map", &map);
  auto odom_sub = KeepLatest(nh, "odom", &odom);
  auto pose_sub = KeepLatest(nh, "amcl_pose", &pose);
  auto plan_sub = KeepLatest(nh, "plan", &plan);
  std::optional<geometry_msgs::PoseStamped> current_goal;  // rviz's Goal display
  auto goal_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "move_base/current_goal", 1,
      [&](const geometry_msgs::PoseStampedConstPtr& m) { current_goal = *m; });
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);

  ASSERT_TRUE(SpinUntil([&] { return map && odom && pose; }, 30.0))
      << "map " << map.has_value() << " odom " << odom.has_value() << " amcl_pose "
      << pose.has_value();
  // data/maps/foyer.yaml: 800 x 440 cells of 5 cm from (-1, -1).
  EXPECT_EQ(map->header.frame_id, "map");
  EXPECT_EQ(map->info.width, 800u);
  EXPECT_EQ(map->info.height, 440u);
  EXPECT_NEAR(map->info.resolution, 0.05, 1e-6);
  EXPECT_NEAR(map->info.origin.position.x, -1.0, 1e-9);
  EXPECT_NEAR(pose->pose.pose.position.x, 31.0, 0.2);  // the scenario's robot.start
  EXPECT_NEAR(pose->pose.pose.position.y, 6.2, 0.2);
  ASSERT_TRUE(SpinUntil([&] { return tf.canTransform("map", "odom", ros::Time(0)); }, 10.0))
      << "no map -> odom";
  ASSERT_TRUE(SpinUntil([&] { return tf.canTransform("map", "base_link", ros::Time(0)); }, 10.0));

  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(20.0)));
  move_base_msgs::MoveBaseGoal goal;
  goal.target_pose.header.frame_id = "map";
  goal.target_pose.header.stamp = ros::Time::now();
  goal.target_pose.pose.position.x = 32.0;
  goal.target_pose.pose.position.y = 6.0;
  goal.target_pose.pose.orientation.w = 1.0;
  client.sendGoal(goal);
  // ~1 m at <= 0.2 m/s, slowing on approach: ~10 s of sim time, ~4 s of wall time at 3x.
  ASSERT_TRUE(client.waitForResult(ros::Duration(40.0))) << "no result in 40 s of sim time";
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.getState().toString() << ": " << client.getState().getText();
  // The action client spins its own queue: take in what came on the others meanwhile.
  odom.reset();
  pose.reset();
  ASSERT_TRUE(SpinUntil([&] { return plan && odom && pose && current_goal; }, 5.0));
  EXPECT_FALSE(plan->poses.empty());
  EXPECT_EQ(current_goal->header.frame_id, "map");
  EXPECT_NEAR(current_goal->pose.position.x, 32.0, 1e-6);
  EXPECT_NEAR(current_goal->pose.position.y, 6.0, 1e-6);
  EXPECT_EQ(plan->header.frame_id, "map");
  // The estimate is at the goal (the path follower's tolerance) and the odometry agrees that
  // the base moved ~1 m.
  EXPECT_NEAR(pose->pose.pose.position.x, 32.0, 0.2);
  EXPECT_NEAR(pose->pose.pose.position.y, 6.0, 0.2);
  EXPECT_NEAR(std::hypot(odom->pose.pose.position.x - 32.0, odom->pose.pose.position.y - 6.0), 0.0,
              0.3);

  // Localization held (as in line): the estimate moves exactly as the odometry does.
  auto hold_pub = nh.advertise<std_msgs::Bool>("navigation/hold_localization", 1, true);
  std_msgs::Bool hold;
  hold.data = true;
  hold_pub.publish(hold);
  SpinUntil([] { return false; }, 1.0);
  const nav_msgs::Odometry odom0 = *odom;
  const geometry_msgs::PoseWithCovarianceStamped pose0 = *pose;
  goal.target_pose.pose.position.x = 32.5;
  goal.target_pose.header.stamp = ros::Time::now();
  client.sendGoal(goal);
  ASSERT_TRUE(client.waitForResult(ros::Duration(30.0)));
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED);
  odom.reset();
  pose.reset();
  ASSERT_TRUE(
      SpinUntil([&] { return odom && pose && pose->header.stamp == odom->header.stamp; }, 5.0));
  const double odom_moved = std::hypot(odom->pose.pose.position.x - odom0.pose.pose.position.x,
                                       odom->pose.pose.position.y - odom0.pose.pose.position.y);
  const double pose_moved = std::hypot(pose->pose.pose.position.x - pose0.pose.pose.position.x,
                                       pose->pose.pose.position.y - pose0.pose.pose.position.y);
  EXPECT_GT(odom_moved, 0.3);
  EXPECT_NEAR(pose_moved, odom_moved, 1e-3);

  // MCL resumes; rviz's 2D Nav Goal (/move_base_simple/goal) back to (32.0, 6.0) is driven to.
  hold.data = false;
  hold_pub.publish(hold);
  auto simple_pub = nh.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1);
  ASSERT_TRUE(SpinUntil([&] { return simple_pub.getNumSubscribers() > 0; }, 10.0));
  geometry_msgs::PoseStamped simple = goal.target_pose;
  simple.pose.position.x = 32.0;
  simple.header.stamp = ros::Time::now();
  simple_pub.publish(simple);
  EXPECT_TRUE(SpinUntil(
      [&] {
        return pose && std::hypot(pose->pose.pose.position.x - 32.0,
                                  pose->pose.pose.position.y - 6.0) < 0.1;
      },
      30.0))
      << "the 2D Nav Goal was not reached: at " << pose->pose.pose.position.x << ", "
      << pose->pose.pose.position.y;
}

// The options came from the parameter server (navigation.test sets follower/max_v 0.18 over
// navigation.yaml); the follower's top speed, tuned live through dynamic_reconfigure, is the
// speed navigation then asks for; a value the options refuse changes nothing.
TEST(Navigation, OptionsFromParametersAndTunedLive) {
  ros::NodeHandle nh;
  double shown = 0;
  ASSERT_TRUE(SpinUntil([&] { return ros::param::get("/navigation/max_v", shown); }, 20.0));
  EXPECT_NEAR(shown, 0.18, 1e-9) << "the reconfigure server does not show the loaded value";
  double loaded = 0;
  ASSERT_TRUE(ros::param::get("/navigation/follower/max_v", loaded));
  EXPECT_NEAR(loaded, 0.18, 1e-9);

  ASSERT_EQ(testing::Reconfigure("/navigation", "max_v", 0.1), std::optional<double>(0.1));
  // Below the follower's creep speed (min_v 0.03 m/s): refused, 0.1 stays.
  EXPECT_EQ(testing::Reconfigure("/navigation", "max_v", 0.02), std::optional<double>(0.1));
  double fastest = 0;
  auto cmd_sub = nh.subscribe<geometry_msgs::Twist>(
      "cmd_vel", 100, [&](const geometry_msgs::TwistConstPtr& m) {
        fastest = std::max(fastest, std::abs(m->linear.x));
      });
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client("move_base", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(20.0)));
  // There (0.8 m east) at the tuned speed, and back at the file's.
  for (const double x : {32.8, 32.0}) {
    move_base_msgs::MoveBaseGoal goal;
    goal.target_pose.header.frame_id = "map";
    goal.target_pose.header.stamp = ros::Time::now();
    goal.target_pose.pose.position.x = x;
    goal.target_pose.pose.position.y = 6.0;
    goal.target_pose.pose.orientation.w = 1.0;
    fastest = 0;
    client.sendGoal(goal);
    // Spinning this queue meanwhile (the action client has its own), so every cmd_vel counts.
    ASSERT_TRUE(SpinUntil([&] { return client.getState().isDone(); }, 60.0))
        << "no result going to x " << x;
    EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
        << client.getState().getText();
    if (x > 32.5) {
      EXPECT_LE(fastest, 0.1 + 1e-6);
      EXPECT_GT(fastest, 0.08) << "never near the tuned top speed";
      ASSERT_EQ(testing::Reconfigure("/navigation", "max_v", 0.2), std::optional<double>(0.2));
    } else {
      EXPECT_GT(fastest, 0.15) << "the speed did not come back";
    }
  }
}

TEST(Navigation, AmclAndMapServerInterfaces) {
  ros::NodeHandle nh;
  std::optional<nav_msgs::OccupancyGrid> map;
  std::optional<nav_msgs::MapMetaData> metadata;
  std::optional<geometry_msgs::PoseArray> cloud;
  auto map_sub = KeepLatest(nh, "map", &map);
  auto metadata_sub = KeepLatest(nh, "map_metadata", &metadata);
  auto cloud_sub = KeepLatest(nh, "particlecloud", &cloud);
  ASSERT_TRUE(SpinUntil([&] { return map && metadata && cloud; }, 30.0))
      << "map " << map.has_value() << " map_metadata " << metadata.has_value() << " particlecloud "
      << cloud.has_value();
  EXPECT_EQ(metadata->width, map->info.width);
  EXPECT_EQ(metadata->height, map->info.height);
  EXPECT_FLOAT_EQ(metadata->resolution, map->info.resolution);
  EXPECT_EQ(cloud->header.frame_id, "map");
  EXPECT_EQ(cloud->poses.size(), 300u);  // config/navigation.yaml: particles

  ASSERT_TRUE(ros::service::waitForService("static_map", ros::Duration(10.0)));
  nav_msgs::GetMap get_map;
  ASSERT_TRUE(ros::service::call("static_map", get_map));
  EXPECT_EQ(get_map.response.map.info.width, map->info.width);
  EXPECT_EQ(get_map.response.map.data, map->data);

  // global_localization: 5000 particles (particle_filter.global_particles) on free cells all
  // over the foyer (40 m x 22 m), not around the robot.
  ASSERT_TRUE(ros::service::waitForService("global_localization", ros::Duration(10.0)));
  std_srvs::Empty empty;
  cloud.reset();
  ASSERT_TRUE(ros::service::call("global_localization", empty));
  ASSERT_TRUE(SpinUntil([&] { return cloud && cloud->poses.size() == 5000u; }, 10.0))
      << "no particlecloud of 5000 after global_localization";
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  int off_free = 0;
  const auto& info = map->info;
  for (const auto& p : cloud->poses) {
    min_x = std::min(min_x, p.position.x);
    max_x = std::max(max_x, p.position.x);
    min_y = std::min(min_y, p.position.y);
    max_y = std::max(max_y, p.position.y);
    const int i =
        static_cast<int>(std::floor((p.position.x - info.origin.position.x) / info.resolution));
    const int j =
        static_cast<int>(std::floor((p.position.y - info.origin.position.y) / info.resolution));
    const bool inside =
        i >= 0 && j >= 0 && i < static_cast<int>(info.width) && j < static_cast<int>(info.height);
    if (!inside || map->data[static_cast<size_t>(j) * info.width + i] != 0) ++off_free;
  }
  EXPECT_EQ(off_free, 0) << "particles off the map's free cells";
  EXPECT_GT(max_x - min_x, 25.0);
  EXPECT_GT(max_y - min_y, 12.0);

  // rviz's 2D Pose Estimate brings them back around one pose, at the tracking size.
  auto initial_pub = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("initialpose", 1);
  ASSERT_TRUE(SpinUntil([&] { return initial_pub.getNumSubscribers() > 0; }, 10.0));
  geometry_msgs::PoseWithCovarianceStamped initial;
  initial.header.frame_id = "map";
  initial.header.stamp = ros::Time::now();
  initial.pose.pose.position.x = 32.0;
  initial.pose.pose.position.y = 6.0;
  initial.pose.pose.orientation.w = 1.0;
  cloud.reset();
  initial_pub.publish(initial);
  ASSERT_TRUE(SpinUntil([&] { return cloud && cloud->poses.size() == 300u; }, 10.0))
      << "the particlecloud did not come back to 300 after initialpose";
  for (const auto& p : cloud->poses) {
    EXPECT_LT(std::hypot(p.position.x - 32.0, p.position.y - 6.0), 1.0);
  }
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "navigation_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
