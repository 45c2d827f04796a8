#pragma once

// Headless trials (issue 4 §3): the robot's software in the loop of a Simulation —
// rendered stereo → the people detector (Table 1) → the stand-in-line behaviour (§3.2) or the
// coffee errand (Table 2) → motion → the world — judged against the simulator's ground truth.
//
// The judge (success needs all of these):
//   - the robot is served at the head: it stands at the point of service with nobody ahead when
//     the behaviour reports done (line task) or the cup is delivered (coffee task). For a line
//     that feeds several servers (`feeds`) that is within serve_distance_m of one of its servers
//     (the wait spot is not enough), which it went to from the head of the line while nobody
//     was walking to or served at it;
//   - served after exactly the people who were in line before it entered — a person who had
//     joined (reached their place) and stands behind the robot when it enters is a line cut;
//   - never touched a person (a contact is a collision);
//   - within the scenario's time limit.
// A wait behind a bystander that never moves ends in the behaviour's time-out or the time limit
// and is reported as such.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "stand_in_line/behavior/coffee_task.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/navigation/base_control.h"
#include "stand_in_line/navigation/go_to_goal.h"
#include "stand_in_line/navigation/navigator.h"
#include "stand_in_line/navigation/particle_filter.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/sim/simulation.h"

namespace stand_in_line::sim {

// config/sim.yaml: robot (the robot-side loop).
struct RobotLoopOptions {
  // [s] a detection every this long (paper §4: the stereo module processed a frame in 800 ms).
  double perception_period_s = 0.8;
  // [m] a detection farther than this from the camera is dropped (paper §5: ~4 m range).
  double max_detection_range_m = 4.5;
  // Go-to-goal driving of the line behaviour's short goals (navigation/go_to_goal.h): turn in
  // place when the heading error exceeds this [rad], else drive with a proportional turn.
  double turn_in_place_rad = 0.35;
  double heading_gain = 1.5;   // [1/s]
  double distance_gain = 0.8;  // [1/s]
  // Where the robot believes it is: "mcl" (navigation::ParticleFilter on odometry, laser and
  // sonar against the map, issue 5) or "odometry" (dead reckoning).
  std::string localization = "mcl";
  // [m], [rad] the filter starts spread this much around the known start pose.
  double initial_spread_m = 0.10;
  double initial_spread_rad = 0.05;

  static RobotLoopOptions Load(OptionReader& reader);
  void Validate() const;
};

// Everything a trial loads, from the package's config files:
//   config/sim.yaml         simulation, crowd, base, robot (RobotLoopOptions)
//   config/navigation.yaml  localization, planning, path following, base control
//   config/perception.yaml  the detector
//   config/behavior.yaml    stand_in_line, coffee_task, line_model
//   data/personal_space.yaml, urdf/xavier.urdf + urdf/xavier_sensors.yaml
struct TrialConfig {
  SimulationOptions simulation;
  CrowdOptions crowd;
  BaseMotionOptions base;
  RobotLoopOptions robot_loop;
  perception::PerceptionOptions perception;
  navigation::NavigationOptions navigation;
  behavior::StandInLineOptions line;
  behavior::CoffeeTaskOptions coffee;
  social::LineOptions line_model;
  social::PersonalSpace space;
  std::shared_ptr<const RobotModel> robot;

  // Throws OptionError (or std::runtime_error for the URDF) naming the file and the key.
  static TrialConfig Load(const std::string& package_root);
};

// The go-to-goal driving of the robot loop's options (the gains of config/sim.yaml's robot).
navigation::GoToGoalOptions GoToGoalOptionsOf(const RobotLoopOptions& loop);

// The stand-in-line task of a scenario: one ServicePoint per line (Scenario::Lines(): task service
// k is scenario service point Lines()[k]; fed servers are no line), viewed from the side of its
// line the robot starts on (ApproachSide), with the poses of the servers it feeds and the mean
// of its service times (divided by the number of servers: the line moves up that often).
behavior::StandInLineTask TaskOf(const Scenario& scenario);

// The package root: the nearest folder at or above `start` holding package.xml (empty if none).
std::string FindPackageRoot(const std::string& start);

struct TrialResult {
  std::uint64_t seed = 0;
  bool success = false;
  std::string reason;
  double time_s = 0;             // sim time at the end
  int collisions = 0;            // contacts with a person
  int line_cuts = 0;             // people already in line the robot went ahead of
  double min_clearance_m = 1.0;  // smallest gap between the base and a person
  double spacing_error_m = 0;    // mean |gap to the one ahead - in-between distance|, in line
  int place_at_entry = -1;       // people ahead when the robot entered (-1: never entered)
  int served_before = 0;         // people served while the robot was in line
  int arrivals = 0;
  double distance_m = 0;        // travelled (true path)
  double odometry_error_m = 0;  // [m] of dead reckoning at the end
  // [m] of the robot's pose estimate (localization): mean and max over the run, and when it
  // reached the head of the line (-1: never).
  double localization_error_mean_m = 0;
  double localization_error_max_m = 0;
  double localization_error_at_counter_m = -1;
  int replans = 0;         // navigation re-plans
  int guard_stops = 0;     // control cycles in which base control stopped a translation
  bool delivered = false;  // coffee task: the cup came back to where it was ordered
  std::string final_state;
  std::vector<std::pair<std::string, double>> state_times;  // [s] per behaviour state

  // What happened, in order: state changes with their reasons, entering the line, people
  // served ahead, speech, the cup, the outcome. Each entry is (sim time [s], text).
  std::vector<std::pair<double, std::string>> log;

  nlohmann::ordered_json ToJson() const;
};

// One snapshot for drawing a trial (Figure 16).
struct TraceFrame {
  double time = 0;
  RobotPose robot;
  std::string state;
  struct Person {
    double x, y, facing;
    bool in_line, bystander;
  };
  std::vector<Person> people;
};

class Trial {
 public:
  // The config must outlive the trial. Throws like Simulation.
  Trial(const Scenario& scenario, const TrialConfig& config, std::uint64_t seed);
  ~Trial();

  // One control period; false once the trial has ended (Result() is then final).
  bool Step();
  TrialResult Run();  // steps until the end
  const TrialResult& Result() const { return result_; }

  const Simulation& simulation() const { return *sim_; }
  const std::vector<TraceFrame>& Trace() const { return trace_; }
  void RecordTrace(double every_s) { trace_every_ = every_s; }
  // Called after every step (for the ROS node or tests to watch); may be empty.
  std::function<void(const Trial&)> on_step;

  // A scripted robot, for testing the judge (e.g. one that pushes in ahead of the line): when
  // set, it is called every step instead of the behaviour (and no stereo frame is rendered or
  // detected); its command drives the robot through the same go-to-goal driving and guard, and
  // the judge treats `in_line` and `done` as it treats the behaviour's in-line states and done.
  struct ScriptCommand {
    std::optional<social::Pose2> goal;           // drive there (map frame)
    std::optional<behavior::Velocity> velocity;  // or this velocity
    bool in_line = false;       // the robot claims to stand in line (the judge's entry)
    bool done = false;          // the robot claims to be served (ends the trial)
    int service = 0;            // the service point (line) it stands in: a scenario index
    std::optional<int> server;  // it goes to this server of its line (an index into `feeds`)
    std::string state = "Scripted";
  };
  std::function<ScriptCommand(const Trial&)> script;

  // Where the judge stands.
  bool Entered() const { return entered_; }
  const std::string& BehaviourState() const { return state_; }

 private:
  void Perceive(behavior::StandInLineInput* in);
  behavior::StandInLineInput Sense();
  void Act(const std::optional<social::Pose2>& goal,
           const std::optional<behavior::Velocity>& velocity,
           const std::optional<behavior::PanTilt>& pan_tilt,
           const std::optional<std::string>& speech);
  // The robot is at the line (the line task, or the errand from standing in line to thanking):
  // perception runs and the pose is dead-reckoned.
  bool LinePhase() const;
  bool DriveTo(const social::Pose2& goal, double* v, double* w) const;
  // Navigation to a far goal (the coffee errand's legs): plan, follow, re-plan when blocked.
  bool Navigate(const social::Pose2& goal, double* v, double* w);
  void Localize();
  social::Pose2 Estimate() const;
  void Judge(bool in_line_state);
  // The scenario index of the behaviour's task service `service`.
  int LineIndex(int service) const;
  // The robot leaves the head of its line for server `server` (the behaviour's GoToServer):
  // ends the trial when people are still ahead of it or the server is taken, else tells the
  // simulation.
  void GoToServer(int server);
  void End(bool success, const std::string& reason);
  void Record();
  void Log(const std::string& text);
  void AddStateTime();  // the time since state_since_ to state_'s total

  const TrialConfig* config_;
  Scenario scenario_;
  std::unique_ptr<Simulation> sim_;
  std::optional<navigation::ParticleFilter> filter_;
  navigation::BaseControl base_control_;
  std::optional<navigation::Navigator> navigator_;
  std::optional<social::Pose2> nav_goal_;
  bool nav_failed_ = false;
  RobotPose last_odometry_;
  double loc_error_sum_ = 0;
  int loc_samples_ = 0;
  bool blocked_ = false;
  bool use_navigator_ = false;   // this cycle's goal is a navigation leg
  bool dead_reckoning_ = false;  // in line: the estimate follows odometry from anchor_
  social::Pose2 anchor_;
  RobotPose anchor_odometry_;
  perception::PeopleDetector detector_;
  std::optional<behavior::StandInLine> line_;
  std::optional<behavior::CoffeeTask> coffee_;
  TrialResult result_;
  bool ended_ = false;

  double next_perception_ = 0;
  // The last stereo frame's view and detection: while the robot and everyone stand still (most
  // of a wait in line), the same view gives the same images, so they are not rendered again.
  std::vector<double> detected_view_;
  perception::DetectionResult detected_;
  Eigen::Vector2d detected_camera_offset_ = Eigen::Vector2d::Zero();
  bool holder_frame_ = false;  // this cycle's camera frame is the cup holder's (wait_for_cup)
  bool arrived_ = false;
  bool entered_ = false;
  std::vector<int> lines_;  // Scenario::Lines(): the behaviour's task services
  int service_ = 0;         // the service point (line) the behaviour chose: a scenario index
  std::string state_;
  double state_since_ = 0;
  double last_spacing_sample_ = 0;  // [s]
  double spacing_sum_ = 0;
  int spacing_samples_ = 0;
  bool in_contact_ = false;
  RobotPose last_pose_;
  bool order_given_ = false;

  double trace_every_ = 0;
  double next_trace_ = 0;
  std::vector<TraceFrame> trace_;
};

}  // namespace stand_in_line::sim
