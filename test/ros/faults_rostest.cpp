// Losing a module mid-errand (test/ros/faults.test): the coffee errand runs while the test kills
// navigation while the robot drives to the counter (in the office, near its door, and again in
// the hall), stereo_vision while it stands in line, text_to_speech once the order is placed, and
// base_control while it drives back, each with `rosnode kill` (coffee_run.launch respawns them
// 1 s later). Checked: the base
// stops within 1 s of sim time of each kill while driving (base_control's command watchdog when
// navigation is gone; the simulated base's own when base_control is), each node comes back, and
// the errand ends (delivered, or aborted with its reason) within the wall limit: nothing hangs.
// (A navigation leg resumes after navigation's return: ErrandNode sends a LOST leg again.)

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "rostest_util.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line_msgs/BuyCoffeeAction.h"

extern char** environ;

namespace {

using Client = actionlib::SimpleActionClient<stand_in_line_msgs::BuyCoffeeAction>;
using stand_in_line_ros::testing::NodeAlive;

// `rosnode kill NODE`, as a user would; true when it exited 0.
bool Kill(const std::string& node) {
  std::vector<std::string> args = {"rosnode", "kill", node};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, "rosnode", nullptr, nullptr, argv.data(), environ) != 0) return false;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// Sleeps (wall) until `done()` or `timeout` [s] of wall time; callbacks run on the AsyncSpinner.
template <typename Done>
bool WaitUntil(Done done, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && !done() && ros::WallTime::now() < end) ros::WallDuration(0.02).sleep();
  return done();
}

TEST(Faults, LosingAModuleStopsTheBaseTheModuleReturnsAndTheErrandEnds) {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  std::string scenario_path;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("scenario", scenario_path));
  const double wall_limit = ros::NodeHandle("~").param("wall_limit_s", 840.0);
  const stand_in_line::Pose2 place = stand_in_line::sim::Scenario::Load(scenario_path).order_at;

  std::atomic<double> speed{0.0};   // [m/s] the base's, from the simulator's odometry
  std::atomic<double> odom_x{0.0};  // [m] the simulator's odometry starts at the start pose (map)
  ros::Subscriber odom_sub = nh.subscribe<nav_msgs::Odometry>(
      "odom", 10, [&speed, &odom_x](const nav_msgs::OdometryConstPtr& o) {
        speed = std::hypot(o->twist.twist.linear.x, o->twist.twist.angular.z * 0.3);
        odom_x = o->pose.pose.position.x;
      });
  Client client(nh, "buy_coffee", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));
  stand_in_line_msgs::BuyCoffeeGoal goal;
  goal.deliver_to.header.frame_id = "map";
  goal.deliver_to.pose = stand_in_line_ros::ToRos(place);
  const stand_in_line_ros::testing::FeedbackLog<stand_in_line_msgs::BuyCoffeeFeedback> feedback;
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  feedback.Callback());
  const auto State = [&] {
    const auto last = feedback.Last();
    return last ? last->state : std::string();
  };
  const auto Log = [&] {
    return feedback.Text(
        [](const stand_in_line_msgs::BuyCoffeeFeedback& f) { return f.state + ": " + f.detail; });
  };
  const ros::WallTime start = ros::WallTime::now();
  const auto left = [&] { return wall_limit - (ros::WallTime::now() - start).toSec(); };

  // Kills `node` once `when()` holds; with `driving`, checks the base stops within 1 s of sim
  // time. Then waits for the respawned node.
  const auto kill_and_check = [&](const std::string& node, auto when, bool driving) {
    ASSERT_TRUE(WaitUntil([&] { return when() || client.getState().isDone(); }, left()))
        << "never got to kill " << node << ":\n"
        << Log();
    ASSERT_FALSE(client.getState().isDone())
        << "the errand ended before " << node << " was killed:\n"
        << Log();
    const double moving = speed;
    ASSERT_TRUE(Kill(node)) << "rosnode kill " << node << " failed";
    const ros::Time killed = ros::Time::now();
    if (driving) {
      EXPECT_GT(moving, 0.05) << "the base was not driving when " << node << " was killed";
      const bool stopped = WaitUntil([&] { return speed < 0.02; }, 20.0);
      const double after = (ros::Time::now() - killed).toSec();
      EXPECT_TRUE(stopped) << "the base kept moving after " << node << " was killed";
      EXPECT_LE(after, 1.0) << "the base stopped " << after << " s (sim) after " << node
                            << " was killed";
    }
    // Respawned (1 s later): gone from the master, then back.
    WaitUntil([&] { return !NodeAlive(node); }, 10.0);
    EXPECT_TRUE(WaitUntil([&] { return NodeAlive(node); }, 30.0)) << node << " did not come back";
  };

  // Driving on `leg` with x in [from, to] m: the office and its door are at x < 5, the hall
  // beyond, the kiosk at x = 34.9. Killed near the office door, a respawned navigation used to
  // be held there (2 of 3 runs, then 1 of 2): it started at its estimate saved up to half a
  // second of wall time before (1 s of sim time here, 0.2 m of driving) and took the jambs'
  // returns for obstacles on its path: "no path from (3.05, 14.75)" until give_up_s. It now
  // carries the saved estimate by the odometry since (RespawnStart).
  const auto driving = [&](const std::string& leg, double from, double to) {
    return [&, leg, from, to] {
      return State().rfind(leg, 0) == 0 && speed > 0.1 && odom_x > from && odom_x < to;
    };
  };
  const auto in_state = [&](const std::vector<std::string>& states) {
    return [&, states] {
      const std::string s = State();
      return std::any_of(states.begin(), states.end(),
                         [&](const std::string& x) { return s.rfind(x, 0) == 0; });
    };
  };
  kill_and_check("/navigation", driving("navigate_to_counter", 0.0, 5.0), true);
  kill_and_check("/navigation", driving("navigate_to_counter", 12.0, 28.0), true);
  kill_and_check("/stereo_vision", in_state({"stand_in_line"}), false);
  // The thanks after the cup must still be spoken (BehaviorIo says again what was unspoken).
  kill_and_check("/text_to_speech", in_state({"place_order", "wait_for_cup"}), false);
  kill_and_check("/base_control", driving("navigate_back", 12.0, 28.0), true);

  // Nothing hangs: the errand ends, delivered or aborted with its reason.
  ASSERT_TRUE(WaitUntil([&] { return client.getState().isDone(); }, left()))
      << "the errand did not end within " << wall_limit << " s of wall time:\n"
      << Log();
  ASSERT_TRUE(client.getResult());
  // Delivered, or aborted with a reason (issue 20: the errand ends or recovers); which one is
  // printed for the record.
  std::printf("faults: errand %s (%s)\n", client.getState().toString().c_str(),
              client.getResult()->reason.c_str());
  if (client.getState() != actionlib::SimpleClientGoalState::SUCCEEDED) {
    EXPECT_FALSE(client.getResult()->reason.empty()) << "aborted without a reason";
    std::printf("faults: the errand did not recover:\n%s", Log().c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "faults_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
