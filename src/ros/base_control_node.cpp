#include "stand_in_line/ros/base_control_node.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <std_msgs/Bool.h>

#include "stand_in_line/navigation/navigator.h"  // NavigationOptions
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"

namespace stand_in_line_ros {

using stand_in_line::OptionError;
using stand_in_line::navigation::BaseControl;
using stand_in_line::navigation::NavigationOptions;

BaseControlNode::BaseControlNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : tf_listener_(tf_buffer_) {
  NodeParams params(private_nh);
  auto config = params.Options(kNavigationSections);
  // The watchdog must bite: a request older than 5 s is no request (the default is 0.5 s).
  const auto rate_hz = params.GetInRange<double>("rate_hz", 10.0, 1.0, 1000.0);
  cmd_timeout_s_ = params.GetInRange<double>("cmd_timeout_s", 0.5, 0.01, 5.0);
  const int sonars = params.GetInRange<int>("sonars", 24, 0, 64);
  const auto base_frame = params.Get<std::string>("base_frame", "base_link");
  base_frame_ = base_frame;
  map_frame_ = params.Get<std::string>("map_frame", "map");
  const auto min_scan_hz = params.GetInRange<double>("min_scan_rate_hz", 5.0, 0.01, 1000.0);
  const auto min_sonar_hz = params.GetInRange<double>("min_sonar_rate_hz", 1.0, 0.01, 1000.0);
  params.Finish(ReconfigureNames<stand_in_line::BaseControlConfig>());
  const auto options = LoadOptions<NavigationOptions>(std::move(config));
  control_ = std::make_unique<BaseControl>(options.base_control);
  ranges_ = std::make_unique<RangeInput>(nh, sonars, base_frame, &tf_buffer_);
  scan_rate_ = std::make_unique<TopicRate>("laser scans", min_scan_hz,
                                           "is the laser driver publishing scan?");
  if (sonars > 0) {
    sonar_rate_ = std::make_unique<TopicRate>(
        "sonar readings", sonars * min_sonar_hz,
        "is the sonar ring publishing sonar/0 ... sonar/" + std::to_string(sonars - 1) + "?");
  }
  ranges_->CountArrivals(scan_rate_.get(), sonar_rate_.get());
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>("base/cmd_vel", 10);
  blocked_pub_ = nh.advertise<std_msgs::Bool>("base/blocked", 10);
  cmd_sub_ = nh.subscribe("cmd_vel", 10, &BaseControlNode::OnCmdVel, this);
  map_sub_ = nh.subscribe("map", 1, &BaseControlNode::OnMap, this);
  readings_timeout_s_ = options.base_control.readings_timeout_s;
  health_ = std::make_unique<NodeDiagnostics>(nh, private_nh, "base");
  health_->Add("guard", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    GuardStatus(status);
  });
  health_->Add("laser", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    scan_rate_->Run(status);
  });
  if (sonar_rate_) {
    health_->Add("sonar", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
      sonar_rate_->Run(status);
    });
  }
  // The fields cfg/BaseControl.cfg tunes, both ways.
  const auto bind = [](stand_in_line::BaseControlConfig& c,
                       stand_in_line::navigation::BaseControlOptions& o, bool to_options) {
    BindField(c.max_v, o.max_v, to_options);
    BindField(c.max_w, o.max_w, to_options);
    BindField(c.clearance_m, o.clearance_m, to_options);
    BindField(c.stop_margin_m, o.stop_margin_m, to_options);
    BindField(c.slow_distance_m, o.slow_distance_m, to_options);
  };
  stand_in_line::BaseControlConfig shown;
  auto loaded = control_->Options();
  bind(shown, loaded, false);
  reconfigure_ = std::make_unique<Reconfigure<stand_in_line::BaseControlConfig>>(
      private_nh, shown,
      [this, bind](stand_in_line::BaseControlConfig c) {
        auto next = control_->Options();
        bind(c, next, true);
        control_->SetOptions(next);
      },
      "base_control: the guard's limits");
  timer_ = nh.createTimer(ros::Duration(1.0 / rate_hz), &BaseControlNode::OnTimer, this);
  ROS_INFO("base_control: up to %.2f m/s, %.2f rad/s, clearance %.2f m, %.0f Hz",
           options.base_control.max_v, options.base_control.max_w, options.base_control.clearance_m,
           rate_hz);
}

void BaseControlNode::OnCmdVel(const geometry_msgs::Twist& twist) {
  if (!std::isfinite(twist.linear.x) || !std::isfinite(twist.angular.z)) {
    ROS_ERROR("base_control: cmd_vel (%g, %g) is not finite; ignored", twist.linear.x,
              twist.angular.z);
    return;
  }
  command_ = {twist.linear.x, twist.angular.z};
  command_time_ = ros::Time::now();
  have_command_ = true;
}

void BaseControlNode::OnMap(const nav_msgs::OccupancyGrid& grid) {
  try {
    map_ = std::make_unique<stand_in_line::navigation::GridPlanner>(
        MapFromRos(grid), stand_in_line::navigation::GridPlannerOptions{});
    ROS_INFO("base_control: map %u x %u at %.3f m: its walls keep %.2f m of clearance",
             grid.info.width, grid.info.height, grid.info.resolution,
             std::min(control_->Options().map_clearance_m, control_->Options().clearance_m));
  } catch (const std::exception& e) {
    ROS_WARN("base_control: map ignored (%s): every return keeps the clearance", e.what());
    map_.reset();
  }
}

void BaseControlNode::OnTimer(const ros::TimerEvent& event) {
  (void)event;
  const ros::Time now = ros::Time::now();  // follows /clock under use_sim_time
  stand_in_line::Velocity command;
  if (have_command_ && (now - command_time_).toSec() <= cmd_timeout_s_) command = command_;
  // The map's walls by the localization's map -> base_frame (the latest; none: no map).
  BaseControl::MapClearance walls;
  if (map_) {
    try {
      const stand_in_line::Pose2 pose =
          FromRos(tf_buffer_.lookupTransform(map_frame_, base_frame_, ros::Time(0)));
      walls = [this, pose](const Eigen::Vector2d& p) {
        return map_->MapClearance(stand_in_line::TransformPoint(pose, p));
      };
      if (!map_pose_ok_)
        ROS_INFO("base_control: %s -> %s found", map_frame_.c_str(), base_frame_.c_str());
      map_pose_ok_ = true;
    } catch (const tf2::TransformException& e) {
      if (map_pose_ok_) {
        ROS_WARN("base_control: no %s -> %s (%s): every return keeps the clearance",
                 map_frame_.c_str(), base_frame_.c_str(), e.what());
      }
      map_pose_ok_ = false;
    }
  }
  const stand_in_line::navigation::BaseControlOutput out = control_->Step(
      now.toSec(), command, ranges_->Readings(), ranges_->Time(), ranges_->Bumped(), walls);
  last_ = out;
  geometry_msgs::Twist twist;
  twist.linear.x = out.velocity.v;
  twist.angular.z = out.velocity.w;
  cmd_pub_.publish(twist);
  std_msgs::Bool blocked;
  blocked.data = out.blocked;
  blocked_pub_.publish(blocked);
  // Why the base refuses to move, once when it starts and once when it ends.
  const std::string why = out.stale     ? "no fresh range readings"
                          : out.bumped  ? "the bumper"
                          : out.blocked ? "an obstacle within the clearance"
                                        : "";
  if (why != stop_reason_) {
    if (why.empty()) {
      ROS_INFO("base_control: moving again (was stopped by %s)", stop_reason_.c_str());
    } else {
      ROS_WARN("base_control: translation stopped by %s (nearest return %.2f m from the rim)",
               why.c_str(), out.nearest_m);
    }
    stop_reason_ = why;
  }
}

void BaseControlNode::GuardStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const double age = ros::Time::now().toSec() - ranges_->Time();  // inf before any reading
  using diagnostic_msgs::DiagnosticStatus;
  if (!(age <= readings_timeout_s_)) {
    status.summary(DiagnosticStatus::ERROR,
                   std::isfinite(age) ? "range readings stale: no translation (is the base "
                                        "driver or the sim publishing scan and sonar?)"
                                      : "no range readings yet: no translation (scan, sonar/<i>)");
  } else if (last_.bumped) {
    status.summary(DiagnosticStatus::WARN, "held by the bumper");
  } else if (last_.blocked) {
    status.summary(DiagnosticStatus::WARN, "translation stopped by an obstacle");
  } else {
    status.summary(DiagnosticStatus::OK, "guarding");
  }
  status.add("readings age [s]", std::isfinite(age) ? std::to_string(age) : std::string("never"));
  status.add("nearest return to the rim [m]", last_.nearest_m);
  status.add("free travel [m]", last_.free_travel_m);
  status.add("command v [m/s]", last_.velocity.v);
  status.add("command w [rad/s]", last_.velocity.w);
}

}  // namespace stand_in_line_ros
