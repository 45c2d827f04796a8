#include "stand_in_line/ros/stand_in_line_node.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <geometry_msgs/PointStamped.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "stand_in_line/ros/conversions.h"

namespace stand_in_line_ros {

using stand_in_line::behavior::LineState;
using stand_in_line::behavior::StandInLine;

stand_in_line::StandInLineGoal LineGoalOf(const stand_in_line::sim::Scenario& scenario, int line,
                                          const std::string& frame) {
  const std::vector<int> lines = scenario.Lines();
  if (std::find(lines.begin(), lines.end(), line) == lines.end()) {
    throw std::out_of_range("service point " + std::to_string(line) + " is not a line");
  }
  const stand_in_line::sim::ServicePointSpec& sp = scenario.service_points[line];
  stand_in_line::StandInLineGoal goal;
  goal.service.header.frame_id = frame;
  goal.service.point.x = sp.pose.x;
  goal.service.point.y = sp.pose.y;
  goal.line_direction = sp.line_direction;
  for (const int server : scenario.Servers(line)) {
    goal.servers.push_back(ToPose2D(scenario.service_points[server].pose));
  }
  return goal;
}

stand_in_line::sim::TrialConfig LoadBehaviorConfig(NodeParams* params) {
  std::string root = params->Get<std::string>("package_root", "");
  if (root.empty()) root = stand_in_line::sim::FindPackageRoot(".");
  if (root.empty()) {
    throw stand_in_line::OptionError(params->handle().resolveName("package_root") +
                                     ": not set and no package.xml above the working directory");
  }
  return stand_in_line::sim::TrialConfig::Load(root);
}

BehaviorIoOptions IoOptionsOf(const stand_in_line::sim::TrialConfig& config, bool cup_camera) {
  BehaviorIoOptions o;
  o.go_to_goal = stand_in_line::sim::GoToGoalOptionsOf(config.robot_loop);
  o.max_detection_range_m = config.robot_loop.max_detection_range_m;
  o.cup_camera = cup_camera;
  return o;
}

StandInLineNode::StandInLineNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  NodeParams params(private_nh);
  config_ = LoadBehaviorConfig(&params);
  const double rate = params.Get("rate_hz", 10.0);
  if (!(rate > 0.0 && rate <= 100.0)) {
    throw stand_in_line::OptionError(private_nh.resolveName("rate_hz") + ": must be in (0, 100]");
  }
  model_.emplace(config_.space, config_.line_model);
  io_ = std::make_unique<BehaviorIo>(nh, &params, IoOptionsOf(config_, false));
  params.Finish();
  server_ = std::make_unique<Server>(
      nh, "stand_in_line", [this](Server::GoalHandle g) { OnGoal(std::move(g)); },
      [this](Server::GoalHandle g) { OnCancel(std::move(g)); }, false);
  server_->start();
  timer_ = nh.createTimer(ros::Duration(1.0 / rate), &StandInLineNode::OnTimer, this);
  ROS_INFO("stand_in_line: action server %s ready, %.0f Hz", "stand_in_line", rate);
}

void StandInLineNode::OnGoal(Server::GoalHandle goal) {
  stand_in_line::StandInLineResult result;
  const auto reject = [&](const std::string& why) {
    result.success = false;
    result.reason = "goal rejected: " + why;
    ROS_ERROR("stand_in_line: %s", result.reason.c_str());
    goal.setRejected(result, result.reason);
  };
  const stand_in_line::StandInLineGoal& g = *goal.getGoal();
  if (!std::isfinite(g.service.point.x) || !std::isfinite(g.service.point.y) ||
      !std::isfinite(g.line_direction)) {
    reject("service point and line_direction must be finite");
    return;
  }
  const std::string frame =
      g.service.header.frame_id.empty() ? io_->map_frame() : g.service.header.frame_id;
  stand_in_line::behavior::StandInLineTask task;
  try {
    const geometry_msgs::TransformStamped t =
        io_->tf().lookupTransform(io_->map_frame(), frame, ros::Time(0), ros::Duration(0.5));
    geometry_msgs::PointStamped in = g.service;
    in.header.frame_id = frame;
    in.header.stamp = t.header.stamp;
    geometry_msgs::PointStamped p;
    tf2::doTransform(in, p, t);
    stand_in_line::behavior::ServicePoint sp;
    sp.point = Eigen::Vector2d(p.point.x, p.point.y);
    sp.direction =
        stand_in_line::navigation::Wrap(g.line_direction + tf2::getYaw(t.transform.rotation));
    // View the line from the side the robot is on now (as the trials do from the start pose).
    const geometry_msgs::TransformStamped r =
        io_->tf().lookupTransform(io_->map_frame(), io_->base_frame(), ros::Time(0));
    sp.side = stand_in_line::social::SideOfLine(
        sp.point, sp.direction,
        Eigen::Vector2d(r.transform.translation.x, r.transform.translation.y));
    // A line that feeds several servers: where each serves, in the map frame.
    const stand_in_line::social::Pose2 frame_in_map{
        t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
    for (const geometry_msgs::Pose2D& server : g.servers) {
      if (!std::isfinite(server.x) || !std::isfinite(server.y) || !std::isfinite(server.theta)) {
        reject("servers must be finite");
        return;
      }
      sp.servers.push_back(stand_in_line::navigation::Compose(frame_in_map, FromRos(server)));
    }
    task.services.push_back(sp);
    line_.emplace(config_.line, *model_, task);
  } catch (const tf2::TransformException& e) {
    reject("no transform from '" + frame + "' to '" + io_->map_frame() + "': " + e.what());
    return;
  } catch (const std::exception& e) {
    reject(e.what());
    return;
  }
  if (active_) {
    stand_in_line::StandInLineResult preempted;
    preempted.reason = "preempted by a new goal";
    active_->setCanceled(preempted, preempted.reason);
  }
  task_ = task;
  service_ = 0;
  goal.setAccepted();
  active_ = goal;
  last_state_.clear();
  last_place_ = -2;
  ROS_INFO(
      "stand_in_line: goal accepted: service (%.2f, %.2f) in %s, line direction %.2f rad, "
      "%zu servers",
      task.services[0].point.x(), task.services[0].point.y(), io_->map_frame().c_str(),
      task.services[0].direction, task.services[0].servers.size());
}

void StandInLineNode::OnCancel(Server::GoalHandle goal) {
  if (!active_ || !(*active_ == goal)) return;
  stand_in_line::StandInLineResult result;
  result.reason = "canceled";
  goal.setCanceled(result, result.reason);
  Release();
}

void StandInLineNode::Release() {
  active_.reset();
  line_.reset();
  io_->Stop();
  io_->SetPhase(false, false);
}

void StandInLineNode::Finish(bool success, const std::string& reason) {
  stand_in_line::StandInLineResult result;
  result.success = success;
  result.reason = reason;
  if (success) {
    active_->setSucceeded(result, reason);
  } else {
    active_->setAborted(result, reason);
  }
  ROS_INFO("stand_in_line: %s: %s", success ? "succeeded" : "failed", reason.c_str());
  Release();
}

void StandInLineNode::OnTimer(const ros::TimerEvent& /*event*/) {
  if (!active_ || !line_) {
    io_->SetPhase(false, false);
    return;
  }
  stand_in_line::behavior::StandInLineInput in;
  std::string why;
  if (!io_->Sense(ros::Time::now(), &in, &why)) {
    ROS_WARN_THROTTLE(5.0, "stand_in_line: waiting: %s", why.c_str());
    io_->Stop();
    return;
  }
  io_->SetPhase(true, true);
  // A line that feeds several servers: which of them are free (servers_free).
  in.servers_free = io_->ServersFree(task_.services.at(service_));
  stand_in_line::behavior::StandInLineOutput out;
  try {
    out = line_->Step(in);
  } catch (const std::exception& e) {
    Finish(false, std::string("the behaviour threw: ") + e.what());
    return;
  }
  io_->Act(out.goal, out.velocity, out.pan_tilt, out.speech, in.robot);
  const int place =
      stand_in_line::behavior::InLineState(out.state) ? static_cast<int>(line_->line().size()) : -1;
  service_ = static_cast<size_t>(out.service);
  io_->PublishLine(line_->line(), task_.services.at(service_), out.state_name, *model_, in.robot,
                   place, out.server, ros::Time::now());
  if (out.state_name != last_state_ || place != last_place_) {
    stand_in_line::StandInLineFeedback feedback;
    feedback.state = out.state_name;
    feedback.place_in_line = place;
    active_->publishFeedback(feedback);
    if (out.state_name != last_state_) {
      ROS_INFO("stand_in_line: %s: %s", out.state_name.c_str(), out.reason.c_str());
    }
    last_state_ = out.state_name;
    last_place_ = place;
  }
  if (out.failed) {
    Finish(false, out.reason);
  } else if (out.done) {
    Finish(true, out.reason);
  }
}

}  // namespace stand_in_line_ros
