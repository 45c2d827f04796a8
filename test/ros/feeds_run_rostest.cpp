// A line that feeds several servers, over ROS (test/ros/feeds_run.test): the sim publishes which
// of the line's tills are free (servers_free), the StandInLine goal names the tills, and the
// robot must take its place in the line, wait at the post as its head, and go to a till that
// was free: the action succeeds, line_state names that till (robot_server), servers_free then
// shows it taken (by the robot), and the robot's own estimate (tf map -> base_link) stands at it.

#include <cmath>
#include <mutex>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rostest_util.h"
#include "stand_in_line/ros/errand_node.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line_msgs/LineState.h"
#include "stand_in_line_msgs/ServersFree.h"
#include "stand_in_line_msgs/StandInLineAction.h"

namespace {

using Client = actionlib::SimpleActionClient<stand_in_line_msgs::StandInLineAction>;

TEST(FeedsRunLaunch, TheHeadOfTheLineGoesToAFreeTill) {
  ros::NodeHandle nh;
  std::string scenario_path;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("scenario", scenario_path));
  const double wall_limit = ros::NodeHandle("~").param("wall_limit_s", 300.0);
  const stand_in_line::sim::Scenario scenario = stand_in_line::sim::Scenario::Load(scenario_path);
  int line = -1;
  for (const int i : scenario.Lines()) {
    if (!scenario.service_points[i].feeds.empty()) line = i;
  }
  ASSERT_GE(line, 0) << scenario_path << " has no line that feeds servers";
  const auto& sp = scenario.service_points[line];
  const std::vector<int> servers = scenario.Servers(line);

  std::mutex mutex;
  std::optional<stand_in_line_msgs::ServersFree> last_free;
  int messages = 0;
  ros::Subscriber free_sub = nh.subscribe<stand_in_line_msgs::ServersFree>(
      "servers_free", 10, [&](const stand_in_line_msgs::ServersFreeConstPtr& m) {
        const std::lock_guard<std::mutex> lock(mutex);
        last_free = *m;
        ++messages;
      });
  int robot_server = -1;
  ros::Subscriber line_sub = nh.subscribe<stand_in_line_msgs::LineState>(
      "line_state", 10, [&](const stand_in_line_msgs::LineStateConstPtr& s) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (s->robot_server >= 0) robot_server = s->robot_server;
      });
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  Client client(nh, "stand_in_line", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));

  const stand_in_line_msgs::StandInLineGoal goal =
      stand_in_line_ros::LineGoalOf(scenario.Site(), line);
  ASSERT_EQ(goal.servers.size(), servers.size());
  const stand_in_line_ros::testing::FeedbackLog<stand_in_line_msgs::StandInLineFeedback> feedback;
  const auto Log = [&feedback] {
    return feedback.Text([](const stand_in_line_msgs::StandInLineFeedback& f) {
      return f.state + ", place " + std::to_string(f.place_in_line);
    });
  };
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  feedback.Callback());
  const ros::WallTime start = ros::WallTime::now();
  ASSERT_TRUE(stand_in_line_ros::testing::WaitUntilDone(client, wall_limit))
      << "not done after " << wall_limit << " s wall\n"
      << Log();
  const std::string log = Log();
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << result->reason << "\n"
      << log;
  EXPECT_TRUE(result->success) << result->reason << "\n" << log;
  ros::WallDuration(1.0).sleep();  // a servers_free heartbeat (~people_period_s of sim time)

  const std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(robot_server, 0) << "line_state never named a server\n" << log;
  ASSERT_LT(robot_server, static_cast<int>(servers.size()));
  // The sim's view of the tills: one line, its post and its two tills; the robot's till is
  // taken (by the robot) now.
  ASSERT_TRUE(last_free) << "no servers_free";
  EXPECT_GT(messages, 1);
  ASSERT_EQ(last_free->lines.size(), 1U);
  const stand_in_line_msgs::LineServers& l = last_free->lines[0];
  EXPECT_NEAR(l.service.x, sp.pose.x, 1e-9);
  EXPECT_NEAR(l.service.y, sp.pose.y, 1e-9);
  ASSERT_EQ(l.servers.size(), servers.size());
  ASSERT_EQ(l.free.size(), servers.size());
  EXPECT_FALSE(l.free[robot_server]) << "the robot's till shows free";
  const auto& till = scenario.service_points[servers[robot_server]].pose;
  const geometry_msgs::TransformStamped t = tf.lookupTransform("map", "base_link", ros::Time(0));
  EXPECT_LT(std::hypot(t.transform.translation.x - till.x, t.transform.translation.y - till.y), 0.6)
      << "the robot ended at (" << t.transform.translation.x << ", " << t.transform.translation.y
      << "), not at till " << sp.feeds[robot_server] << "\n"
      << log;
  std::printf("feeds run: served at %s after %.0f s wall, %.0f s ROS time\n%s",
              sp.feeds[robot_server].c_str(), (ros::WallTime::now() - start).toSec(),
              ros::Time::now().toSec(), log.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "feeds_run_rostest");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
