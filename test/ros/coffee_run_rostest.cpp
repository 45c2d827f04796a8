// A whole coffee run over ROS (test/ros/coffee_run.test): a goal with a NaN is rejected with a
// reason; then the BuyCoffee goal to the scenario's order place, as order_coffee sends it; the
// errand must deliver the cup (the action succeeds, the simulator's sim/cup_in_holder is true, the
// robot's own estimate (tf map -> base_link) is back within 1 m of the order place), passing
// through Table 2's steps, with the stereo pair on only while it stands in line
// (behavior::CameraFor).

#include <cmath>
#include <mutex>
#include <set>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rostest_util.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line_msgs/BuyCoffeeAction.h"

namespace {

using Client = actionlib::SimpleActionClient<stand_in_line_msgs::BuyCoffeeAction>;

TEST(CoffeeRunLaunch, DeliversTheCupThroughEveryStep) {
  ros::NodeHandle nh;
  std::string scenario_path;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("scenario", scenario_path));
  // [s] wall time the errand may take (its sim time over the real-time factor reached).
  const double wall_limit = ros::NodeHandle("~").param("wall_limit_s", 270.0);
  const stand_in_line::Pose2 place = stand_in_line::sim::Scenario::Load(scenario_path).order_at;
  bool cup = false;
  ros::Subscriber cup_sub = nh.subscribe<std_msgs::Bool>(
      "sim/cup_in_holder", 1, [&cup](const std_msgs::BoolConstPtr& b) { cup = b->data; });
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  Client client(nh, "buy_coffee", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(60.0)));

  // A bad goal first: rejected with a reason, and the errand below still runs.
  stand_in_line_msgs::BuyCoffeeGoal bad;
  bad.deliver_to.header.frame_id = "map";
  bad.deliver_to.pose.position.x = std::nan("");
  bad.deliver_to.pose.orientation.w = 1.0;
  client.sendGoal(bad);
  ASSERT_TRUE(client.waitForResult(ros::Duration(10.0)));
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::REJECTED);
  ASSERT_TRUE(client.getResult());
  EXPECT_NE(client.getResult()->reason.find("finite"), std::string::npos)
      << client.getResult()->reason;

  stand_in_line_msgs::BuyCoffeeGoal goal;
  goal.deliver_to.header.frame_id = "map";
  goal.deliver_to.pose = stand_in_line_ros::ToRos(place);
  const stand_in_line_ros::testing::FeedbackLog<stand_in_line_msgs::BuyCoffeeFeedback> feedback;
  const auto Log = [&feedback] {
    return feedback.Text([](const stand_in_line_msgs::BuyCoffeeFeedback& f) {
      return "step " + std::to_string(f.step) + " " + f.state + ": " + f.detail;
    });
  };
  // stereo/enable as it changes, with the errand's state at the time (its own: "stand_in_line",
  // not "stand_in_line/look").
  std::mutex mutex;
  std::set<std::string> stereo_on_in, stereo_off_in;
  ros::Subscriber enable_sub =
      nh.subscribe<std_msgs::Bool>("stereo/enable", 10, [&](const std_msgs::BoolConstPtr& b) {
        const auto last = feedback.Last();
        const std::string state = last ? last->state.substr(0, last->state.find('/')) : "";
        const std::lock_guard<std::mutex> lock(mutex);
        (b->data ? stereo_on_in : stereo_off_in).insert(state);
      });
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  feedback.Callback());
  // The errand's health on /diagnostics (ros/diagnostics.h): its states as they run.
  std::set<std::string> errand_status;
  ros::Subscriber diagnostics_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 20, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        for (const auto& s : array->status) {
          if (s.name != "coffee_task: errand") continue;
          const std::lock_guard<std::mutex> lock(mutex);
          errand_status.insert(std::to_string(s.level) + " " + s.message);
        }
      });
  const ros::WallTime start = ros::WallTime::now();
  ASSERT_TRUE(stand_in_line_ros::testing::WaitUntilDone(client, wall_limit))
      << "not done after " << wall_limit << " s wall\n"
      << Log();
  const std::string log = Log();
  std::set<int> steps;
  for (const auto& [time, f] : feedback.All()) steps.insert(f.step);
  const auto result = client.getResult();
  ASSERT_TRUE(result);
  EXPECT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << result->reason << "\n"
      << log;
  EXPECT_TRUE(result->success) << result->reason << "\n" << log;
  ros::WallDuration(0.5).sleep();
  EXPECT_TRUE(cup) << "sim/cup_in_holder is not true";
  const geometry_msgs::TransformStamped t = tf.lookupTransform("map", "base_link", ros::Time(0));
  EXPECT_LT(std::hypot(t.transform.translation.x - place.x, t.transform.translation.y - place.y),
            1.0);
  for (int step : {2, 3, 5, 6, 7, 8}) EXPECT_TRUE(steps.count(step)) << step << "\n" << log;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(stereo_on_in, std::set<std::string>{"stand_in_line"}) << log;
    EXPECT_TRUE(stereo_off_in.count("place_order")) << log;
    // OK (0) with the leg's and the line's states among them.
    EXPECT_TRUE(errand_status.count("0 navigate_to_counter")) << log;
    EXPECT_TRUE(errand_status.count("0 stand_in_line/in_line")) << log;
  }
  std::printf("coffee run: %.0f s wall, %.0f s ROS time\n%s",
              (ros::WallTime::now() - start).toSec(), ros::Time::now().toSec(), log.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "coffee_run_rostest");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
