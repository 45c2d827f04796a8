// The stand_in_line node's interface: test/ros/stand_in_line.test. This test node is
// the scripted world: it integrates cmd_vel into tf map -> base_link (a kinematic base) and
// publishes detections with nobody in them; no laser or sonar (~sonar_count 0).
//   - a misspelled parameter stops the node at start-up with one FATAL line naming it;
//   - invalid goals (a NaN, an unknown frame) are rejected with a reason, the node stays up;
//   - a goal at a line with nobody in it ends at the head: the robot drives to the point of
//     service and the action succeeds, with feedback, line_state, hold_localization and
//     stereo/enable on the way;
//   - a goal at a line that feeds two tills (servers): at the head the robot waits at the post
//     while servers_free shows both busy, and goes to the one that frees (robot_server in
//     line_state).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/transform_broadcaster.h>

#include "rostest_util.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line_msgs/LineState.h"
#include "stand_in_line_msgs/PersonArray.h"
#include "stand_in_line_msgs/ServersFree.h"
#include "stand_in_line_msgs/StandInLineAction.h"

namespace stand_in_line_ros {
namespace {

using Client = actionlib::SimpleActionClient<stand_in_line_msgs::StandInLineAction>;

// A kinematic base under cmd_vel, its pose as tf map -> base_link, and empty detections.
class ScriptedWorld {
 public:
  explicit ScriptedWorld(ros::NodeHandle& nh)
      : cmd_sub_(nh.subscribe("cmd_vel", 10, &ScriptedWorld::OnCmd, this)),
        people_pub_(nh.advertise<stand_in_line_msgs::PersonArray>("people", 5)),
        servers_pub_(nh.advertise<stand_in_line_msgs::ServersFree>("servers_free", 5)),
        line_sub_(nh.subscribe("line_state", 10, &ScriptedWorld::OnLine, this)),
        hold_sub_(nh.subscribe<std_msgs::Bool>(
            "navigation/hold_localization", 5,
            [this](const std_msgs::BoolConstPtr& b) { hold_seen |= b->data; })),
        enable_sub_(nh.subscribe<std_msgs::Bool>(
            "stereo/enable", 5,
            [this](const std_msgs::BoolConstPtr& b) { enable_seen |= b->data; })),
        timer_(nh.createWallTimer(ros::WallDuration(0.05), &ScriptedWorld::OnTimer, this)) {}

  double x = 0, y = 0, yaw = 0;
  bool hold_seen = false, enable_seen = false;
  // False: the pose goes silent on tf (as when navigation dies). Set from the test thread.
  std::atomic<bool> publish_pose{true};
  std::atomic<bool> publish_people{true};  // false: as if stereo_vision were gone
  double LastV() const { return v_; }
  // servers_free, published every tick once set; the robot_server of the last line_state. The
  // callbacks run on the test's AsyncSpinner, hence the lock.
  void SetServers(const stand_in_line_msgs::ServersFree& servers) {
    const std::lock_guard<std::mutex> lock(mutex_);
    servers_ = servers;
  }
  int RobotServer() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return robot_server_;
  }
  int line_states = 0;
  bool moved = false;

 private:
  void OnCmd(const geometry_msgs::Twist& t) {
    v_ = t.linear.x;
    w_ = t.angular.z;
    moved |= std::abs(v_) > 1e-3;
  }
  void OnLine(const stand_in_line_msgs::LineState& s) {
    if (s.header.frame_id == "map") ++line_states;
    const std::lock_guard<std::mutex> lock(mutex_);
    robot_server_ = s.robot_server;
  }
  void OnTimer(const ros::WallTimerEvent& /*event*/) {
    constexpr double kDt = 0.05;
    // The base: at most 0.3 m/s and 1 rad/s (base_control's job on the robot).
    const double v = std::clamp(v_, -0.3, 0.3), w = std::clamp(w_, -1.0, 1.0);
    x += v * std::cos(yaw) * kDt;
    y += v * std::sin(yaw) * kDt;
    yaw = std::remainder(yaw + w * kDt, 2 * M_PI);
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "map";
    t.child_frame_id = "base_link";
    t.transform.translation.x = x;
    t.transform.translation.y = y;
    t.transform.rotation.z = std::sin(yaw / 2);
    t.transform.rotation.w = std::cos(yaw / 2);
    if (publish_pose) tf_.sendTransform(t);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (servers_) {
        servers_->header.stamp = t.header.stamp;
        servers_pub_.publish(*servers_);
      }
    }
    if (++ticks_ % 16 == 0 && publish_people) {  // a detection every 0.8 s: nobody there
      stand_in_line_msgs::PersonArray people;
      people.header.stamp = t.header.stamp;
      people.header.frame_id = "base_link";
      people_pub_.publish(people);
    }
  }

  std::mutex mutex_;  // guards servers_ and robot_server_
  std::optional<stand_in_line_msgs::ServersFree> servers_;
  int robot_server_ = -1;
  double v_ = 0, w_ = 0;
  int ticks_ = 0;
  tf2_ros::TransformBroadcaster tf_;
  ros::Subscriber cmd_sub_;
  ros::Publisher people_pub_, servers_pub_;
  ros::Subscriber line_sub_, hold_sub_, enable_sub_;
  ros::WallTimer timer_;
};

// The goal's feedback (rostest_util.h: a record that outlives the test body), and its last state.
class FeedbackRecord : public testing::FeedbackLog<stand_in_line_msgs::StandInLineFeedback> {
 public:
  std::string LastState() const {
    const auto last = Last();
    return last ? last->state : std::string();
  }
};

stand_in_line_msgs::StandInLineGoal Goal(double x, double y, double direction,
                                         const std::string& frame = "map") {
  stand_in_line_msgs::StandInLineGoal g;
  g.service.header.frame_id = frame;
  g.service.point.x = x;
  g.service.point.y = y;
  g.line_direction = direction;
  return g;
}

class StandInLineNodeTest : public ::testing::Test {
 protected:
  StandInLineNodeTest() : world_(nh_), client_(nh_, "stand_in_line", true) {}
  void SetUp() override { ASSERT_TRUE(client_.waitForServer(ros::Duration(30.0))); }

  ros::NodeHandle nh_;
  ScriptedWorld world_;
  Client client_;
};

TEST(StandInLineNode, TheLineModelsTolerancesComeFromParametersAndAreTunedLive) {
  // The reconfigure server shows what the node loaded: line_model/distance_tolerance_m as
  // stand_in_line.test sets it over behavior.yaml.
  double shown = 0;
  ASSERT_TRUE(testing::SpinUntil(
      [&] { return ros::param::get("/stand_in_line/distance_tolerance_m", shown); }, 20.0));
  EXPECT_NEAR(shown, 0.2, 1e-9);
  EXPECT_EQ(testing::Reconfigure("/stand_in_line", "distance_tolerance_m", 0.25),
            std::optional<double>(0.25));
  // A head tolerance of 0 fails LineOptions::Validate: refused, 1.5 (behavior.yaml) stays.
  EXPECT_EQ(testing::Reconfigure("/stand_in_line", "head_tolerance_m", 0.0),
            std::optional<double>(1.5));
  EXPECT_TRUE(testing::NodeAlive("/stand_in_line"));
  EXPECT_EQ(testing::Reconfigure("/stand_in_line", "distance_tolerance_m", 0.15),
            std::optional<double>(0.15));
}

TEST(StandInLineNode, AMisspelledParameterStopsTheNodeWithOneFatalLine) {
  const std::string node = "/stand_in_line_bad_param";
  ASSERT_TRUE(testing::SpinUntil([&] { return !testing::NodeAlive(node); }, 30.0))
      << node << " is still up";
  // Its output (output="log": roslaunch keeps it as <node>-<n>-stdout.log / -stderr.log in the
  // run's log folder, $ROS_LOG_DIR else $ROS_HOME/log/<run_id>).
  std::string run_id;
  ASSERT_TRUE(ros::param::get("/run_id", run_id));
  const char* log_dir = std::getenv("ROS_LOG_DIR");
  const std::string dir =
      log_dir != nullptr ? std::string(log_dir) : stand_in_line_ros::RosHome() + "/log/" + run_id;
  int fatal = 0;
  std::string lines;
  testing::SpinUntil(
      [&] {
        fatal = 0;
        lines.clear();
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
          if (entry.path().filename().string().rfind("stand_in_line_bad_param-", 0) != 0) continue;
          std::ifstream in(entry.path());
          for (std::string line; std::getline(in, line);) {
            lines += line + "\n";
            if (line.find("FATAL") != std::string::npos) ++fatal;
          }
        }
        return fatal > 0;
      },
      10.0);
  EXPECT_EQ(fatal, 1) << dir << ":\n" << lines;
  EXPECT_NE(lines.find("rate_hz_typo"), std::string::npos) << lines;
}

TEST_F(StandInLineNodeTest, InvalidGoalsAreRejectedWithAReasonAndTheNodeStaysUp) {
  client_.sendGoal(Goal(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0));
  ASSERT_TRUE(client_.waitForResult(ros::Duration(10.0)));
  EXPECT_EQ(client_.getState(), actionlib::SimpleClientGoalState::REJECTED);
  ASSERT_TRUE(client_.getResult());
  EXPECT_FALSE(client_.getResult()->success);
  EXPECT_NE(client_.getResult()->reason.find("finite"), std::string::npos)
      << client_.getResult()->reason;

  client_.sendGoal(Goal(1.0, 0.0, 0.0, "nowhere"));
  ASSERT_TRUE(client_.waitForResult(ros::Duration(10.0)));
  EXPECT_EQ(client_.getState(), actionlib::SimpleClientGoalState::REJECTED);
  ASSERT_TRUE(client_.getResult());
  EXPECT_NE(client_.getResult()->reason.find("nowhere"), std::string::npos)
      << client_.getResult()->reason;

  stand_in_line_msgs::StandInLineGoal nan_server = Goal(2.0, 0.0, 0.0);
  nan_server.servers.resize(1);
  nan_server.servers[0].x = std::numeric_limits<double>::infinity();
  client_.sendGoal(nan_server);
  ASSERT_TRUE(client_.waitForResult(ros::Duration(10.0)));
  EXPECT_EQ(client_.getState(), actionlib::SimpleClientGoalState::REJECTED);
  ASSERT_TRUE(client_.getResult());
  EXPECT_NE(client_.getResult()->reason.find("servers must be finite"), std::string::npos)
      << client_.getResult()->reason;
  EXPECT_TRUE(testing::NodeAlive("/stand_in_line"));
  EXPECT_FALSE(world_.moved);
}

// The robot's pose goes silent mid-errand (navigation died): the base is stopped and the goal
// ends aborted within the sensing time-out (config/robot.yaml: 10 s, after the pose has aged
// 2 s), naming what is missing; the node then takes a new goal.
// Polls `done` until true or `timeout` [s] of wall time (the callbacks run on the AsyncSpinner).
bool PollUntil(const std::function<bool()>& done, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && !done() && ros::WallTime::now() < end) ros::WallDuration(0.05).sleep();
  return done();
}

TEST_F(StandInLineNodeTest, WithoutARobotPoseTheGoalIsAbortedNamingIt) {
  FeedbackRecord feedback;
  client_.sendGoal(Goal(world_.x + 3.0, world_.y + 1.5, M_PI / 2), Client::SimpleDoneCallback(),
                   Client::SimpleActiveCallback(), feedback.Callback());
  ASSERT_TRUE(PollUntil([&] { return feedback.Count() > 0; }, 30.0)) << "no feedback";
  ASSERT_FALSE(client_.getState().isDone()) << client_.getState().getText();
  world_.publish_pose = false;
  const ros::Time lost = ros::Time::now();
  ASSERT_TRUE(client_.waitForResult(ros::Duration(40.0))) << "the errand hangs without a pose";
  const double took = (ros::Time::now() - lost).toSec();
  world_.publish_pose = true;
  EXPECT_EQ(client_.getState(), actionlib::SimpleClientGoalState::ABORTED)
      << client_.getState().toString();
  ASSERT_TRUE(client_.getResult());
  EXPECT_FALSE(client_.getResult()->success);
  EXPECT_NE(client_.getResult()->reason.find(
                "no robot pose (map -> base_link) for 10 s: is navigation running?"),
            std::string::npos)
      << client_.getResult()->reason;
  EXPECT_GE(took, 10.0);
  EXPECT_LE(took, 10.0 + 2.0 + 3.0);  // the time-out, the pose's age limit, a margin
  EXPECT_TRUE(PollUntil([&] { return world_.LastV() == 0.0; }, 5.0)) << "not stopped";
  // Back: a new goal is taken.
  client_.sendGoal(Goal(world_.x + 3.0, world_.y + 1.5, M_PI / 2));
  ASSERT_TRUE(PollUntil(
      [&] { return client_.getState() == actionlib::SimpleClientGoalState::ACTIVE; }, 30.0))
      << client_.getState().toString() << ": " << client_.getState().getText();
  client_.cancelGoal();
  client_.waitForResult(ros::Duration(10.0));
}

// Issue 20: with stereo_vision gone the errand ended "look: time-out after 5 s" without a word
// of the camera node. Now the look waits for it, its clock held, and the failure names it.
TEST_F(StandInLineNodeTest, WithoutDetectionsTheGoalIsAbortedNamingStereoVision) {
  world_.publish_people = false;
  client_.sendGoal(Goal(world_.x + 2.0, world_.y, M_PI / 2));
  const bool ended = client_.waitForResult(ros::Duration(120.0));
  world_.publish_people = true;
  ASSERT_TRUE(ended) << "the errand hangs without detections";
  EXPECT_EQ(client_.getState(), actionlib::SimpleClientGoalState::ABORTED)
      << client_.getState().toString();
  ASSERT_TRUE(client_.getResult());
  EXPECT_EQ(client_.getResult()->reason, "no people message for 10 s: is stereo_vision running?");
}

// A stereo_vision that comes back resumes the look: 8 s without detections while looking, past
// the look's 5 s time-out, hold its clock (robot::Errand::StepWithoutDetections); with the
// detections back the goal goes on to take the head of the empty line. (In CI a respawned
// stereo_vision once took more than 5 s of sim time to publish, and the errand failed.)
TEST_F(StandInLineNodeTest, DetectionsBackAfterTheLooksTimeOutResumeTheLook) {
  FeedbackRecord feedback;
  world_.publish_people = false;
  client_.sendGoal(Goal(world_.x + 2.0, world_.y, M_PI / 2), Client::SimpleDoneCallback(),
                   Client::SimpleActiveCallback(), feedback.Callback());
  ASSERT_TRUE(PollUntil([&] { return feedback.LastState() == "look"; }, 60.0))
      << "never looked: " << feedback.LastState();
  const ros::Time looking = ros::Time::now();
  PollUntil(
      [&] { return (ros::Time::now() - looking).toSec() > 8.0 || client_.getState().isDone(); },
      30.0);
  EXPECT_FALSE(client_.getState().isDone()) << client_.getState().getText();
  EXPECT_EQ(feedback.LastState(), "look");
  EXPECT_EQ(world_.LastV(), 0.0);  // stopped while it waits
  world_.publish_people = true;
  ASSERT_TRUE(client_.waitForResult(ros::Duration(120.0)));
  EXPECT_EQ(client_.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_.getState().getText();
  ASSERT_TRUE(client_.getResult());
  EXPECT_NE(client_.getResult()->reason.find("nobody"), std::string::npos)
      << client_.getResult()->reason;
}

TEST_F(StandInLineNodeTest, NobodyInLineTakesTheHeadAndSucceeds) {
  FeedbackRecord feedback;
  // The point of service 2 m ahead, the line extending to the north (the robot views it from
  // the west, 1.5 m away).
  client_.sendGoal(Goal(2.0, 0.0, M_PI / 2), Client::SimpleDoneCallback(),
                   Client::SimpleActiveCallback(), feedback.Callback());
  ASSERT_TRUE(client_.waitForResult(ros::Duration(150.0)));
  ASSERT_EQ(client_.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_.getState().getText();
  ASSERT_TRUE(client_.getResult());
  EXPECT_TRUE(client_.getResult()->success);
  EXPECT_NE(client_.getResult()->reason.find("nobody"), std::string::npos)
      << client_.getResult()->reason;
  // At the point of service (within the behaviour's head tolerance).
  EXPECT_LT(std::hypot(world_.x - 2.0, world_.y), 0.3) << world_.x << ", " << world_.y;
  EXPECT_GE(feedback.Count(), 3);  // approach, look, take the head, ...
  EXPECT_GT(world_.line_states, 0);
  EXPECT_TRUE(world_.hold_seen);
  EXPECT_TRUE(world_.enable_seen);
}

TEST_F(StandInLineNodeTest, AtTheHeadOfALineThatFeedsTwoTillsItWaitsThenGoesToTheFreeOne) {
  // The post 2 m ahead, the line extending west (away from the tills); two tills 1.5 m beyond the
  // post, 1 m to either side. Both are busy until the robot waits at the post.
  stand_in_line_msgs::StandInLineGoal goal = Goal(2.0, 0.0, M_PI);
  for (const double side : {1.0, -1.0}) {
    geometry_msgs::Pose2D p;
    p.x = 3.5;
    p.y = side;
    goal.servers.push_back(p);
  }
  stand_in_line_msgs::ServersFree busy;
  busy.header.frame_id = "map";
  busy.lines.resize(1);
  busy.lines[0].service.x = 2.0;
  busy.lines[0].servers = goal.servers;
  busy.lines[0].free = {false, false};
  world_.SetServers(busy);
  FeedbackRecord feedback;
  client_.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                   feedback.Callback());
  // At the head it waits for a till (and stays at the post) while both are busy.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(150.0);
  while (ros::ok() && feedback.LastState() != "wait_for_server" && ros::WallTime::now() < end) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_EQ(feedback.LastState(), "wait_for_server");
  ros::WallDuration(2.0).sleep();
  EXPECT_EQ(feedback.LastState(), "wait_for_server");
  EXPECT_FALSE(client_.getState().isDone());
  EXPECT_EQ(world_.RobotServer(), -1);
  EXPECT_LT(std::hypot(world_.x - 2.0, world_.y), 0.4) << world_.x << ", " << world_.y;
  // The second till frees: the robot goes there, says so in line_state, and is done there.
  stand_in_line_msgs::ServersFree one_free = busy;
  one_free.lines[0].free = {false, true};
  world_.SetServers(one_free);
  ASSERT_TRUE(client_.waitForResult(ros::Duration(120.0)));
  ASSERT_EQ(client_.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_.getState().getText();
  EXPECT_EQ(world_.RobotServer(), 1);
  EXPECT_LT(std::hypot(world_.x - 3.5, world_.y + 1.0), 0.6) << world_.x << ", " << world_.y;
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "stand_in_line_rostest");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
