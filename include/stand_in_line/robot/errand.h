#pragma once

// The robot's behaviour for one cycle, whichever it runs: standing in one line (paper §3.2,
// behavior::StandInLine) or the coffee errand around it (Table 2, behavior::CoffeeTask). It turns
// the behaviour's output into one decision the rest of the robot acts on — where to go and how
// (a short goal driven directly, or a navigation leg to plan and follow), what to say and where
// to look, whether the robot stands in line and at which place, which camera it needs next, and
// its state as one name ("stand_in_line/in_line") — so that the headless trials and the ROS
// behaviour nodes read the same decisions from the same code.
//
// Frames: the map frame (REP-105), range readings in base_link. No clock, no ROS.

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "stand_in_line/behavior/coffee_task.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/robot/motion.h"
#include "stand_in_line/robot/robot_config.h"

namespace stand_in_line::robot {

struct ErrandInput {
  // Time [s], the robot's estimate, people (map frame) when a detection is fresh, readings,
  // the answer to a question, which servers of the chosen line are free.
  behavior::StandInLineInput sensing;
  // The coffee errand only:
  std::optional<behavior::Order> order;  // an order arrived this cycle
  bool navigation_arrived = false;       // the last navigation leg reached its goal
  bool navigation_failed = false;        // ... or was given up
  std::string navigation_failure;        // why it was given up, when known ("" otherwise)
  bool speech_done = true;               // nothing is being spoken
  cv::Mat camera;                        // a cup-holder frame this cycle (empty = none)
};

struct ErrandDecision {
  std::optional<Pose2> goal;         // motion goal, map frame
  std::optional<Velocity> velocity;  // or a direct velocity (stop = zero)
  std::optional<behavior::PanTilt> pan_tilt;
  std::optional<std::string> speech;  // say this (once)
  // `goal` is a navigation leg (plan and follow): the errand's legs, and the short goals the
  // ShortGoalRouter plans; else a short goal driven directly.
  bool leg = false;
  std::string state;   // "in_line", or "stand_in_line/in_line" for the errand
  std::string why;     // why it is in that state (the line's reason while standing in line)
  std::string reason;  // the outcome's reason
  bool in_line =
      false;       // stands in line: in line, asking, at a server; ordering, waiting, thanking
  int place = -1;  // people believed ahead while in line (0: being served); -1 otherwise
  bool done = false;
  bool failed = false;
  int service = 0;            // the chosen line: an index into the task's services
  std::optional<int> server;  // the server of a line feeding several it goes to
  std::optional<behavior::LineState> line_state;      // the line behaviour's state, if it runs
  std::optional<behavior::CoffeeState> coffee_state;  // the errand's state (coffee only)
  int table_step = 0;  // Table 2's step 1-8 (coffee only; 0 otherwise)
};

class Errand {
 public:
  enum class Kind { kLine, kCoffee };
  // Throws OptionError on bad options, std::invalid_argument on a bad task. With the site's `map`
  // (and config.loop.plan_short_goals) the line task's short goals that need it, all but taking
  // the head, are decided navigation legs (ShortGoalRouter, robot/motion.h); the head's and,
  // without the map, all goals are driven directly. (The
  // coffee errand's own legs are planned; its line part's goals are driven directly.)
  Errand(Kind kind, const RobotConfig& config, behavior::StandInLineTask task,
         const navigation::OccupancyMap* map = nullptr);

  ErrandDecision Step(const ErrandInput& in);
  // A cycle in which sensing failed at `time` [s]: `missing` names what (e.g. "no robot pose"),
  // `hint` what to check ("is navigation running?"; may be empty). The behaviour is not stepped
  // (it needs the robot's pose) but its clock runs: the current state's time-out fires as it
  // would have (its reason naming `missing`), and sensing lost for longer than the loop's
  // sensing_timeout_s ends the errand failed with "<missing> for <N> s: <hint>". The decision
  // stops the robot. A sensed Step afterwards resumes where the behaviour was.
  ErrandDecision StepUnsensed(double time, const std::string& missing,
                              const std::string& hint = "");
  // Whether the behaviour waits for a fresh detection to go on (choosing the line, looking;
  // behavior::StandInLine::WaitsForDetection).
  bool WaitsForDetection() const;
  // A cycle at `time` [s] in which the detections have stopped (the camera's node is gone:
  // `missing` names what, `hint` what to check) while the behaviour WaitsForDetection. Unlike
  // StepUnsensed, the state's clock is held: its time-out counts the time it had detections, so
  // that a camera that restarts resumes a look rather than ending it ("look: time-out after
  // 5 s"). Detections away longer than sensing_timeout_s end the errand failed with
  // "<missing> for <N> s: <hint>". The decision stops the robot; the next Step resumes the state
  // with its clock moved on by the time held.
  ErrandDecision StepWithoutDetections(double time, const std::string& missing,
                                       const std::string& hint = "");

  Kind kind() const { return kind_; }
  // At the line: the line task, or the errand from standing in line to thanking. Localization
  // holds and perception serves the line only then.
  bool AtLine() const;
  // Whether localization holds (robot::Localizer: the estimate carried on by odometry) with the
  // robot at `robot` (map): at the line — but while the line behaviour chooses its line or
  // approaches it, only within config.loop.localize_beyond_m of a point of service (default 0:
  // never). The line task's approach may cross a building with only walls around, and dead
  // reckoning drifts; the coffee errand's legs do that crossing (localized), so its line part,
  // approach included, holds as it did.
  bool HoldsLocalization(const Pose2& robot) const;
  // The camera the current state looks through.
  behavior::CoffeeCamera Camera() const;
  const behavior::StandInLine& Line() const;
  // The line-of-people model from the next Step on (behavior::StandInLine::SetLineModel).
  void SetLineModel(const social::LineModel& model);
  const behavior::StandInLineTask& Task() const { return task_; }

 private:
  ErrandDecision Decide(const ErrandInput& in);  // the behaviour's decision, before routing
  // A stopped decision naming the current state and `missing` (the cycles without sensing).
  ErrandDecision Stopped(const std::string& missing) const;
  // Sensing lost for `lost_for` [s] of at least sensing_timeout_s: ends the errand (*d failed,
  // its reason "<missing> for <N> s: <hint>"), for good.
  void EndIfLostTooLong(double lost_for, const std::string& missing, const std::string& hint,
                        ErrandDecision* d);
  // Ends a hold (StepWithoutDetections) at `time` [s]: the behaviour's clock moves on by it.
  void ResumeHeldClock(double time);

  Kind kind_;
  behavior::StandInLineTask task_;
  std::optional<behavior::StandInLine> line_;
  std::optional<behavior::CoffeeTask> coffee_;
  std::optional<ShortGoalRouter> router_;
  double sensing_timeout_s_ = 10.0;       // [s] RobotLoopOptions::sensing_timeout_s
  double localize_beyond_m_ = 0.0;        // [m] RobotLoopOptions::localize_beyond_m
  std::optional<double> unsensed_since_;  // [s] sensing has failed since
  std::optional<double> held_since_;      // [s] detections have been away since (held clock)
  std::optional<std::string> lost_;       // the errand ended for lack of sensing: why
};

}  // namespace stand_in_line::robot
