#include "stand_in_line/robot/robot_loop.h"

#include <cmath>
#include <utility>

#include "stand_in_line/common/format.h"

namespace stand_in_line::robot {

Pose2 CameraFloorInMap(const Pose2& robot, const Eigen::Vector2d& camera_offset) {
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  const double ox = camera_offset.x(), oy = camera_offset.y();
  return {robot.x + c * ox - s * oy, robot.y + s * ox + c * oy, robot.yaw};
}

std::vector<perception::DetectedPerson> PeopleInMap(
    const std::vector<perception::DetectedPerson>& detected, const Pose2& frame,
    double max_range_m) {
  std::vector<perception::DetectedPerson> people;
  for (const perception::DetectedPerson& p : detected) {
    if (std::hypot(p.x, p.y) > max_range_m) continue;
    people.push_back(perception::Transformed(p, frame.x, frame.y, frame.yaw));
  }
  return people;
}

RobotLoop::RobotLoop(const RobotConfig& config, const navigation::OccupancyMap& map,
                     behavior::StandInLineTask task, Errand::Kind kind, const Pose2& start,
                     std::uint32_t filter_seed)
    : config_(&config),
      localizer_(
          map,
          [&] {
            navigation::ParticleFilterOptions pf = config.navigation.particle_filter;
            pf.seed = filter_seed;
            return pf;
          }(),
          config.loop.localization == "mcl",
          Eigen::Vector3d(config.loop.initial_spread_m, config.loop.initial_spread_m,
                          config.loop.initial_spread_rad)),
      detector_(config.perception),
      errand_(kind, config, std::move(task), &map),
      motion_(map, config.navigation, GoToGoalOptionsOf(config.loop)),
      base_control_(config.navigation.base_control) {
  localizer_.Initialize(start,
                        Eigen::Vector3d(config.loop.initial_spread_m, config.loop.initial_spread_m,
                                        config.loop.initial_spread_rad));
}

RobotLoop::Frame RobotLoop::Wants(double time) const {
  if (!errand_.AtLine() || time + 1e-9 < next_perception_) return Frame::kNone;
  switch (errand_.Camera()) {
    case behavior::CoffeeCamera::kStereo:
      return Frame::kStereo;
    case behavior::CoffeeCamera::kCupHolder:
      return Frame::kCupHolder;
    case behavior::CoffeeCamera::kNone:
      break;
  }
  return Frame::kNone;
}

behavior::StandInLineInput RobotLoop::Sense(const RobotSensors& sensors, bool scripted,
                                            RobotCommands* commands, bool* cup_frame) {
  localizer_.Update(sensors.odometry, &sensors.ranges,
                    errand_.HoldsLocalization(localizer_.Estimate()));
  behavior::StandInLineInput in;
  in.time = sensors.time;
  in.robot = localizer_.Estimate();
  in.ranges = sensors.ranges;
  in.answer = sensors.answer;
  in.servers_free = sensors.servers_free;
  *cup_frame = false;
  // The camera runs at the perception period while the robot is at the line, not during the
  // errand's navigation legs; the first frame comes as soon as the line is reached.
  if (scripted || !errand_.AtLine()) {
    next_perception_ = sensors.time;
    return in;
  }
  const Frame frame = Wants(sensors.time);
  if (sensors.time + 1e-9 < next_perception_) return in;
  next_perception_ += config_->loop.perception_period_s;
  *cup_frame = frame == Frame::kCupHolder;
  if (frame != Frame::kStereo) return in;
  if (sensors.stereo) {
    const StereoFrame& f = *sensors.stereo;
    detected_ = detector_.Detect(f.left, f.right, f.calibration, f.mount);
    detected_camera_offset_ = f.camera_offset;
  } else if (!sensors.stereo_unchanged) {
    return in;
  }
  // The robot's own estimate of where it stands places the people.
  in.people = PeopleInMap(detected_.people, CameraFloorInMap(in.robot, detected_camera_offset_),
                          config_->loop.max_detection_range_m);
  in.fresh_detection = true;
  in.detection_time = sensors.time;
  commands->people = in.people;
  if (state_.find("look") != std::string::npos) {
    std::string seen = "detected " + std::to_string(in.people.size()) + ":";
    for (const auto& p : in.people) {
      seen += " (" + FormatFixed(p.x, 2) + ", " + FormatFixed(p.y, 2) + ", " +
              FormatFixed(p.facing * 180 / M_PI, 0) + " deg)";
    }
    commands->events.push_back({LoopEvent::Kind::kDetected, seen});
  }
  return in;
}

void RobotLoop::Move(const RobotSensors& sensors, const MotionRequest& request,
                     RobotCommands* commands) {
  MotionOutput m =
      motion_.Step(sensors.time, localizer_.Estimate(), sensors.ranges, blocked_, request);
  arrived_ = m.arrived;
  commands->replanned = m.replanned;
  for (std::string& line : m.log) {
    commands->events.push_back({LoopEvent::Kind::kNavigation, std::move(line)});
  }
  // Base control is the last guard: every command goes through it. It tells the map's walls from
  // people by the localization estimate, as the ROS base_control does by the map and tf.
  const Pose2 estimate = localizer_.Estimate();
  const navigation::GridPlanner& planner = motion_.navigator().Planner();
  const navigation::BaseControlOutput guarded = base_control_.Step(
      sensors.time, m.velocity, sensors.ranges, sensors.time, sensors.bumped,
      [&](const Eigen::Vector2d& p) { return planner.MapClearance(TransformPoint(estimate, p)); });
  blocked_ = guarded.blocked;
  commands->blocked = guarded.blocked;
  commands->velocity = guarded.velocity;
}

RobotCommands RobotLoop::Step(const RobotSensors& sensors) {
  RobotCommands c;
  bool cup_frame = false;
  ErrandInput in;
  in.sensing = Sense(sensors, false, &c, &cup_frame);
  in.order = sensors.order;
  in.navigation_arrived = arrived_;
  in.navigation_failed = motion_.LegFailed();
  if (in.navigation_failed) in.navigation_failure = motion_.LegFailure();
  in.speech_done = !sensors.speaking;
  if (cup_frame) in.camera = sensors.cup_holder;
  ErrandDecision d = errand_.Step(in);
  if (on_decision) on_decision(in, d);
  if (d.speech) {
    c.speech = d.speech;
    c.events.push_back({LoopEvent::Kind::kSpeech, "says \"" + *d.speech + "\""});
  }
  c.pan_tilt = d.pan_tilt;
  Move(sensors, {d.goal, d.velocity, d.leg}, &c);
  if (d.line_state) service_ = d.service;
  if (d.state != state_) {
    state_ = d.state;
    c.state_changed = true;
  }
  c.decision = std::move(d);
  return c;
}

RobotCommands RobotLoop::StepScripted(const RobotSensors& sensors, const MotionRequest& request) {
  RobotCommands c;
  bool cup_frame = false;
  Sense(sensors, true, &c, &cup_frame);
  Move(sensors, request, &c);
  return c;
}

}  // namespace stand_in_line::robot
