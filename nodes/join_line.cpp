// join_line: sends the robot to stand in a scenario's line (paper §3.2), as order_coffee sends
// it for a coffee, and follows the action to its end. For a line that feeds several servers
// (banks, airports: data/scenarios/feeds.yaml) the goal names them, and the robot, at the head,
// goes to whichever servers_free shows free.
//
//   rosrun stand_in_line join_line _site:=data/scenarios/feeds.yaml [_line:=queue]
//   roslaunch stand_in_line line_run.launch scenario:=...    # the sim, the modules and this
//
// Sends a stand_in_line_msgs/StandInLine goal (ros/errand_node.h LineGoalOf) to the action
// `stand_in_line` and prints each feedback with the ROS (sim) time, then the result and, last,
// the line "join_line: result: served" (or "... not served"). Exit status: 0 when the action
// succeeded, 1 otherwise (failed, rejected, no server, shut down, or a bad parameter).
// Parameters (private; an unknown one is an error):
//   ~site           a site file or a simulator scenario (required): its service points (map frame)
//   ~line           the service point whose line to join (default: the scenario's first line;
//                   a fed server is not a line)
//   ~server_wait_s  [s] wall time to wait for the action server (default 60)
//   ~map_frame      frame of the scenario's coordinates (default "map")

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include "stand_in_line/robot/site.h"
#include "stand_in_line/ros/errand_node.h"
#include "stand_in_line/ros/goal_sender.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line_msgs/StandInLineAction.h"

namespace {

using Client = actionlib::SimpleActionClient<stand_in_line_msgs::StandInLineAction>;

int Run() {
  ros::NodeHandle nh;
  stand_in_line_ros::NodeParams params(ros::NodeHandle("~"));
  const auto site_path = params.Require<std::string>("site");
  const auto line_name = params.Get<std::string>("line", "");
  const double wait = params.Get("server_wait_s", 60.0);
  const auto frame = params.Get<std::string>("map_frame", "map");
  params.Finish();
  const stand_in_line::robot::Site site = stand_in_line::robot::Site::FromScenarioFile(site_path);
  const std::vector<int> lines = site.Lines();
  if (lines.empty()) throw stand_in_line::OptionError(site_path + ": no line to join");
  int line = lines.front();
  if (!line_name.empty()) {
    line = site.Find(line_name);
    if (line < 0 || std::find(lines.begin(), lines.end(), line) == lines.end()) {
      std::string names;
      for (const int i : lines) names += (names.empty() ? "" : ", ") + site.service_points[i].name;
      throw stand_in_line::OptionError("~line: '" + line_name + "' is not a line of " + site_path +
                                       " (lines: " + names + ")");
    }
  }
  const stand_in_line_msgs::StandInLineGoal goal = stand_in_line_ros::LineGoalOf(site, line, frame);

  Client client(nh, "stand_in_line", true);
  if (!stand_in_line_ros::WaitForActionServer(client, wait, "join_line", "stand_in_line")) return 1;
  const ros::Time start = ros::Time::now();
  std::printf("[%8.1f s] join the line at %s (%.2f, %.2f)%s\n", start.toSec(),
              site.service_points[line].name.c_str(), goal.service.point.x, goal.service.point.y,
              goal.servers.empty()
                  ? ""
                  : (", served at " + std::to_string(goal.servers.size()) + " servers").c_str());
  std::fflush(stdout);
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [](const stand_in_line_msgs::StandInLineFeedbackConstPtr& f) {
                    std::printf("[%8.1f s] %s, %d ahead\n", ros::Time::now().toSec(),
                                f->state.c_str(), f->place_in_line);
                    std::fflush(stdout);
                  });
  return stand_in_line_ros::FollowGoal(client, start, "join_line", "served", "not served");
}

}  // namespace

int main(int argc, char** argv) {
  return stand_in_line_ros::RunGoalSender(argc, argv, "join_line", Run);
}
