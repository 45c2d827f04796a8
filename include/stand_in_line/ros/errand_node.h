#pragma once

// The behaviour nodes: the robot's Errand (robot/errand.h) served as an actionlib action, one
// node class for both (ErrandNode<Action>):
//
//   stand_in_line  action stand_in_line, stand_in_line/StandInLineAction: the paper's §3.2
//     goal      service (PointStamped, any frame tf can bring to ~map_frame) and line_direction
//               [rad, in the service's frame]; for a line that feeds several servers, servers
//               (their poses in the same frame: the head waits at service and goes to whichever
//               servers_free says is free). The line is viewed from the side the robot is on.
//     feedback  state (behavior/stand_in_line.h ToString(LineState)), place_in_line (people
//               ahead; -1 = not in line yet), every cycle the state or place changes
//   coffee_task    action buy_coffee, stand_in_line/BuyCoffeeAction: the paper's Table 2
//     goal      deliver_to (PoseStamped, any frame tf brings to ~map_frame): where the order was
//               given and the cup goes; order (empty = "coffee")
//     feedback  step (Table 2, 1-8: behavior::TableStep), state (e.g.
//               "stand_in_line/in_line"), detail (the state's reason), when the state changes
//     its legs (navigate to the counter and back) go to the move_base action (the navigation
//     node): SUCCEEDED = arrived, ABORTED/REJECTED = navigation failed; LOST (the navigation
//     node died) or no server = the leg is sent again once move_base is back (the robot waits,
//     and the errand's time-outs run), failed after ~move_base_wait_s without it; while a leg runs
//     this node sends no cmd_vel. The counters come from the site (~site). Both nodes send the
//     short goals robot::Errand routes (robot/motion.h) to move_base the same way.
// Both: a goal with a non-finite value or an unknown frame is rejected with the reason in the
// result (and one logged line); a new goal preempts the active one; a cancel stops the robot;
// the result's success and reason say how it ended. Without the robot's pose (BehaviorIo::Sense)
// the robot stops and the errand's time-outs still run (robot::Errand::StepUnsensed): the goal
// is aborted when one expires, or after config/robot.yaml's sensing_timeout_s without a pose
// ("no robot pose (map -> base_link) for 10 s: is navigation running?"). Without detections
// (no people message for BehaviorIo::kPeopleSilentS) while the errand waits for one (choosing
// the line, looking) the robot stops too, but the state's clock is held
// (robot::Errand::StepWithoutDetections): a stereo_vision that restarts resumes the look; one
// gone for sensing_timeout_s more ends the goal ("no people message for 10 s: is stereo_vision
// running?").
// Topics and tf: ros/behavior_io.h (people, scan, sonar/<i>, bump, speech/answer, speech/done,
// servers_free, cup_holder/image_raw in; cmd_vel, pan_tilt/command, speech/say, line_state,
// line_markers, navigation/hold_localization and stereo/enable out: true while the errand is at
// the line and, for stereo, looks through the stereo pair, robot::Errand::AtLine / Camera).
// line_state's robot_place: people ahead in line, 0 while ordering and waiting for the cup at the
// head, -1 otherwise.
// /diagnostics: "<node>: errand" (ros/diagnostics.h): OK idle or the errand's state, WARN while it
// waits without a robot pose or for the move_base server.
// Parameters (private; an unknown one is an error):
//   ~package_root  the package folder (default: found above the working directory): the robot's
//                  configuration (robot::RobotConfig: config/robot.yaml, behavior.yaml, ...)
//   ~robot, ~stand_in_line, ~coffee_task, ~line_model  config/robot.yaml's and
//                  config/behavior.yaml's sections, when both are loaded with <rosparam
//                  command="load">: read key by key instead of those two files (absent
//                  sections: defaults); perception, navigation and personal space stay files
//   dynamic_reconfigure (cfg/LineModel.cfg): the line model's tolerances, live (the running
//                  errand's from its next cycle)
//   ~rate_hz       behaviour cycles per second of ROS time, in [1, 100] (default 10: the
//                  trials' 0.1 s)
//   ~site          the site file (robot/site.h), or a simulator scenario (its site is used):
//                  coffee_task (required): its points of service are the counters; both: its map
//                  routes the behaviour's short goals (robot::ShortGoalRouter: a far one, or
//                  one whose straight way a wall or table blocks, goes to move_base as a leg).
//                  Without it stand_in_line drives every goal directly
//   ~move_base_wait_s  with ~site: [s] of ROS time in [0, 600], how long a leg waits for the
//                  move_base server (at start-up, or after the navigation node died) before it
//                  fails (default 30)
//   and BehaviorIo's: ~map_frame, ~base_frame, ~sonar_count, ~pan_joint, ~tilt_joint

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/action_server.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include "stand_in_line/LineModelConfig.h"
#include "stand_in_line/common/format.h"
#include "stand_in_line/common/option_fields.h"
#include "stand_in_line/robot/errand.h"
#include "stand_in_line/robot/motion.h"
#include "stand_in_line/robot/robot_config.h"
#include "stand_in_line/robot/site.h"
#include "stand_in_line/ros/behavior_io.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/diagnostics.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"
#include "stand_in_line/ros/reconfigure.h"
#include "stand_in_line_msgs/BuyCoffeeAction.h"
#include "stand_in_line_msgs/StandInLineAction.h"

namespace stand_in_line_ros {

// The goal that joins line `line` of `site` (an index into its service points, a line people
// queue in, not a fed server): its point of service and direction, and the servers it feeds, in
// frame `frame` (the site's map). Throws std::out_of_range for another index.
stand_in_line_msgs::StandInLineGoal LineGoalOf(const stand_in_line::robot::Site& site, int line,
                                               const std::string& frame = "map");

// The robot's configuration from ~package_root (default: found above the working directory).
stand_in_line::robot::RobotConfig LoadRobotConfig(NodeParams* params);
// The IO options of that configuration (go-to-goal gains, detection range).
BehaviorIoOptions IoOptionsOf(const stand_in_line::robot::RobotConfig& config, bool cup_camera);

// What a goal asks of the errand, in the map frame.
struct ErrandGoal {
  stand_in_line::behavior::StandInLineTask task;
  std::optional<stand_in_line::behavior::Order> order;
  std::string description;  // for the log
};

// Per action: its names, its goal read into the map frame, its feedback.
template <typename Action>
struct ErrandAction;

template <>
struct ErrandAction<stand_in_line_msgs::StandInLineAction> {
  using Goal = stand_in_line_msgs::StandInLineGoal;
  using Feedback = stand_in_line_msgs::StandInLineFeedback;
  using Result = stand_in_line_msgs::StandInLineResult;
  static constexpr const char* kNode = "stand_in_line";
  static constexpr const char* kAction = "stand_in_line";
  static constexpr stand_in_line::robot::Errand::Kind kKind =
      stand_in_line::robot::Errand::Kind::kLine;
  static std::string Frame(const Goal& goal) { return goal.service.header.frame_id; }
  // The goal's own values; throws std::invalid_argument naming what is wrong.
  static void Check(const Goal& goal);
  // A checked goal: `frame`, the goal frame's pose in the map; `robot`, the robot's (map).
  static ErrandGoal Read(const Goal& goal, const stand_in_line::Pose2& frame,
                         const stand_in_line::Pose2& robot, const stand_in_line::robot::Site* site);
  static Feedback FeedbackOf(const stand_in_line::robot::ErrandDecision& d);
  // Feedback is sent when this changes.
  static std::string FeedbackKey(const stand_in_line::robot::ErrandDecision& d) {
    return d.state + "#" + std::to_string(d.place);
  }
};

template <>
struct ErrandAction<stand_in_line_msgs::BuyCoffeeAction> {
  using Goal = stand_in_line_msgs::BuyCoffeeGoal;
  using Feedback = stand_in_line_msgs::BuyCoffeeFeedback;
  using Result = stand_in_line_msgs::BuyCoffeeResult;
  static constexpr const char* kNode = "coffee_task";
  static constexpr const char* kAction = "buy_coffee";
  static constexpr stand_in_line::robot::Errand::Kind kKind =
      stand_in_line::robot::Errand::Kind::kCoffee;
  static std::string Frame(const Goal& goal) { return goal.deliver_to.header.frame_id; }
  static void Check(const Goal& goal);
  static ErrandGoal Read(const Goal& goal, const stand_in_line::Pose2& frame,
                         const stand_in_line::Pose2& robot, const stand_in_line::robot::Site* site);
  static Feedback FeedbackOf(const stand_in_line::robot::ErrandDecision& d);
  static std::string FeedbackKey(const stand_in_line::robot::ErrandDecision& d) { return d.state; }
};

template <typename Action>
class ErrandNode {
 public:
  ErrandNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Traits = ErrandAction<Action>;
  using Server = actionlib::ActionServer<Action>;
  using GoalHandle = typename Server::GoalHandle;
  using MoveBase = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;
  static constexpr bool kCoffee = Traits::kKind == stand_in_line::robot::Errand::Kind::kCoffee;

  void OnGoal(GoalHandle goal);
  void OnCancel(GoalHandle goal);
  void OnTimer(const ros::TimerEvent& event);
  // Ends the goal; a failure's reason gets what the errand lacks (BehaviorIo::MissingModules)
  // unless `reason` names it already (`name_missing` false).
  void Finish(bool success, const std::string& reason, bool name_missing = true);
  // The goal is over: drop it and the errand, stop the base, leave the line phase.
  void Release();
  // The leg running: reached, or given up (move_base's state).
  // `why`: move_base's text when the leg was aborted or rejected.
  void LegOutcome(bool* arrived, bool* failed, std::string* why);
  // Sends `goal` to move_base when it is a new leg; false when no server came.
  bool SendLeg(const stand_in_line::Pose2& goal);
  void CancelLeg();

  stand_in_line::robot::RobotConfig config_;
  std::optional<stand_in_line::robot::Site> site_;  // coffee: the counters
  std::optional<stand_in_line::social::LineModel> model_;
  std::unique_ptr<BehaviorIo> io_;
  std::optional<stand_in_line::robot::Errand> errand_;
  std::optional<stand_in_line::behavior::Order> order_;  // not yet handed to the errand
  std::optional<GoalHandle> active_;
  int service_ = 0;  // the chosen line (the errand's last decision)
  std::string last_feedback_, last_state_;
  std::optional<stand_in_line::Pose2> leg_;  // the move_base goal running
  bool leg_failed_ = false;
  std::string leg_failure_;  // why the leg failed (move_base's text, or no server)
  std::optional<ros::Time> waiting_for_server_;  // since when a leg waits for move_base
  double move_base_wait_s_ = 30;
  double next_cup_frame_ = 0;  // [s] ROS time
  std::unique_ptr<MoveBase> move_base_;
  std::unique_ptr<Server> server_;
  ros::Timer timer_;
  std::string not_sensing_;  // why the last cycle could not sense ("" when it could)
  std::unique_ptr<NodeDiagnostics> health_;
  std::unique_ptr<Reconfigure<stand_in_line::LineModelConfig>> reconfigure_;
};

// --- implementation ---------------------------------------------------------------------------

template <typename Action>
ErrandNode<Action>::ErrandNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  NodeParams params(private_nh);
  config_ = LoadRobotConfig(&params);
  model_.emplace(config_.space, config_.line_model);
  const double rate = params.GetInRange("rate_hz", 10.0, 1.0, 100.0);
  // The site: the coffee errand's counters; for both, the map its short goals are routed on.
  const auto site = kCoffee ? params.Require<std::string>("site")
                            : params.Get<std::string>("site", std::string());
  if (!site.empty()) {
    site_ = stand_in_line::robot::Site::FromScenarioFile(site);
    if (site_->Lines().empty()) throw stand_in_line::OptionError(site + ": no line to stand in");
    move_base_wait_s_ = params.GetInRange("move_base_wait_s", move_base_wait_s_, 0.0, 600.0);
  }
  io_ = std::make_unique<BehaviorIo>(nh, &params, IoOptionsOf(config_, kCoffee));
  params.Finish(ReconfigureNames<stand_in_line::LineModelConfig>());
  if (site_) move_base_ = std::make_unique<MoveBase>(nh, "move_base", true);
  server_ = std::make_unique<Server>(
      nh, Traits::kAction, [this](GoalHandle g) { OnGoal(std::move(g)); },
      [this](GoalHandle g) { OnCancel(std::move(g)); }, false);
  server_->start();
  // The fields cfg/LineModel.cfg tunes, both ways.
  const auto bind = [](stand_in_line::LineModelConfig& c, stand_in_line::social::LineOptions& o,
                       bool to_options) {
    BindField(c.head_tolerance_m, o.head_tolerance_m, to_options);
    BindField(c.distance_tolerance_m, o.distance_tolerance_m, to_options);
    BindField(c.facing_tolerance_rad, o.facing_tolerance_rad, to_options);
    BindField(c.max_bend_rad, o.max_bend_rad, to_options);
    BindField(c.at_service_m, o.at_service_m, to_options);
    BindField(c.occupied_join_m, o.occupied_join_m, to_options);
  };
  stand_in_line::LineModelConfig shown;
  bind(shown, config_.line_model, false);
  reconfigure_ = std::make_unique<Reconfigure<stand_in_line::LineModelConfig>>(
      private_nh, shown,
      [this, bind](stand_in_line::LineModelConfig c) {
        stand_in_line::social::LineOptions next = config_.line_model;
        bind(c, next, true);
        // Validates: throws, changing nothing, when bad (built before the old one goes).
        stand_in_line::social::LineModel model(config_.space, next);
        model_.emplace(std::move(model));
        config_.line_model = next;
        if (errand_) errand_->SetLineModel(*model_);
      },
      std::string(Traits::kNode) + ": the line model's tolerances");
  timer_ = nh.createTimer(ros::Duration(1.0 / rate), &ErrandNode::OnTimer, this);
  health_ = std::make_unique<NodeDiagnostics>(nh, private_nh, "behaviour");
  health_->Add("errand", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    using diagnostic_msgs::DiagnosticStatus;
    if (!active_ || !errand_) {
      status.summary(DiagnosticStatus::OK, "idle: waiting for a goal");
    } else if (!not_sensing_.empty()) {
      status.summary(DiagnosticStatus::WARN, "waiting: " + not_sensing_);
    } else if (waiting_for_server_) {
      status.summary(DiagnosticStatus::WARN, "waiting for the move_base server");
    } else {
      status.summary(DiagnosticStatus::OK, last_state_.empty() ? "running" : last_state_);
    }
    status.add("state", last_state_);
    status.add("leg running", leg_ ? "true" : "false");
  });
  ROS_INFO("%s: action server %s ready, %.0f Hz", Traits::kNode, Traits::kAction, rate);
}

template <typename Action>
void ErrandNode<Action>::OnGoal(GoalHandle goal) {
  typename Traits::Result result;
  const auto reject = [&](const std::string& why) {
    result.success = false;
    result.reason = "goal rejected: " + why;
    ROS_ERROR("%s: %s", Traits::kNode, result.reason.c_str());
    goal.setRejected(result, result.reason);
  };
  const typename Traits::Goal& g = *goal.getGoal();
  const std::string frame = Traits::Frame(g).empty() ? io_->map_frame() : Traits::Frame(g);
  ErrandGoal read;
  try {
    // The goal's own values first (a NaN is refused as such, whatever tf has), then its frame.
    Traits::Check(g);
  } catch (const std::exception& e) {
    reject(e.what());
    return;
  }
  try {
    const stand_in_line::Pose2 frame_in_map =
        frame == io_->map_frame() ? stand_in_line::Pose2{}
                                  : FromRos(io_->tf().lookupTransform(
                                        io_->map_frame(), frame, ros::Time(0), ros::Duration(0.5)));
    // The robot's pose may lag the first goal by a few cycles at start-up: wait for it briefly.
    const stand_in_line::Pose2 robot = FromRos(io_->tf().lookupTransform(
        io_->map_frame(), io_->base_frame(), ros::Time(0), ros::Duration(2.0)));
    read = Traits::Read(g, frame_in_map, robot, site_ ? &*site_ : nullptr);
    errand_.emplace(Traits::kKind, config_, read.task, site_ ? &site_->map : nullptr);
  } catch (const tf2::TransformException& e) {
    reject("no transform from '" + frame + "' to '" + io_->map_frame() + "': " + e.what());
    return;
  } catch (const std::exception& e) {
    reject(e.what());
    return;
  }
  if (active_) {
    typename Traits::Result preempted;
    preempted.reason = "preempted by a new goal";
    active_->setCanceled(preempted, preempted.reason);
  }
  CancelLeg();
  goal.setAccepted();
  active_ = goal;
  order_ = read.order;
  service_ = 0;
  last_feedback_.clear();
  last_state_.clear();
  next_cup_frame_ = 0;
  ROS_INFO("%s: goal accepted: %s", Traits::kNode, read.description.c_str());
}

template <typename Action>
void ErrandNode<Action>::OnCancel(GoalHandle goal) {
  if (!active_ || !(*active_ == goal)) return;
  typename Traits::Result result;
  result.reason = "canceled";
  goal.setCanceled(result, result.reason);
  Release();
}

template <typename Action>
void ErrandNode<Action>::Release() {
  active_.reset();
  errand_.reset();
  CancelLeg();
  io_->Stop();
  io_->SetPhase(false, false);
}

template <typename Action>
void ErrandNode<Action>::Finish(bool success, const std::string& reason, bool name_missing) {
  typename Traits::Result result;
  result.success = success;
  result.reason = reason;
  // A failure names the module it lacked, if one is gone ("look: time-out after 5 s (no people
  // message for 6.0 s while looking: is stereo_vision running?)").
  const std::string missing =
      success || !name_missing ? std::string() : io_->MissingModules(ros::Time::now());
  if (!missing.empty()) result.reason += " (" + missing + ")";
  if (success) {
    active_->setSucceeded(result, result.reason);
  } else {
    active_->setAborted(result, result.reason);
  }
  ROS_INFO("%s: %s: %s", Traits::kNode, success ? "succeeded" : "failed", result.reason.c_str());
  Release();
}

template <typename Action>
void ErrandNode<Action>::CancelLeg() {
  if (leg_ && move_base_ && move_base_->isServerConnected()) move_base_->cancelGoal();
  leg_.reset();
  leg_failed_ = false;
}

template <typename Action>
bool ErrandNode<Action>::SendLeg(const stand_in_line::Pose2& goal) {
  if (!stand_in_line::robot::GoalMoved(leg_, goal)) return true;
  if (!move_base_) return false;  // no site, no legs (the errand then plans none)
  // Without a server (not up yet, or the navigation node died and is respawning) the leg waits,
  // cycle by cycle, without blocking the timer: the errand's own time-outs keep running.
  if (!move_base_->isServerConnected()) {
    const ros::Time now = ros::Time::now();
    if (!waiting_for_server_) {
      waiting_for_server_ = now;
      ROS_WARN("%s: no move_base action server: waiting up to %.0f s for it", Traits::kNode,
               move_base_wait_s_);
    }
    if ((now - *waiting_for_server_).toSec() > move_base_wait_s_) {
      ROS_ERROR("%s: no move_base action server after %.0f s", Traits::kNode, move_base_wait_s_);
      leg_failure_ = "no move_base action server for " +
                     stand_in_line::FormatFixed(move_base_wait_s_, 0) +
                     " s: is navigation running?";
      waiting_for_server_.reset();
      return false;
    }
    return true;
  }
  if (waiting_for_server_) {
    ROS_INFO("%s: move_base is there: sending the leg", Traits::kNode);
    waiting_for_server_.reset();
  }
  move_base_msgs::MoveBaseGoal g;
  g.target_pose.header.frame_id = io_->map_frame();
  g.target_pose.header.stamp = ros::Time::now();
  g.target_pose.pose = ToRos(goal);
  move_base_->sendGoal(g);
  leg_ = goal;
  leg_failed_ = false;
  leg_failure_.clear();
  ROS_INFO("%s: move_base to (%.2f, %.2f, %.2f rad)", Traits::kNode, goal.x, goal.y, goal.yaw);
  return true;
}

template <typename Action>
void ErrandNode<Action>::LegOutcome(bool* arrived, bool* failed, std::string* why) {
  const actionlib::SimpleClientGoalState s = move_base_->getState();
  *arrived = s == actionlib::SimpleClientGoalState::SUCCEEDED;
  *failed = false;
  // The navigation node died with the goal (LOST), or is gone: not a failed leg. Forget it, so
  // that SendLeg sends it again when move_base is back (or fails after ~move_base_wait_s).
  if (s == actionlib::SimpleClientGoalState::LOST ||
      (!*arrived && !move_base_->isServerConnected())) {
    ROS_WARN(
        "%s: move_base lost the leg (is navigation running?): sending it again when it is back",
        Traits::kNode);
    leg_.reset();
    leg_failed_ = false;
    *arrived = false;
    return;
  }
  if (s == actionlib::SimpleClientGoalState::ABORTED ||
      s == actionlib::SimpleClientGoalState::REJECTED) {
    if (!leg_failed_) {
      ROS_WARN("%s: move_base: %s: %s", Traits::kNode, s.toString().c_str(), s.getText().c_str());
      leg_failure_ = s.getText();
    }
    leg_failed_ = true;
  }
  *failed = leg_failed_;
  *why = leg_failure_;
}

template <typename Action>
void ErrandNode<Action>::OnTimer(const ros::TimerEvent& /*event*/) {
  if (!active_ || !errand_) {
    io_->SetPhase(false, false);
    return;
  }
  const ros::Time now = ros::Time::now();
  stand_in_line::robot::ErrandInput in;
  std::string why, detail;
  if (!io_->Sense(now, &in.sensing, &why, &detail)) {
    not_sensing_ = why;
    ROS_WARN_THROTTLE(5.0, "%s: waiting: %s: %s", Traits::kNode, why.c_str(), detail.c_str());
    io_->Stop();
    // The errand decides (its time-outs run, sensing lost too long ends it); the node reports.
    const stand_in_line::robot::ErrandDecision d =
        errand_->StepUnsensed(now.toSec(), why, "is navigation running?");
    if (d.failed) Finish(false, d.reason);
    return;
  }
  io_->SetPhase(errand_->HoldsLocalization(in.sensing.robot),
                errand_->Camera() == stand_in_line::behavior::CoffeeCamera::kStereo);
  if (errand_->WaitsForDetection() && io_->DetectionsStopped(now)) {
    // stereo_vision is gone (or restarting): wait for it with the look's clock held. (Sense
    // logs the silence.)
    constexpr const char* kMissing = "no people message";
    not_sensing_ = kMissing;
    io_->Stop();
    const stand_in_line::robot::ErrandDecision d =
        errand_->StepWithoutDetections(now.toSec(), kMissing, "is stereo_vision running?");
    if (d.failed) Finish(false, d.reason, false);
    return;
  }
  not_sensing_.clear();
  const stand_in_line::behavior::ServicePoint& service = errand_->Task().services.at(service_);
  // A line that feeds several servers: which of the chosen line's are free (servers_free).
  in.sensing.servers_free = io_->ServersFree(service);
  in.order = std::exchange(order_, std::nullopt);
  in.speech_done = io_->SpeechDone();
  const std::optional<cv::Mat> cup = io_->TakeCupImage();
  if (errand_->Camera() == stand_in_line::behavior::CoffeeCamera::kCupHolder && cup &&
      in.sensing.time >= next_cup_frame_) {
    in.camera = *cup;
    next_cup_frame_ = in.sensing.time + config_.loop.perception_period_s;
  }
  if (leg_) {
    LegOutcome(&in.navigation_arrived, &in.navigation_failed, &in.navigation_failure);
  } else if (leg_failed_) {
    in.navigation_failed = true;  // a leg that could not be sent (no move_base in time)
    in.navigation_failure = leg_failure_;
    leg_failed_ = false;
  }
  stand_in_line::robot::ErrandDecision d;
  try {
    d = errand_->Step(in);
  } catch (const std::exception& e) {
    Finish(false, std::string("the errand threw: ") + e.what());
    return;
  }
  if (d.leg && d.goal) {
    if (!SendLeg(*d.goal)) leg_failed_ = true;
  } else {
    if (leg_) CancelLeg();
    waiting_for_server_.reset();
  }
  io_->Act(d.goal, d.velocity, d.pan_tilt, d.speech, in.sensing.robot, !d.leg);
  if (d.line_state) service_ = d.service;
  io_->PublishLine(errand_->Line().line(), errand_->Task().services.at(service_), d.state, *model_,
                   in.sensing.robot, d.place, d.server, now);
  const std::string key = Traits::FeedbackKey(d);
  if (key != last_feedback_) {
    active_->publishFeedback(Traits::FeedbackOf(d));
    last_feedback_ = key;
  }
  if (d.state != last_state_) {
    ROS_INFO("%s: %s: %s", Traits::kNode, d.state.c_str(), d.why.c_str());
    last_state_ = d.state;
  }
  if (d.failed) {
    Finish(false, d.reason);
  } else if (d.done) {
    Finish(true, d.reason);
  }
}

}  // namespace stand_in_line_ros
