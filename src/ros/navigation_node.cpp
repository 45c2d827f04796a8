#include "stand_in_line/ros/navigation_node.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseActionGoal.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "stand_in_line/robot/site.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/input_checks.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"

namespace stand_in_line_ros {

using stand_in_line::OptionError;
using stand_in_line::Pose2;
using stand_in_line::navigation::NavigationOptions;
using stand_in_line::navigation::Navigator;
using stand_in_line::navigation::NavState;
using stand_in_line::navigation::OccupancyMap;

NavigationNode::NavigationNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : tf_listener_(tf_buffer_) {
  NodeParams params(private_nh);
  const auto map_path = params.Get<std::string>("map", "");
  const auto site_path = params.Get<std::string>("site", "");
  const auto initial = params.Get<std::vector<double>>("initial_pose", {});
  saved_with_odom_ = params.Get<std::vector<double>>("initial_pose_odom", {});
  const auto save_pose_period = params.GetInRange<double>("save_pose_period_s", 0.5, 0.0, 60.0);
  spread_.x() = spread_.y() = params.GetInRange<double>("initial_spread_m", 0.1, 0.0, 10.0);
  spread_.z() = params.GetInRange<double>("initial_spread_rad", 0.05, 0.0, M_PI);
  auto config = params.Options(kNavigationSections);
  const int sonars = params.GetInRange<int>("sonars", 24, 0, 64);
  base_frame_ = params.Get<std::string>("base_frame", "base_link");
  odom_frame_ = params.Get<std::string>("odom_frame", "odom");
  map_frame_ = params.Get<std::string>("map_frame", "map");
  transform_tolerance_s_ = params.GetInRange<double>("transform_tolerance_s", 0.1, 0.0, 5.0);
  readings_timeout_s_ = params.GetInRange<double>("readings_timeout_s", 0.5, 0.01, 10.0);
  particlecloud_period_s_ =
      params.GetInRange<double>("particlecloud_period_s", particlecloud_period_s_, 0.01, 60.0);
  stand_in_line::robot::OdometryGateOptions gate;
  gate.max_speed_m_s =
      params.GetInRange<double>("max_odom_speed_m_s", gate.max_speed_m_s, 0.01, 100.0);
  gate.max_turn_rad_s =
      params.GetInRange<double>("max_odom_turn_rad_s", gate.max_turn_rad_s, 0.01, 100.0);
  odometry_gate_ = stand_in_line::robot::OdometryGate(gate);
  params.Finish(ReconfigureNames<stand_in_line::NavigationConfig>());
  if (!initial.empty() && initial.size() != 3) {
    throw OptionError("~initial_pose: must be [x, y, yaw], got " + std::to_string(initial.size()) +
                      " numbers");
  }
  for (const double v : initial) {
    if (!std::isfinite(v)) throw OptionError("~initial_pose: must be finite");
  }
  if (!site_path.empty()) map_ = stand_in_line::robot::Site::FromScenarioFile(site_path).map;
  if (!map_path.empty()) map_ = OccupancyMap::Load(map_path);
  if (map_path.empty() && site_path.empty()) {
    throw OptionError("~map or ~site: one of them is required");
  }
  if (!initial.empty()) {
    initial_pose_ = Pose2{initial[0], initial[1], initial[2]};
    constexpr double kFar = 1e6;  // [m] no cell index beyond
    if (std::abs(initial[0]) > kFar || std::abs(initial[1]) > kFar ||
        map_.StateAt({initial[0], initial[1]}) != stand_in_line::navigation::CellState::kFree) {
      throw OptionError("~initial_pose: (" + std::to_string(initial[0]) + ", " +
                        std::to_string(initial[1]) + ") is not on a free cell of the map");
    }
  }
  options_ = LoadOptions<NavigationOptions>(std::move(config));
  localizer_ = std::make_unique<stand_in_line::robot::Localizer>(map_, options_.particle_filter,
                                                                 true, spread_);
  navigator_ =
      std::make_unique<Navigator>(map_, options_.planner, options_.follower, options_.navigator);
  ranges_ = std::make_unique<RangeInput>(nh, sonars, base_frame_, &tf_buffer_);
  stand_in_line::NavigationConfig shown;
  BindReconfigure(shown, options_, false);
  reconfigure_ = std::make_unique<Reconfigure<stand_in_line::NavigationConfig>>(
      private_nh, shown, [this](const stand_in_line::NavigationConfig& c) { ApplyReconfigure(c); },
      "navigation: speeds and clearances");

  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 10);
  plan_pub_ = nh.advertise<nav_msgs::Path>("plan", 1, true);
  goal_pub_ = nh.advertise<geometry_msgs::PoseStamped>("move_base/current_goal", 1, true);
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  simple_goal_pub_ = nh.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 1);
  particles_pub_ = nh.advertise<geometry_msgs::PoseArray>("particlecloud", 2);
  metadata_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  std_msgs::Header header;
  header.frame_id = map_frame_;
  header.stamp = ros::Time::now();
  grid_ = ToRos(map_, header);
  map_pub_.publish(grid_);
  metadata_pub_.publish(grid_.info);
  static_map_srv_ = nh.advertiseService("static_map", &NavigationNode::OnStaticMap, this);
  global_srv_ =
      nh.advertiseService("global_localization", &NavigationNode::OnGlobalLocalization, this);

  odom_sub_ = nh.subscribe("odom", 10, &NavigationNode::OnOdom, this);
  hold_sub_ = nh.subscribe("navigation/hold_localization", 10, &NavigationNode::OnHold, this);
  initial_sub_ = nh.subscribe("initialpose", 1, &NavigationNode::OnInitialPose, this);
  simple_goal_sub_ = nh.subscribe("/move_base_simple/goal", 1, &NavigationNode::OnSimpleGoal, this);
  blocked_sub_ = nh.subscribe<std_msgs::Bool>(
      "base/blocked", 10, [this](const std_msgs::BoolConstPtr& b) { base_blocked_ = b->data; });
  server_ = std::make_unique<actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>>(
      nh, "move_base", false);
  server_->registerGoalCallback([this] { OnGoal(); });
  server_->registerPreemptCallback([this] { OnPreempt(); });
  server_->start();
  if (save_pose_period > 0.0) {
    save_pose_timer_ = nh.createWallTimer(
        ros::WallDuration(save_pose_period), [this, private_nh](const ros::WallTimerEvent&) {
          // Only a pose the restarted node accepts (on a free cell): an estimate pushed into a
          // wall must not make every respawn refuse its parameters.
          if (!have_odom_ || !(std::abs(estimate_.x) < 1e6) || !(std::abs(estimate_.y) < 1e6) ||
              map_.StateAt({estimate_.x, estimate_.y}) !=
                  stand_in_line::navigation::CellState::kFree) {
            return;
          }
          // With the odometry it belongs to, so that a respawn can carry it by the motion since.
          ros::NodeHandle saved(private_nh);
          saved.setParam("initial_pose",
                         std::vector<double>{estimate_.x, estimate_.y, estimate_.yaw});
          saved.setParam(
              "initial_pose_odom",
              std::vector<double>{estimate_.x, estimate_.y, estimate_.yaw, estimate_odom_.x,
                                  estimate_odom_.y, estimate_odom_.yaw});
        });
  }
  health_ = std::make_unique<NodeDiagnostics>(nh, private_nh, "localization");
  health_->Add("localization", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    LocalizationStatus(status);
  });
  ROS_INFO("navigation: map %d x %d at %.3f m, %d particles%s", map_.Width(), map_.Height(),
           map_.Resolution(), options_.particle_filter.particles,
           initial_pose_ ? "" : ", starting at the first odometry pose");
}

void NavigationNode::OnOdom(const nav_msgs::Odometry& odom) {
  Pose2 o;
  std::string why;
  if (!CheckOdometryPose(odom.pose.pose, &o, &why)) {
    ROS_WARN_THROTTLE(5.0, "navigation: %s dropped: %s", odom_sub_.getTopic().c_str(), why.c_str());
    return;
  }
  using Verdict = stand_in_line::robot::OdometryGate::Verdict;
  const Verdict verdict = odometry_gate_.Check(o, odom.header.stamp.toSec(), &why);
  if (verdict == Verdict::kRefuse) {
    ROS_WARN_THROTTLE(5.0, "navigation: %s dropped: pose.pose: %s", odom_sub_.getTopic().c_str(),
                      why.c_str());
    return;
  }
  if (!have_odom_) {
    have_odom_ = true;
    localizer_->Initialize(StartPose(o), spread_);
  }
  if (verdict == Verdict::kReanchor) {
    ROS_WARN(
        "navigation: %s jumped and stayed at (%.2f, %.2f, %.2f): taken as an odometry "
        "restart, the estimate stays at (%.2f, %.2f, %.2f)",
        odom_sub_.getTopic().c_str(), o.x, o.y, o.yaw, estimate_.x, estimate_.y, estimate_.yaw);
    localizer_->Reanchor(o);
  }
  last_odom_ = ros::Time::now();
  const bool fresh = odom.header.stamp.toSec() - ranges_->Time() <= readings_timeout_s_;
  const stand_in_line::RangeReadings readings = ranges_->Readings();
  localizer_->Update(o, fresh ? &readings : nullptr, hold_);
  estimate_ = localizer_->Estimate();
  estimate_odom_ = o;

  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header.stamp = odom.header.stamp;
  pose.header.frame_id = map_frame_;
  pose.pose.pose = ToRos(estimate_);
  pose.pose.covariance = PoseCovarianceToRos(localizer_->Covariance());
  pose_pub_.publish(pose);
  if (odom.header.stamp >= next_particlecloud_ || odom.header.stamp < last_particlecloud_) {
    PublishParticles(odom.header.stamp);
  }

  // map -> odom = estimate * odom^-1, as AMCL publishes it (future-dated by the tolerance).
  tf_broadcaster_.sendTransform(TransformToRos(
      stand_in_line::Compose(estimate_, stand_in_line::Inverse(o)),
      MakeHeader(odom.header.stamp + ros::Duration(transform_tolerance_s_), map_frame_),
      odom_frame_));

  StepNavigator(odom.header.stamp);
}

Pose2 NavigationNode::StartPose(const Pose2& odometry) const {
  if (!initial_pose_) return odometry;
  if (saved_with_odom_.empty()) return *initial_pose_;
  // Farther than the base drives in a respawn (a few seconds at its top speed).
  constexpr double kMaxCarryM = 5.0;
  std::string why;
  const Pose2 carried = RespawnStart(*initial_pose_, saved_with_odom_, odometry, kMaxCarryM, &why);
  if (!why.empty()) {
    ROS_INFO("navigation: %s", why.c_str());
    return *initial_pose_;
  }
  if (map_.StateAt({carried.x, carried.y}) != stand_in_line::navigation::CellState::kFree) {
    ROS_WARN(
        "navigation: ~initial_pose carried by the odometry since it was saved is at "
        "(%.2f, %.2f), not a free cell: starting at ~initial_pose",
        carried.x, carried.y);
    return *initial_pose_;
  }
  ROS_INFO(
      "navigation: ~initial_pose (%.2f, %.2f, %.2f) carried by the odometry since it was "
      "saved: starting at (%.2f, %.2f, %.2f)",
      initial_pose_->x, initial_pose_->y, initial_pose_->yaw, carried.x, carried.y, carried.yaw);
  return carried;
}

void NavigationNode::OnHold(const std_msgs::Bool& hold) {
  if (hold.data == hold_) return;
  // Applied with the next odometry, as the trials apply it (robot::Localizer::Update).
  hold_ = hold.data;
  ROS_INFO("navigation: localization %s at (%.2f, %.2f, %.2f)",
           hold_ ? "held (odometry only)" : "resumes", estimate_.x, estimate_.y, estimate_.yaw);
}

void NavigationNode::OnInitialPose(const geometry_msgs::PoseWithCovarianceStamped& msg) {
  Pose2 pose;
  Eigen::Vector3d variance;
  std::string why;
  if (!CheckInitialPose(msg, map_frame_, map_, &pose, &variance, &why)) {
    ROS_WARN_THROTTLE(5.0, "navigation: %s dropped: %s", initial_sub_.getTopic().c_str(),
                      why.c_str());
    return;
  }
  // A zero variance (rviz's 2D Pose Estimate) is "the default spread".
  const auto sigma = [](double v, double fallback) { return v > 0 ? std::sqrt(v) : fallback; };
  const Eigen::Vector3d s(sigma(variance.x(), spread_.x()), sigma(variance.y(), spread_.y()),
                          sigma(variance.z(), spread_.z()));
  localizer_->Initialize(pose, s);
  estimate_ = localizer_->Estimate();
  initial_pose_ = pose;
  ROS_INFO("navigation: initial pose (%.2f, %.2f, %.2f)", pose.x, pose.y, pose.yaw);
}

bool NavigationNode::OnGlobalLocalization(std_srvs::Empty::Request& request,
                                          std_srvs::Empty::Response& response) {
  (void)request;
  (void)response;
  localizer_->InitializeUniform();
  if (localizer_->Held()) {
    ROS_INFO("navigation: global localization: the particles spread when the hold ends");
  } else {
    estimate_ = localizer_->Estimate();
    ROS_INFO("navigation: global localization: %zu particles over the map's free cells",
             localizer_->Filter()->Particles().size());
  }
  PublishParticles(ros::Time::now());
  return true;
}

bool NavigationNode::OnStaticMap(nav_msgs::GetMap::Request& request,
                                 nav_msgs::GetMap::Response& response) {
  (void)request;
  response.map = grid_;
  return true;
}

void NavigationNode::PublishParticles(const ros::Time& stamp) {
  last_particlecloud_ = stamp;
  next_particlecloud_ = stamp + ros::Duration(particlecloud_period_s_);
  if (particles_pub_.getNumSubscribers() == 0 || !localizer_->Filter()) return;
  geometry_msgs::PoseArray cloud;
  cloud.header.stamp = stamp;
  cloud.header.frame_id = map_frame_;
  const auto& particles = localizer_->Filter()->Particles();
  cloud.poses.reserve(particles.size());
  for (const auto& p : particles) cloud.poses.push_back(ToRos(p.pose));
  particles_pub_.publish(cloud);
}

void NavigationNode::OnSimpleGoal(const geometry_msgs::PoseStamped& goal) {
  move_base_msgs::MoveBaseActionGoal action;
  action.header.stamp = ros::Time::now();
  action.goal_id.stamp = action.header.stamp;
  action.goal_id.id = ros::this_node::getName() + "/simple_goal_" + std::to_string(++simple_goals_);
  action.goal.target_pose = goal;
  simple_goal_pub_.publish(action);
}

void NavigationNode::OnGoal() {
  const auto goal = server_->acceptNewGoal();
  if (!goal) return;
  geometry_msgs::PoseStamped target = goal->target_pose;
  if (!target.header.frame_id.empty() && target.header.frame_id != map_frame_) {
    try {
      target = tf_buffer_.transform(target, map_frame_, ros::Duration(0.5));
    } catch (const tf2::TransformException& e) {
      Stop();
      server_->setAborted(move_base_msgs::MoveBaseResult(),
                          "goal frame " + target.header.frame_id + ": " + e.what());
      return;
    }
  }
  const Pose2 g = FromRos(target.pose);
  if (!std::isfinite(g.x) || !std::isfinite(g.y) || !std::isfinite(g.yaw)) {
    Stop();
    server_->setAborted(move_base_msgs::MoveBaseResult(), "goal is not finite");
    return;
  }
  const ros::Time now = ros::Time::now();
  const auto& plan = navigator_->SetGoal(g, true, estimate_, now.toSec());
  PublishPlan(now);
  if (!plan.Ok() || navigator_->State() == NavState::kFailed) {
    Stop();
    ROS_WARN("navigation: no plan to (%.2f, %.2f): %s", g.x, g.y, plan.message.c_str());
    server_->setAborted(move_base_msgs::MoveBaseResult(), plan.message);
    return;
  }
  active_ = true;
  goal_ = g;
  target.header.frame_id = map_frame_;
  target.header.stamp = now;
  goal_pub_.publish(target);
  ROS_INFO("navigation: planned %.1f m to (%.2f, %.2f, %.2f)", plan.length_m, g.x, g.y, g.yaw);
}

void NavigationNode::BindReconfigure(stand_in_line::NavigationConfig& c, NavigationOptions& o,
                                     bool to_options) {
  BindField(c.max_v, o.follower.max_v, to_options);
  BindField(c.max_w, o.follower.max_w, to_options);
  BindField(c.goal_tolerance_m, o.follower.goal_tolerance_m, to_options);
  BindField(c.goal_tolerance_rad, o.follower.goal_tolerance_rad, to_options);
  BindField(c.inflation_margin_m, o.planner.inflation_margin_m, to_options);
  BindField(c.clearance_band_m, o.planner.clearance_band_m, to_options);
  BindField(c.clearance_weight, o.planner.clearance_weight, to_options);
}

void NavigationNode::ApplyReconfigure(stand_in_line::NavigationConfig config) {
  NavigationOptions next = options_;
  BindReconfigure(config, next, true);
  next.Validate();
  auto navigator = std::make_unique<Navigator>(map_, next.planner, next.follower, next.navigator);
  options_ = next;
  navigator_ = std::move(navigator);
  if (!active_) return;
  const ros::Time now = ros::Time::now();
  const auto& plan = navigator_->SetGoal(goal_, true, estimate_, now.toSec());
  PublishPlan(now);
  if (!plan.Ok() || navigator_->State() == NavState::kFailed) {
    Stop();
    ROS_WARN("navigation: no plan with the new options: %s", plan.message.c_str());
    server_->setAborted(move_base_msgs::MoveBaseResult(),
                        "re-planned with new options: " + plan.message);
  }
}

void NavigationNode::OnPreempt() {
  if (!active_) return;
  navigator_->Cancel();
  Stop();
  server_->setPreempted();
}

void NavigationNode::Stop() {
  if (active_) cmd_pub_.publish(geometry_msgs::Twist());
  active_ = false;
}

void NavigationNode::PublishPlan(const ros::Time& stamp) {
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = map_frame_;
  plan_pub_.publish(PathToRos(navigator_->CurrentPlan().path, header));
}

void NavigationNode::StepNavigator(const ros::Time& stamp) {
  if (!active_ || !server_->isActive()) return;
  stand_in_line::navigation::NavigatorInput in;
  in.time = stamp.toSec();
  in.pose = estimate_;
  in.readings = ranges_->Readings();
  in.base_blocked = base_blocked_;
  const stand_in_line::navigation::NavigatorOutput out = navigator_->Step(in);
  if (out.replanned) {
    PublishPlan(stamp);
    ROS_INFO("navigation: re-planned%s%s", out.message.empty() ? "" : ": ", out.message.c_str());
  }
  if (out.arrived || navigator_->State() == NavState::kArrived) {
    Stop();
    server_->setSucceeded(move_base_msgs::MoveBaseResult(), "arrived");
    return;
  }
  if (out.failed || navigator_->State() == NavState::kFailed) {
    Stop();
    ROS_WARN("navigation: goal failed: %s", out.message.c_str());
    server_->setAborted(move_base_msgs::MoveBaseResult(), out.message);
    return;
  }
  geometry_msgs::Twist twist;
  twist.linear.x = out.velocity.v;
  twist.angular.z = out.velocity.w;
  cmd_pub_.publish(twist);
  move_base_msgs::MoveBaseFeedback feedback;
  feedback.base_position.header.stamp = stamp;
  feedback.base_position.header.frame_id = map_frame_;
  feedback.base_position.pose = ToRos(estimate_);
  server_->publishFeedback(feedback);
}

void NavigationNode::LocalizationStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
  using diagnostic_msgs::DiagnosticStatus;
  constexpr double kOdometryTimeoutS = 2.0;
  constexpr double kWarnSigmaM = 0.5;  // issue 16's bound on the error at any time
  const double since = have_odom_ ? (ros::Time::now() - last_odom_).toSec() : -1.0;
  if (!have_odom_ || since > kOdometryTimeoutS) {
    status.summary(DiagnosticStatus::ERROR,
                   have_odom_ ? "no odometry for " + std::to_string(static_cast<int>(since)) +
                                    " s (" + odom_sub_.getTopic() + "): is the base driver running?"
                              : "no odometry yet (" + odom_sub_.getTopic() + ")");
    status.add("odometry age [s]", have_odom_ ? std::to_string(since) : std::string("never"));
    return;
  }
  const Eigen::Matrix3d cov = localizer_->Covariance();
  // The position's standard deviation along its worst axis.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> xy(cov.topLeftCorner<2, 2>());
  const double sigma = std::sqrt(std::max(0.0, xy.eigenvalues().maxCoeff()));
  if (sigma > kWarnSigmaM) {
    status.summary(DiagnosticStatus::WARN, "uncertain: the position's standard deviation is " +
                                               std::to_string(sigma) + " m");
  } else {
    status.summary(DiagnosticStatus::OK,
                   hold_ ? "localized (dead reckoning while in line)" : "localized");
  }
  status.add("x [m]", estimate_.x);
  status.add("y [m]", estimate_.y);
  status.add("yaw [rad]", estimate_.yaw);
  status.add("position sigma [m]", sigma);
  status.add("yaw sigma [rad]", std::sqrt(std::max(0.0, cov(2, 2))));
  status.add("dead reckoning (hold)", hold_ ? "true" : "false");
  status.add("goal active", active_ ? "true" : "false");
  status.add("odometry age [s]", since);
}

}  // namespace stand_in_line_ros
