// order_coffee: gives the robot its coffee order, as Xavier took its orders from the keyboard
// (paper §4, Table 2 step 1), and follows the errand to its end.
//
//   rosrun stand_in_line order_coffee _scenario:=data/scenarios/coffee.yaml   # asks for a place
//   rosrun stand_in_line order_coffee _scenario:=... _auto:=true              # sends at once
//
// Sends a stand_in_line_msgs/BuyCoffee goal to the action `buy_coffee` (the coffee_task node) and
// prints each feedback step with the ROS (sim) time, then the result and, last, the line
// "order_coffee: result: delivered" (or "... not delivered"). Exit status: 0 when the cup was
// delivered, 1 otherwise (failed, rejected, no server, shut down, or a bad parameter).
// Parameters (private; an unknown one is an error):
//   ~scenario     scenario YAML: its order place (robot.order_at, else the start) is the default
//                 place (required unless ~x and ~y are given)
//   ~x, ~y, ~yaw  [m, m, rad] map frame: where to bring the cup (default: the scenario's)
//   ~order        what to ask for (default "" = the task's default, coffee)
//   ~auto         true: send without asking (for roslaunch); default false: prompt on stdin
//   ~server_wait_s  [s] wall time to wait for the action server (default 60)
//   ~map_frame    frame of the place (default "map")

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/goal_sender.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line_msgs/BuyCoffeeAction.h"

namespace {

using Client = actionlib::SimpleActionClient<stand_in_line_msgs::BuyCoffeeAction>;

// Asks for "x y [yaw]"; Enter keeps `place`. False on end of input.
bool AskPlace(stand_in_line::Pose2* place) {
  for (;;) {
    std::cout << "Where shall I bring the coffee? x y [yaw] in the map frame, Enter for ("
              << place->x << ", " << place->y << ", " << place->yaw << "): " << std::flush;
    std::string line;
    if (!std::getline(std::cin, line)) return false;
    if (line.find_first_not_of(" \t") == std::string::npos) return true;
    std::istringstream in(line);
    double x = 0, y = 0, yaw = place->yaw;
    if (in >> x >> y && std::isfinite(x) && std::isfinite(y)) {
      if (!(in >> yaw)) yaw = place->yaw;
      *place = {x, y, yaw};
      return true;
    }
    std::cout << "Please give two numbers (and optionally a third, the heading in rad).\n";
  }
}

int Run() {
  ros::NodeHandle nh;
  stand_in_line_ros::NodeParams params(ros::NodeHandle("~"));
  const auto scenario_path = params.Get<std::string>("scenario", "");
  stand_in_line::Pose2 place;
  if (!scenario_path.empty()) {
    place = stand_in_line::sim::Scenario::Load(scenario_path).order_at;
  }
  const bool have_x = ros::NodeHandle("~").hasParam("x");
  place.x = params.Get("x", place.x);
  place.y = params.Get("y", place.y);
  place.yaw = params.Get("yaw", place.yaw);
  if (scenario_path.empty() && !have_x) {
    throw stand_in_line::OptionError("~scenario or ~x and ~y: give the place for the coffee");
  }
  const auto order = params.Get<std::string>("order", "");
  const bool automatic = params.Get("auto", false);
  const double wait = params.Get("server_wait_s", 60.0);
  const auto frame = params.Get<std::string>("map_frame", "map");
  params.Finish();

  if (!automatic && !AskPlace(&place)) return 1;
  Client client(nh, "buy_coffee", true);
  if (!stand_in_line_ros::WaitForActionServer(client, wait, "order_coffee", "buy_coffee")) return 1;
  stand_in_line_msgs::BuyCoffeeGoal goal;
  goal.deliver_to.header.frame_id = frame;
  goal.deliver_to.header.stamp = ros::Time::now();
  goal.deliver_to.pose = stand_in_line_ros::ToRos(place);
  goal.order = order;
  const ros::Time start = ros::Time::now();
  std::printf("[%8.1f s] order: %s to (%.2f, %.2f)\n", start.toSec(),
              order.empty() ? "coffee" : order.c_str(), place.x, place.y);
  std::fflush(stdout);
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [](const stand_in_line_msgs::BuyCoffeeFeedbackConstPtr& f) {
                    std::printf("[%8.1f s] step %d %s: %s\n", ros::Time::now().toSec(), f->step,
                                f->state.c_str(), f->detail.c_str());
                    std::fflush(stdout);
                  });
  // Its last line, "order_coffee: result: delivered", is what scripts/coffee_run.sh looks for.
  return stand_in_line_ros::FollowGoal(client, start, "order_coffee", "delivered", "not delivered");
}

}  // namespace

int main(int argc, char** argv) {
  return stand_in_line_ros::RunGoalSender(argc, argv, "order_coffee", Run);
}
