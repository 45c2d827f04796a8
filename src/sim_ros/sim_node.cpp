#include "stand_in_line/sim_ros/sim_node.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/Range.h>
#include <tf2/LinearMath/Quaternion.h>

#include "stand_in_line/common/option_fields.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"

namespace stand_in_line_ros {
namespace {

namespace fs = std::filesystem;
using stand_in_line::OptionError;
using stand_in_line::OptionReader;
using stand_in_line::sim::RobotModel;
using stand_in_line::sim::SimPerson;
using stand_in_line::sim::Simulation;

// Every message of this node is stamped with sim time.
std_msgs::Header Header(const ros::Time& stamp, const std::string& frame) {
  return MakeHeader(stamp, frame);
}

}  // namespace

visualization_msgs::MarkerArray SimPeopleMarkers(const Simulation& sim, const ros::Time& stamp) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header = Header(stamp, "map");
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  const std::vector<SimPerson>& people = sim.People();
  for (size_t i = 0; i < people.size(); ++i) {
    const SimPerson& p = people[i];
    if (p.role == SimPerson::Role::kLeft) continue;
    const bool in_line = p.role == SimPerson::Role::kInLine;
    visualization_msgs::Marker body;
    body.header = Header(stamp, "map");
    body.ns = "body";
    body.id = static_cast<int>(i);
    body.type = visualization_msgs::Marker::CYLINDER;
    body.action = visualization_msgs::Marker::ADD;
    body.pose.position.x = p.spec.x;
    body.pose.position.y = p.spec.y;
    body.pose.position.z = 0.5 * p.spec.height_m;
    body.pose.orientation = YawToRos(p.spec.facing);
    body.scale.x = 0.3 * p.spec.girth;   // depth [m]
    body.scale.y = 0.45 * p.spec.girth;  // shoulder width [m]
    body.scale.z = p.spec.height_m;
    body.color.r = in_line ? 0.1F : 0.6F;
    body.color.g = in_line ? 0.7F : 0.6F;
    body.color.b = in_line ? 0.2F : 0.6F;
    body.color.a = 0.8F;
    array.markers.push_back(body);
    visualization_msgs::Marker arrow = body;
    arrow.ns = "facing";
    arrow.type = visualization_msgs::Marker::ARROW;
    arrow.pose.position.z = 1.2;
    arrow.scale.x = 0.5;
    arrow.scale.y = 0.05;
    arrow.scale.z = 0.05;
    arrow.color.a = 1.0F;
    array.markers.push_back(arrow);
  }
  return array;
}

stand_in_line_msgs::ServersFree SimServersFree(const Simulation& sim, const ros::Time& stamp) {
  stand_in_line_msgs::ServersFree msg;
  msg.header = Header(stamp, "map");
  const auto& points = sim.scenario().service_points;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    if (points[i].feeds.empty()) continue;
    stand_in_line_msgs::LineServers line;
    line.service = ToPoint(points[i].pose.x, points[i].pose.y, 0.0);
    for (const int server : sim.scenario().Servers(i)) {
      line.servers.push_back(ToPose2D(points[server].pose));
    }
    for (const bool f : sim.ServersFree(i)) line.free.push_back(f);
    msg.lines.push_back(std::move(line));
  }
  return msg;
}

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh) {
  NodeParams params(private_nh);
  const auto scenario_path = params.Require<std::string>("scenario");
  // A bad scenario is named as such first, wherever it lies.
  const stand_in_line::sim::Scenario scenario = stand_in_line::sim::Scenario::Load(scenario_path);
  const auto config_path = params.Get<std::string>("config", "");
  std::optional<OptionReader> reader = params.Options(kSimSections);
  // The package root: ~package_root, else found above the scenario, then above ~config (a
  // scenario generated elsewhere, sil scenario generate --out /tmp/..., has none above it).
  auto root = params.Get<std::string>("package_root", "");
  if (!root.empty() && !fs::is_regular_file(fs::path(root) / "package.xml")) {
    throw OptionError(private_nh.resolveName("package_root") + ": '" + root +
                      "' holds no package.xml");
  }
  if (root.empty()) root = stand_in_line::FindPackageRoot(fs::path(scenario_path).parent_path());
  if (root.empty() && !config_path.empty()) {
    root = stand_in_line::FindPackageRoot(fs::path(config_path).parent_path());
  }
  if (root.empty()) {
    throw OptionError("no package root: set ~package_root (no package.xml above ~scenario " +
                      scenario_path + " or ~config)");
  }
  // Neither parameters nor ~config: the package's own file.
  if (!reader) reader = OptionReader::FromFile((fs::path(root) / "config/sim.yaml").string());
  int seed = params.Get<int>("seed", -1);
  if (seed < 0) seed = static_cast<int>(scenario.seed);
  // 0 = as fast as possible; at most 1000 times real time.
  realtime_factor_ = params.GetInRange<double>("realtime_factor", 1.0, 0.0, 1000.0);
  const auto step_override = params.Get<double>("step_s", 0.0);
  const auto camera_rate_hz = params.Get<double>("camera_rate_hz", 1.25);
  holder_view_tilt_rad_ = params.GetInRange<double>("holder_view_tilt_rad", 0.8, -1.5, 1.5);
  cmd_timeout_s_ = params.GetInRange<double>("cmd_timeout_s", 0.5, 0.01, 5.0);
  people_period_s_ = params.GetInRange<double>("people_period_s", 0.5, 0.01, 60.0);
  pan_joint_ = params.Get<std::string>("pan_joint", "pan_joint");
  tilt_joint_ = params.Get<std::string>("tilt_joint", "tilt_joint");
  params.Finish();
  if (!(step_override >= 0) || step_override > 1.0) throw OptionError("~step_s: must be in (0, 1]");
  if (!(camera_rate_hz > 0) || camera_rate_hz > 100) {
    throw OptionError("~camera_rate_hz: must be in (0, 100]");
  }
  camera_period_s_ = 1.0 / camera_rate_hz;

  // config/sim.yaml: the world (the robot's own loop is the robot's nodes).
  OptionReader s = reader->Child("simulation");
  stand_in_line::sim::SimulationOptions options = stand_in_line::sim::SimulationOptions::Load(s);
  OptionReader c = reader->Child("crowd");
  const stand_in_line::sim::CrowdOptions crowd = stand_in_line::sim::CrowdOptions::Load(c);
  OptionReader b = reader->Child("base");
  const stand_in_line::sim::BaseMotionOptions base = stand_in_line::sim::BaseMotionOptions::Load(b);
  reader->Finish();
  if (step_override > 0) {
    options.control_period_s = step_override;
    options.Validate();
  }
  const fs::path r(root);
  robot_ = std::make_shared<const RobotModel>(RobotModel::Load(
      (r / "urdf/xavier.urdf").string(), (r / "urdf/xavier_sensors.yaml").string()));
  const auto space =
      stand_in_line::social::PersonalSpace::Load((r / "data/personal_space.yaml").string());
  sim_ = std::make_unique<Simulation>(scenario, *robot_, options, crowd, base, space,
                                      static_cast<std::uint64_t>(seed));

  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
  scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 10);
  bump_pub_ = nh.advertise<std_msgs::Bool>("bump", 10);
  for (size_t i = 0; i < robot_->Sonars().size(); ++i) {
    sonar_pubs_.push_back(nh.advertise<sensor_msgs::Range>("sonar/" + std::to_string(i), 10));
  }
  left_pub_ = nh.advertise<sensor_msgs::Image>("stereo/left/image_rect", 2);
  right_pub_ = nh.advertise<sensor_msgs::Image>("stereo/right/image_rect", 2);
  left_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/left/camera_info", 2);
  right_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/right/camera_info", 2);
  holder_pub_ = nh.advertise<sensor_msgs::Image>("cup_holder/image_raw", 2);
  answer_pub_ = nh.advertise<std_msgs::String>("speech/answer", 10);
  cup_pub_ = nh.advertise<std_msgs::Bool>("sim/cup_in_holder", 1, true);
  people_pub_ = nh.advertise<visualization_msgs::MarkerArray>("sim/people", 2);
  servers_pub_ = nh.advertise<stand_in_line_msgs::ServersFree>("servers_free", 2, true);
  std_msgs::Bool cup;
  cup.data = false;
  cup_pub_.publish(cup);

  cmd_sub_ = nh.subscribe("base/cmd_vel", 10, &SimNode::OnCmdVel, this);
  joints_sub_ = nh.subscribe("joint_states", 10, &SimNode::OnJointStates, this);
  say_sub_ = nh.subscribe("speech/say", 10, &SimNode::OnSay, this);
  enable_sub_ = nh.subscribe("stereo/enable", 1, &SimNode::OnEnable, this);
  line_sub_ = nh.subscribe("line_state", 10, &SimNode::OnLineState, this);

  ROS_INFO("sim: %s, seed %d, %zu people, step %.3f s, real-time factor %.2f%s",
           scenario_path.c_str(), seed, sim_->People().size(), sim_->ControlPeriod(),
           realtime_factor_, realtime_factor_ == 0 ? " (as fast as possible)" : "");
  health_ = std::make_unique<stand_in_line_ros::NodeDiagnostics>(nh, private_nh, "simulator");
  health_->Add("simulation", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    SimulationStatus(status);
  });
  thread_ = std::thread([this] { Run(); });
}

void SimNode::SimulationStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
  double sim = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sim = now_;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  const bool measured = diag_wall_ >= 0.0 && wall > diag_wall_;
  const double achieved = measured ? (sim - diag_sim_) / (wall - diag_wall_) : 0.0;
  diag_sim_ = sim;
  diag_wall_ = wall;
  using diagnostic_msgs::DiagnosticStatus;
  if (!measured) {
    status.summary(DiagnosticStatus::OK, "starting");
  } else if (realtime_factor_ > 0.0 && achieved < 0.8 * realtime_factor_) {
    status.summary(DiagnosticStatus::WARN, "slower than asked: real-time factor " +
                                               std::to_string(achieved) + " of " +
                                               std::to_string(realtime_factor_));
  } else {
    status.summary(DiagnosticStatus::OK, "running");
  }
  status.add("real-time factor achieved", achieved);
  status.add("real-time factor asked (0: as fast as possible)", realtime_factor_);
  status.add("sim time [s]", sim);
}

SimNode::~SimNode() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void SimNode::OnCmdVel(const geometry_msgs::Twist& twist) {
  if (!std::isfinite(twist.linear.x) || !std::isfinite(twist.angular.z)) {
    ROS_ERROR("sim: base/cmd_vel (%g, %g) is not finite; ignored", twist.linear.x, twist.angular.z);
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  inbox_.v = twist.linear.x;
  inbox_.w = twist.angular.z;
  inbox_.cmd_time = now_;
}

void SimNode::OnJointStates(const sensor_msgs::JointState& joints) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (size_t i = 0; i < joints.name.size() && i < joints.position.size(); ++i) {
    if (!std::isfinite(joints.position[i])) continue;
    if (joints.name[i] == pan_joint_) inbox_.pan = joints.position[i];
    if (joints.name[i] == tilt_joint_) inbox_.tilt = joints.position[i];
  }
}

void SimNode::OnSay(const std_msgs::String& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  inbox_.said.push_back(text.data);
}

void SimNode::OnEnable(const std_msgs::Bool& enable) { stereo_enabled_ = enable.data; }

void SimNode::OnLineState(const stand_in_line_msgs::LineState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int place = std::max(-1, static_cast<int>(state.robot_place));
  inbox_.line_server = std::max(-1, static_cast<int>(state.robot_server));
  if (inbox_.line_place && *inbox_.line_place == place) return;
  inbox_.line_place = place;
  inbox_.line_state_new = true;
}

void SimNode::ApplyInbox() {
  Inbox in;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    in = inbox_;
    inbox_.said.clear();
    inbox_.line_state_new = false;
  }
  if (sim_->Time() - in.cmd_time <= cmd_timeout_s_) {
    sim_->Command(in.v, in.w);
  } else {
    sim_->Command(0, 0);
  }
  if (in.pan || in.tilt) {
    sim_->CommandPanTilt(in.pan.value_or(sim_->Pan()), in.tilt.value_or(sim_->Tilt()));
  }
  for (const std::string& text : in.said) {
    // Why an order went unheard, for whoever wonders why no cup comes (the attendant's rule,
    // Simulation::OrderRefusal).
    const std::optional<std::string> refused =
        Simulation::OrdersCoffee(text) && !sim_->OrderTaken() ? sim_->OrderRefusal() : std::nullopt;
    sim_->Say(text);
    if (refused) {
      ROS_WARN("sim: \"%s\": the attendant did not take the order: %s", text.c_str(),
               refused->c_str());
    }
  }
  if (in.line_state_new && in.line_place) {
    if (*in.line_place < 0) {
      sim_->SetRobotInLine(std::nullopt, 0);
    } else if (!sim_->RobotLine()) {
      // The line the robot stands in: the line (not a server a line feeds) whose point of
      // service is nearest to it.
      const stand_in_line::Pose2 p = sim_->TruePose();
      const auto& points = sim_->scenario().service_points;
      std::optional<int> best;
      double best_d = 0;
      for (int i = 0; i < static_cast<int>(points.size()); ++i) {
        const double d = std::hypot(points[i].pose.x - p.x, points[i].pose.y - p.y);
        if (sim_->IsLine(i) && (!best || d < best_d)) {
          best = i;
          best_d = d;
        }
      }
      if (best) sim_->SetRobotInLine(*best, *in.line_place);
    }
  }
  if (in.line_server >= 0 && sim_->RobotLine() && !sim_->RobotServer()) {
    // The trials' rule (Simulation::ServerRefusal), but the sim cannot fail the run: a request
    // it cannot carry out is logged, and the robot stays in its line.
    const auto& line = sim_->scenario().service_points.at(static_cast<size_t>(*sim_->RobotLine()));
    const int server = in.line_server;
    if (const std::optional<std::string> why = sim_->ServerRefusal(server)) {
      ROS_WARN_THROTTLE(5.0, "sim: the robot went to %s: not sent there", why->c_str());
    } else {
      ROS_INFO("sim: the robot leaves the head of line %s for server %s", line.name.c_str(),
               line.feeds[server].c_str());
      sim_->SetRobotAtServer(server);
    }
  }
}

void SimNode::Run() {
  using Clock = std::chrono::steady_clock;
  Clock::time_point wall0 = Clock::now();
  double sim0 = sim_->Time();
  while (!stop_ && ros::ok()) {
    try {
      ApplyInbox();
      sim_->Step();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        now_ = sim_->Time();
      }
      PublishStep();
      PublishCameras();
    } catch (const std::exception& e) {
      ROS_ERROR("sim: step at t = %.1f s: %s", sim_->Time(), e.what());
    }
    if (realtime_factor_ > 0) {
      const auto due =
          wall0 + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>((sim_->Time() - sim0) / realtime_factor_));
      const auto now = Clock::now();
      if (due > now) {
        std::this_thread::sleep_until(due);
      } else if (now - due > std::chrono::seconds(1)) {
        wall0 = now;  // more than a second behind: do not race to catch up
        sim0 = sim_->Time();
      }
    }
  }
}

void SimNode::PublishStep() {
  const ros::Time stamp(sim_->Time());
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub_.publish(clock);

  const nav_msgs::Odometry odom =
      OdometryToRos(sim_->Odometry(), sim_->OdometryCovariance(), sim_->BaseVelocity(),
                    Header(stamp, "odom"), "base_link");
  odom_pub_.publish(odom);
  tf_.sendTransform(TransformToRos(sim_->Odometry(), odom.header, "base_link"));

  const stand_in_line::sim::LaserScan& laser = sim_->Laser();
  scan_pub_.publish(LaserScanToRos(laser.angle_min, laser.angle_increment, laser.ranges, laser.hit,
                                   laser.max_range, sim_->ControlPeriod(),
                                   Header(stamp, robot_->Laser().link)));
  const auto& sonar = robot_->SensorOptions().sonar;
  const std::vector<double>& ranges = sim_->SonarRanges();
  for (size_t i = 0; i < sonar_pubs_.size() && i < ranges.size(); ++i) {
    sonar_pubs_[i].publish(SonarToRos(ranges[i], sonar.cone_deg * M_PI / 180.0, sonar.max_range_m,
                                      Header(stamp, robot_->Sonars()[i].link)));
  }
  std_msgs::Bool bump;
  bump.data = sim_->Bumped();
  bump_pub_.publish(bump);

  const stand_in_line::behavior::Answer answer = sim_->TakeAnswer();
  if (answer != stand_in_line::behavior::Answer::kNone) {
    std_msgs::String a;
    a.data = answer == stand_in_line::behavior::Answer::kYes ? "yes" : "no";
    answer_pub_.publish(a);
  }
  if (sim_->CupInHolder() && !cup_published_) {
    cup_published_ = true;
    std_msgs::Bool cup;
    cup.data = true;
    cup_pub_.publish(cup);
  }
  if (sim_->Time() + 1e-9 >= next_people_) {
    next_people_ = sim_->Time() + people_period_s_;
    if (people_pub_.getNumSubscribers() > 0) people_pub_.publish(SimPeopleMarkers(*sim_, stamp));
    servers_published_.reset();  // and again with the people (latched, but a heartbeat)
  }
  stand_in_line_msgs::ServersFree servers = SimServersFree(*sim_, stamp);
  if (!servers.lines.empty() &&
      (!servers_published_ || servers_published_->lines != servers.lines)) {
    servers_pub_.publish(servers);
    servers_published_ = std::move(servers);
  }
}

void SimNode::PublishCameras() {
  if (sim_->Time() + 1e-9 < next_camera_) return;
  next_camera_ = sim_->Time() + camera_period_s_;
  const ros::Time stamp(sim_->Time());
  const bool stereo_wanted = left_pub_.getNumSubscribers() > 0 ||
                             right_pub_.getNumSubscribers() > 0 ||
                             left_info_pub_.getNumSubscribers() > 0;
  if (stereo_enabled_ && stereo_wanted) {
    const Simulation::StereoFrame frame = sim_->RenderStereo();
    left_pub_.publish(ToRos(frame.images.left, Header(stamp, "camera_left_optical")));
    right_pub_.publish(ToRos(frame.images.right, Header(stamp, "camera_right_optical")));
    left_info_pub_.publish(
        ToRos(frame.calibration.LeftInfo(), Header(stamp, "camera_left_optical")));
    right_info_pub_.publish(
        ToRos(frame.calibration.RightInfo(), Header(stamp, "camera_right_optical")));
  }
  if (sim_->Tilt() >= holder_view_tilt_rad_ && holder_pub_.getNumSubscribers() > 0) {
    holder_pub_.publish(ToRos(sim_->RenderHolderView(), Header(stamp, "camera_left_optical")));
  }
}

}  // namespace stand_in_line_ros
