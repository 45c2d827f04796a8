#include "stand_in_line/ros/coffee_task_node.h"

#include <cmath>
#include <utility>

#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/stand_in_line_node.h"
#include "stand_in_line/sim/scenario.h"

namespace stand_in_line_ros {

using stand_in_line::behavior::CoffeeState;
using stand_in_line::behavior::LineState;
using stand_in_line::social::Pose2;

int CoffeeStep(CoffeeState state, std::optional<LineState> line) {
  switch (state) {
    case CoffeeState::kWaitForOrder:
      return 1;
    case CoffeeState::kNavigateToCounter:
      return 2;
    case CoffeeState::kStandInLine:
      if (!line) return 3;
      switch (*line) {
        case LineState::kChooseLine:
        case LineState::kApproach:
        case LineState::kLook:
        case LineState::kMoveDownLine:
        case LineState::kFailed:
          return 3;
        case LineState::kTakeHead:
        case LineState::kEnterLine:
          return 4;
        default:
          return 5;
      }
    case CoffeeState::kPlaceOrder:
      return 6;
    case CoffeeState::kWaitForCup:
    case CoffeeState::kThank:
      return 7;
    case CoffeeState::kNavigateBack:
    case CoffeeState::kAnnounce:
    case CoffeeState::kDone:
      return 8;
    case CoffeeState::kFailed:
      break;
  }
  return 0;
}

CoffeeTaskNode::CoffeeTaskNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  NodeParams params(private_nh);
  config_ = LoadBehaviorConfig(&params);
  const std::string scenario_path = params.Require<std::string>("scenario");
  const stand_in_line::sim::Scenario scenario = stand_in_line::sim::Scenario::Load(scenario_path);
  task_ = stand_in_line::sim::TaskOf(scenario);
  task_.Validate();
  model_.emplace(config_.space, config_.line_model);
  const double rate = params.Get("rate_hz", 10.0);
  if (!(rate > 0.0 && rate <= 100.0)) {
    throw stand_in_line::OptionError(private_nh.resolveName("rate_hz") + ": must be in (0, 100]");
  }
  move_base_wait_s_ = params.Get("move_base_wait_s", move_base_wait_s_);
  io_ = std::make_unique<BehaviorIo>(nh, &params, IoOptionsOf(config_, true));
  params.Finish();
  move_base_ = std::make_unique<MoveBase>(nh, "move_base", true);
  server_ = std::make_unique<Server>(
      nh, "buy_coffee", [this](Server::GoalHandle g) { OnGoal(std::move(g)); },
      [this](Server::GoalHandle g) { OnCancel(std::move(g)); }, false);
  server_->start();
  timer_ = nh.createTimer(ros::Duration(1.0 / rate), &CoffeeTaskNode::OnTimer, this);
  ROS_INFO("coffee_task: action server buy_coffee ready; %zu counter(s) from %s",
           task_.services.size(), scenario_path.c_str());
}

void CoffeeTaskNode::OnGoal(Server::GoalHandle goal) {
  stand_in_line::BuyCoffeeResult result;
  const auto reject = [&](const std::string& why) {
    result.success = false;
    result.reason = "goal rejected: " + why;
    ROS_ERROR("coffee_task: %s", result.reason.c_str());
    goal.setRejected(result, result.reason);
  };
  const stand_in_line::BuyCoffeeGoal& g = *goal.getGoal();
  const geometry_msgs::Pose& p = g.deliver_to.pose;
  const double q2 = p.orientation.x * p.orientation.x + p.orientation.y * p.orientation.y +
                    p.orientation.z * p.orientation.z + p.orientation.w * p.orientation.w;
  if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(q2) ||
      std::abs(q2 - 1.0) > 1e-3) {
    reject("deliver_to must be a finite position with a unit quaternion");
    return;
  }
  const std::string frame =
      g.deliver_to.header.frame_id.empty() ? io_->map_frame() : g.deliver_to.header.frame_id;
  stand_in_line::behavior::Order order;
  try {
    const geometry_msgs::TransformStamped t =
        io_->tf().lookupTransform(io_->map_frame(), frame, ros::Time(0), ros::Duration(0.5));
    geometry_msgs::PoseStamped in = g.deliver_to;
    in.header.frame_id = frame;
    geometry_msgs::PoseStamped out;
    tf2::doTransform(in, out, t);
    order.user = Pose2{out.pose.position.x, out.pose.position.y, tf2::getYaw(out.pose.orientation)};
    order.item = g.order.empty() ? "coffee" : g.order;
    stand_in_line::behavior::StandInLine line(config_.line, *model_, task_);
    coffee_.emplace(config_.coffee, std::move(line));
    service_ = 0;
  } catch (const tf2::TransformException& e) {
    reject("no transform from '" + frame + "' to '" + io_->map_frame() + "': " + e.what());
    return;
  } catch (const std::exception& e) {
    reject(e.what());
    return;
  }
  if (active_) {
    stand_in_line::BuyCoffeeResult preempted;
    preempted.reason = "preempted by a new goal";
    active_->setCanceled(preempted, preempted.reason);
  }
  CancelLeg();
  goal.setAccepted();
  active_ = goal;
  order_ = order;
  last_state_.clear();
  next_cup_frame_ = 0;
  ROS_INFO("coffee_task: order of %s, deliver to (%.2f, %.2f) in %s", order.item.c_str(),
           order.user.x, order.user.y, io_->map_frame().c_str());
}

void CoffeeTaskNode::OnCancel(Server::GoalHandle goal) {
  if (!active_ || !(*active_ == goal)) return;
  stand_in_line::BuyCoffeeResult result;
  result.reason = "canceled";
  goal.setCanceled(result, result.reason);
  Release();
}

void CoffeeTaskNode::Release() {
  active_.reset();
  coffee_.reset();
  CancelLeg();
  io_->Stop();
  io_->SetPhase(false, false);
}

void CoffeeTaskNode::Finish(bool success, const std::string& reason) {
  stand_in_line::BuyCoffeeResult result;
  result.success = success;
  result.reason = reason;
  if (success) {
    active_->setSucceeded(result, reason);
  } else {
    active_->setAborted(result, reason);
  }
  ROS_INFO("coffee_task: %s: %s", success ? "delivered" : "failed", reason.c_str());
  Release();
}

void CoffeeTaskNode::CancelLeg() {
  if (leg_ && move_base_->isServerConnected()) move_base_->cancelGoal();
  leg_.reset();
  leg_failed_ = false;
}

void CoffeeTaskNode::Navigate(const Pose2& goal, bool* arrived, bool* failed) {
  *arrived = false;
  *failed = false;
  if (!leg_ || std::hypot(leg_->x - goal.x, leg_->y - goal.y) > 0.05 ||
      std::abs(stand_in_line::navigation::Wrap(leg_->yaw - goal.yaw)) > 0.05) {
    if (!move_base_->isServerConnected() &&
        !move_base_->waitForServer(ros::Duration(move_base_wait_s_))) {
      ROS_ERROR("coffee_task: no move_base action server after %.0f s", move_base_wait_s_);
      *failed = true;
      return;
    }
    move_base_msgs::MoveBaseGoal g;
    g.target_pose.header.frame_id = io_->map_frame();
    g.target_pose.header.stamp = ros::Time::now();
    g.target_pose.pose = ToRos(goal);
    move_base_->sendGoal(g);
    leg_ = goal;
    leg_failed_ = false;
    ROS_INFO("coffee_task: move_base to (%.2f, %.2f, %.2f rad)", goal.x, goal.y, goal.yaw);
    return;
  }
  const actionlib::SimpleClientGoalState s = move_base_->getState();
  if (s == actionlib::SimpleClientGoalState::SUCCEEDED) {
    *arrived = true;
  } else if (s == actionlib::SimpleClientGoalState::ABORTED ||
             s == actionlib::SimpleClientGoalState::REJECTED ||
             s == actionlib::SimpleClientGoalState::LOST) {
    if (!leg_failed_) ROS_WARN("coffee_task: move_base: %s", s.toString().c_str());
    leg_failed_ = true;
    *failed = true;
  }
}

void CoffeeTaskNode::OnTimer(const ros::TimerEvent& /*event*/) {
  if (!active_ || !coffee_) {
    io_->SetPhase(false, false);
    return;
  }
  const ros::Time now = ros::Time::now();
  stand_in_line::behavior::CoffeeTaskInput in;
  std::string why;
  if (!io_->Sense(now, &in.sensing, &why)) {
    ROS_WARN_THROTTLE(5.0, "coffee_task: waiting: %s", why.c_str());
    io_->Stop();
    return;
  }
  const CoffeeState before = coffee_->state();
  const bool at_line = stand_in_line::behavior::AtLine(before);
  // The stereo pair only while the errand looks through it (not while it orders and waits).
  io_->SetPhase(at_line, stand_in_line::behavior::CameraFor(before) ==
                             stand_in_line::behavior::CoffeeCamera::kStereo);
  if (!at_line) {  // perception serves the line (as in the trials): no people on the legs
    in.sensing.people.clear();
    in.sensing.fresh_detection = false;
  }
  // A line that feeds several servers: which of the chosen line's are free (servers_free).
  in.sensing.servers_free = io_->ServersFree(task_.services.at(service_));
  if (order_) in.order = std::exchange(order_, std::nullopt);
  in.speech_done = io_->SpeechDone();
  std::optional<cv::Mat> cup = io_->TakeCupImage();
  if (before == CoffeeState::kWaitForCup && cup && in.sensing.time >= next_cup_frame_) {
    in.camera = *cup;
    next_cup_frame_ = in.sensing.time + config_.robot_loop.perception_period_s;
  }
  // The navigation leg's outcome, from the last cycle's goal.
  if (leg_) {
    bool arrived = false, failed = false;
    Navigate(*leg_, &arrived, &failed);
    in.navigation_arrived = arrived;
    in.navigation_failed = failed;
  }
  stand_in_line::behavior::CoffeeTaskOutput out;
  try {
    out = coffee_->Step(in);
  } catch (const std::exception& e) {
    Finish(false, std::string("the errand threw: ") + e.what());
    return;
  }
  const bool leg =
      out.state == CoffeeState::kNavigateToCounter || out.state == CoffeeState::kNavigateBack;
  if (leg && out.goal) {
    bool arrived = false, failed = false;
    Navigate(*out.goal, &arrived, &failed);
  } else if (leg_) {
    CancelLeg();
  }
  io_->Act(out.goal, out.velocity, out.pan_tilt, out.speech, in.sensing.robot, !leg);

  std::string state = out.state_name;
  std::string detail = out.reason;
  std::optional<LineState> line_state;
  int place = -1;
  if (out.line) {
    state += "/" + out.line->state_name;
    detail = out.line->reason;
    line_state = out.line->state;
    if (stand_in_line::behavior::InLineState(out.line->state)) {
      place = static_cast<int>(coffee_->line().line().size());
    }
  } else if (out.state == CoffeeState::kPlaceOrder || out.state == CoffeeState::kWaitForCup ||
             out.state == CoffeeState::kThank) {
    place = 0;  // at the head, being served
  }
  if (out.line) service_ = static_cast<size_t>(out.line->service);
  const std::optional<int> server =
      out.line && out.state == CoffeeState::kStandInLine ? out.line->server : std::nullopt;
  io_->PublishLine(coffee_->line().line(), task_.services.at(service_), state, *model_,
                   in.sensing.robot, place, server, now);
  if (state != last_state_) {
    stand_in_line::BuyCoffeeFeedback feedback;
    feedback.step = static_cast<uint8_t>(CoffeeStep(out.state, line_state));
    feedback.state = state;
    feedback.detail = detail;
    active_->publishFeedback(feedback);
    ROS_INFO("coffee_task: step %d %s: %s", feedback.step, state.c_str(), detail.c_str());
    last_state_ = state;
  }
  if (out.failed) {
    Finish(false, out.reason);
  } else if (out.done) {
    Finish(true, out.reason);
  }
}

}  // namespace stand_in_line_ros
