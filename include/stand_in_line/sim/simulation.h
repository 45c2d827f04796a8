#pragma once

// The simulated world of a scenario: the map's walls as Bullet boxes, one queueing
// crowd per service point (a point another line feeds has an empty one: nobody queues there, the
// feeding line's crowd serves its customers there), arrivals, bystanders, the attendant, and Xavier
// (the URDF's base, sonar ring, laser strip, pan-tilt stereo head and cup holder). It knows nothing
// of the robot's software: the caller (a headless trial, or the ROS `sim` node) reads the sensors,
// commands velocities, pan/tilt and speech, and tells it when the robot stands in line. Everything
// the judge of a trial needs is here as ground truth.
//
// Frames: the world frame is the map frame of the scenario (REP-105 `map`); robot poses are
// base_link in it. Time starts at 0 after a warm-up in which the initial line settles.
// Deterministic for a seed; no clock, no ROS.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stand_in_line/behavior/range_sensing.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/sim/base_motion.h"
#include "stand_in_line/sim/crowd.h"
#include "stand_in_line/sim/range_sensors.h"
#include "stand_in_line/sim/robot_model.h"
#include "stand_in_line/sim/scenario.h"
#include "stand_in_line/sim/stereo_renderer.h"
#include "stand_in_line/sim/world.h"

namespace stand_in_line::sim {

// config/sim.yaml: simulation.
struct SimulationOptions {
  double control_period_s = 0.1;  // [s] one Step(): motion, people, sonar and laser (10 Hz)
  // The rendered cameras: an ideal rectified pair; the baseline comes from the URDF. Chosen:
  // 320 x 240 with a 77 deg horizontal field of view (fx 200 px), the resolution class of the
  // paper's SVS cameras, whose people detection the paper ran at 800 ms a frame.
  int camera_width = 320;    // [px]
  int camera_height = 240;   // [px]
  double camera_fx = 200.0;  // [px]
  int supersampling = 1;     // rays per pixel per axis (see RenderOptions)
  // "analytic" (exact ray tests of the bodies' solids) or "bullet" (the ray-cast reference:
  // Bullet's meshes, slower; see sim/stereo_renderer.h).
  std::string renderer = "analytic";
  double image_noise_stddev = 2.0;  // [grey levels]
  // [rad/s] the pan-tilt unit's slew rate (Directed Perception PTU: ~2 rad/s; the URDF's joint
  // velocity limit is the same).
  double pan_tilt_rate_radps = 2.0;
  double warmup_s = 5.0;  // [s] the initial line settles before time 0
  // [m] initial people are placed this far apart along the line before the warm-up.
  double initial_spacing_m = 0.75;
  // [m] arrivals appear this far beyond the line's end (along it) unless `arrivals.from` is set.
  double arrival_distance_m = 5.0;
  double speech_words_per_s = 2.5;  // speaking time of an utterance (~150 words a minute)
  double answer_delay_s = 1.5;      // [s] a person asked "are you in line?" answers after this
  double ask_range_m = 2.0;         // [m] the person asked is the nearest this close in front
  // [s] the attendant puts the cup in the holder this long after the order (uniform).
  double cup_delay_min_s = 10.0;
  double cup_delay_max_s = 30.0;
  // [m] the attendant serves the robot when it stands this close to the point of service at the
  // head of the line.
  double serve_distance_m = 0.6;
  double cup_size_m = 0.08;  // [m] the cup: a box this wide and 1.2x as tall in the holder

  static SimulationOptions Load(OptionReader& reader);
  void Validate() const;
};

// Which side of service point `index`'s line the robot comes from: +1 when its start lies
// counter-clockwise of the line direction, else -1. The robot views the line from that side and
// served people leave to the other.
int ApproachSide(const Scenario& scenario, int index);

// One person of the simulation with their ground truth.
struct SimPerson {
  int line = -1;    // the service point whose crowd they belong to (bystanders: 0)
  int member = -1;  // index in that crowd
  PersonSpec spec;  // current pose included
  enum class Role { kInLine, kBystander, kLeft } role = Role::kInLine;
  bool backwards = false;  // stands facing away from the one ahead
};

class Simulation {
 public:
  // Throws OptionError for bad options, std::invalid_argument for a scenario Scenario::Load
  // would reject (people in line at a fed server).
  Simulation(const Scenario& scenario, const RobotModel& robot, SimulationOptions options,
             CrowdOptions crowd, BaseMotionOptions base, social::PersonalSpace space,
             std::uint64_t seed);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // ---- commands --------------------------------------------------------------------------
  void Command(double v, double w);  // base velocity (clipped by the base's limits)
  // Pan-tilt target [rad], in the URDF's joint convention (positive tilt = down); clamped to the
  // joint limits and reached at the slew rate.
  void CommandPanTilt(double pan, double tilt);
  // The robot says `text`: the attendant takes an order for coffee when the robot is served at
  // the head of a line (within serve_distance_m of its service pose, or of one of its servers
  // for a line that feeds several), and the person asked "... in line?" answers.
  void Say(const std::string& text);
  // The robot stands in line `line` with `place` people ahead (the people behind then keep
  // their distance from it), or not (nullopt).
  // SetRobotInLine resets SetRobotAtServer.
  void SetRobotInLine(std::optional<int> line, int place);
  // The robot, at the head of its line (SetRobotInLine) that feeds several servers, goes to /
  // is served at server `server` (an index into the line's `feeds`), or at none (nullopt): it
  // then leaves the line (the next person moves up to the wait spot), that server is busy and
  // nobody walks to it. Throws std::out_of_range when the robot's line has no such server.
  void SetRobotAtServer(std::optional<int> server);
  // Why the robot, in its line (SetRobotInLine), may not go to server `server` now, said as what
  // follows "went to": "server N, which line L does not have", "server S with K people still
  // ahead", "server S while someone else was there"; nullopt when it may (it is the head and the
  // server is free). A trial ends on such a request; the ROS sim logs it.
  std::optional<std::string> ServerRefusal(int server) const;
  // Why the attendant would not take an order for coffee said now, said as what follows "not
  // taken:": "the robot is in no line", "K people are still ahead of the robot", "the robot is
  // D m from the point of service (served within serve_distance_m)", "already taken"; nullopt
  // when it would. The ROS sim logs it (a trial's judge sees the outcome).
  std::optional<std::string> OrderRefusal() const;
  // Whether `text` orders coffee (it says "coffee", in any case): what Say listens for.
  static bool OrdersCoffee(const std::string& text);

  // Advances one control period.
  void Step();

  // ---- sensing (what the robot gets) ------------------------------------------------------
  double Time() const { return time_; }
  double ControlPeriod() const { return options_.control_period_s; }
  Pose2 Odometry() const { return base_.Odometry(); }
  const Eigen::Matrix3d& OdometryCovariance() const { return base_.OdometryCovariance(); }
  bool Bumped() const { return base_.Bumped(); }
  Velocity BaseVelocity() const { return base_.Current(); }
  // Sonar and laser of the last Step, in base_link (sonar ranges from the base_link origin).
  const RangeReadings& Ranges() const { return ranges_; }
  const std::vector<double>& SonarRanges() const { return sonar_; }  // from each transducer [m]
  const LaserScan& Laser() const { return laser_; }
  double Pan() const { return pan_; }
  double Tilt() const { return tilt_; }

  // The stereo pair from the head's current pose, and where it was taken from: the detector's
  // robot frame (origin on the floor under the left camera, x = the robot's forward) sits at
  // `camera_offset` in base_link with `mount`.
  struct StereoFrame {
    StereoImages images;
    perception::StereoCalibration calibration;
    perception::CameraMount mount;
    Eigen::Vector2d camera_offset = Eigen::Vector2d::Zero();  // [m] base_link
    double time = 0;
  };
  StereoFrame RenderStereo() const;
  // Everything RenderStereo's images depend on that changes while the world runs: the robot's
  // true pose, pan and tilt, and every person's pose. Equal views give identical images (the
  // renderer's noise is seeded per pixel row, not per frame), so a consumer may keep the frame
  // (and what it made of it) while the view stays the same.
  std::vector<double> View() const;
  // The left camera's view of the robot's own cup holder (and the cup once it is there), at
  // the head's current pan and tilt.
  cv::Mat RenderHolderView() const;
  const perception::StereoCalibration& Calibration() const { return calibration_; }

  // An answer to a question that arrived since the last call (kNone when none).
  behavior::Answer TakeAnswer();
  bool Speaking() const { return time_ < speech_end_; }

  // ---- ground truth --------------------------------------------------------------------
  const Scenario& scenario() const { return scenario_; }
  const RobotModel& robot() const { return *robot_; }
  const World& world() const { return world_; }
  Pose2 TruePose() const { return base_.TruePose(); }
  int NumLines() const { return static_cast<int>(crowds_.size()); }
  const Crowd& crowd(int line) const { return *crowds_.at(line); }
  const std::vector<SimPerson>& People() const { return people_; }
  // World person index of crowd `line`'s member `member`.
  int WorldIndex(int line, int member) const { return world_index_.at(line).at(member); }
  bool OrderTaken() const { return order_taken_; }
  bool CupInHolder() const { return cup_placed_; }
  std::optional<int> RobotLine() const { return robot_line_; }
  int RobotPlace() const;  // people ahead of the robot in its line (crowd's count), 0 if none
  std::optional<int> RobotServer() const { return robot_server_; }
  // Whether service point `line` is a line people queue in (not a server another line feeds).
  bool IsLine(int line) const;
  // Per server of line `line` (its `feeds` order; empty without): nobody walks to or is served
  // at it, and the robot is not at it (SetRobotAtServer).
  std::vector<bool> ServersFree(int line) const;
  // [m] from the robot (true pose) to where line `line` serves: its service pose, or the nearest
  // of the servers it feeds.
  double DistanceToService(int line) const;
  // [m] the smallest gap between the robot and any person, capped at 1 m; <= 0 is contact. The
  // robot is its URDF's bodies: the 0.80 m base cylinder (horizontal rays at Base::kRingHeights,
  // where the base's own contact test looks), the cup holder and the pan-tilt head.
  double PersonClearance() const;
  // The same gap to the people `counts(world person index)` says count; the others are not
  // there for it (a bystander is measured through the person ahead of the robot).
  double PersonClearance(const std::function<bool(int)>& counts) const;
  int Arrivals() const { return arrivals_; }

 private:
  PersonSpec RandomPerson(bool* backwards);
  void AddToLine(int line, const PersonSpec& spec, bool backwards);
  // A new person appears (the line's arrival rate or times): false, and nobody appears, when
  // their spot is on the robot or on someone (ClearToAppear) for 2 m along the line.
  bool Arrive();
  // Whether a person may appear at `at` (map frame): clear of the robot's base and of everyone.
  bool ClearToAppear(const Eigen::Vector2d& at) const;
  int ShortestLine() const;
  void SyncWorld();
  void Sense();
  Eigen::Isometry3d BaseInWorld() const;
  // The left camera at the head's pan and tilt (URDF) as the detector's mount, and where the
  // floor point under it lies in base_link.
  perception::CameraMount LeftCamera(Eigen::Vector2d* offset) const;

  Scenario scenario_;
  const RobotModel* robot_;
  SimulationOptions options_;
  std::mt19937 rng_;
  std::mt19937 body_rng_;  // the people's bodies (DrawBody)
  World world_;
  std::vector<std::unique_ptr<Crowd>> crowds_;
  std::vector<std::vector<int>> world_index_;  // [line][member] -> world person
  std::vector<SimPerson> people_;              // by world person index
  Base base_;
  RangeSensors sensors_;
  perception::StereoCalibration calibration_;
  RenderOptions render_options_;
  // The stereo pair's renderer, made at the first frame and moved for each (it keeps the image
  // noise it has drawn).
  mutable std::optional<StereoRenderer> stereo_renderer_;

  double time_ = 0;
  std::vector<double> arrival_times_;
  size_t next_arrival_ = 0;
  int arrivals_ = 0;
  double pan_ = 0, tilt_ = 0, pan_target_ = 0, tilt_target_ = 0;
  std::optional<int> robot_line_;
  int robot_place_ = 0;
  std::optional<int> robot_server_;

  double speech_end_ = 0;
  behavior::Answer pending_answer_ = behavior::Answer::kNone;
  double answer_time_ = 0;
  bool order_taken_ = false;
  double cup_time_ = 0;
  bool cup_placed_ = false;

  RangeReadings ranges_;
  std::vector<double> sonar_;
  LaserScan laser_;
};

}  // namespace stand_in_line::sim
