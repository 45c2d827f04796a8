#include "stand_in_line/ros/pan_tilt_node.h"

#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"

namespace stand_in_line_ros {

using stand_in_line::control::JointRange;
using stand_in_line::control::PanTiltController;
using stand_in_line::control::PanTiltOptions;

JointRange JointRangeFromUrdf(const std::string& urdf_xml, const std::string& joint) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("robot_description is not a valid URDF");
  const urdf::JointConstSharedPtr j = model->getJoint(joint);
  if (!j) throw std::runtime_error("URDF '" + model->getName() + "' has no joint '" + joint + "'");
  if (j->type != urdf::Joint::REVOLUTE || !j->limits) {
    throw std::runtime_error("URDF joint '" + joint + "' must be revolute with a <limit>");
  }
  JointRange range;
  range.lower = j->limits->lower;
  range.upper = j->limits->upper;
  range.max_velocity = j->limits->velocity;
  if (!(range.lower <= range.upper)) {
    throw std::runtime_error("URDF joint '" + joint + "': lower limit above upper limit");
  }
  return range;
}

PanTiltNode::PanTiltNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  NodeParams params(private_nh);
  options_ = LoadOptions<PanTiltOptions>(params.Options(kPanTiltKeys));
  pan_joint_ = params.Get<std::string>("pan_joint", "pan_joint");
  tilt_joint_ = params.Get<std::string>("tilt_joint", "tilt_joint");
  params.Finish();
  std::string key;
  std::string urdf_xml;
  if (!nh.searchParam("robot_description", key) || !nh.getParam(key, urdf_xml)) {
    throw stand_in_line::OptionError(
        "robot_description: not set (load urdf/xavier.urdf, e.g. <param name=\"robot_description\" "
        "textfile=\"$(find stand_in_line)/urdf/xavier.urdf\"/>)");
  }
  controller_ = std::make_unique<PanTiltController>(JointRangeFromUrdf(urdf_xml, pan_joint_),
                                                    JointRangeFromUrdf(urdf_xml, tilt_joint_),
                                                    options_.max_speed_rad_s);
  joints_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  command_sub_ = nh.subscribe("pan_tilt/command", 10, &PanTiltNode::OnCommand, this);
  health_ = std::make_unique<NodeDiagnostics>(nh, private_nh, "pan-tilt head");
  health_->Add("head", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, stepped_ ? "moving" : "starting");
    status.add(pan_joint_ + " [rad]", controller_->pan());
    status.add(tilt_joint_ + " [rad]", controller_->tilt());
    status.add("targets clamped to the limits", clamped_);
  });
  timer_ = nh.createTimer(ros::Duration(1.0 / options_.rate_hz), &PanTiltNode::OnTimer, this);
  ROS_INFO("pan_tilt: %s and %s at up to %.2f / %.2f rad/s, %.0f Hz", pan_joint_.c_str(),
           tilt_joint_.c_str(), controller_->pan_speed_limit(), controller_->tilt_speed_limit(),
           options_.rate_hz);
}

void PanTiltNode::OnCommand(const sensor_msgs::JointState& command) {
  if (command.name.size() != command.position.size()) {
    ROS_ERROR("pan_tilt: command has %zu names but %zu positions; ignored", command.name.size(),
              command.position.size());
    return;
  }
  for (size_t i = 0; i < command.name.size(); ++i) {
    const double target = command.position[i];
    try {
      bool inside = true;
      if (command.name[i] == pan_joint_) {
        inside = controller_->SetPanTarget(target);
      } else if (command.name[i] == tilt_joint_) {
        inside = controller_->SetTiltTarget(target);
      } else {
        ROS_WARN("pan_tilt: no joint '%s' (expected %s or %s); ignored", command.name[i].c_str(),
                 pan_joint_.c_str(), tilt_joint_.c_str());
        continue;
      }
      if (!inside) {
        ++clamped_;
        ROS_WARN("pan_tilt: %s target %.3f rad is outside the URDF's limits; clamped",
                 command.name[i].c_str(), target);
      }
    } catch (const std::exception& e) {
      ROS_ERROR("pan_tilt: %s", e.what());
    }
  }
}

void PanTiltNode::OnTimer(const ros::TimerEvent& event) {
  (void)event;
  const ros::Time now = ros::Time::now();  // ROS time: follows /clock under use_sim_time
  // One joint_states per stamp: under use_sim_time the timer fires once per period of ROS time
  // even when /clock moves in coarser steps (the sim's 0.1 s against 20 Hz here), so two
  // callbacks can see the same time. A second message with that stamp would make
  // robot_state_publisher send pan_link and tilt_link twice for one stamp (TF_REPEATED_DATA in
  // every tf listener). Time going back (a replayed bag) starts over from the new time.
  if (stepped_ && now == last_step_) return;
  if (stepped_ && now > last_step_) controller_->Step((now - last_step_).toSec());
  stepped_ = true;
  last_step_ = now;
  sensor_msgs::JointState state;
  state.header.stamp = now;
  state.name = {pan_joint_, tilt_joint_};
  state.position = {controller_->pan(), controller_->tilt()};
  state.velocity = {controller_->pan_velocity(), controller_->tilt_velocity()};
  joints_pub_.publish(state);
}

}  // namespace stand_in_line_ros
