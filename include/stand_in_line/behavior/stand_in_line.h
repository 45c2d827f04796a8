#pragma once

// Standing in line (paper §3.2), as one state machine stepped once per cycle, plus what the paper
// names as its failures and future work (§5): watching for people who join first while moving into
// place, asking a still person off the line's axis "Excuse me, are you in line?", one line feeding
// several servers, and choosing the shortest of several lines.
//
// Frames: poses and people are in the map frame, range readings in base_link (REP-103/105).
// No clock: every Input carries the time [s]. Each state is one small member function; Step()
// only checks the state's time-out and dispatches.
//
//   ChooseLine ─► Approach ─► Look ─┬─ nobody ──────► TakeHead ─┐
//   (several lines)             ▲   ├─ more people ─► MoveDownLine ─► Look
//                               │   └─ nobody new ──► EnterLine ─► InLine ◄──┐
//                               └── someone joined first (re-plans EnterLine) │
//   InLine ─┬─ still person off the axis ─► AskInLine ─ no ─► Pass ───────────┘
//           └─ counter close / at the head ─► AtHead: done, or WaitForServer ─► GoToServer ─► Done

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stand_in_line/behavior/range_sensing.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/perception/person.h"
#include "stand_in_line/social/line_model.h"
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::behavior {

struct StandInLineTimeouts {
  // [s] per state; exceeding one fails the behaviour with a reason naming the state. Chosen: at
  // the paper's 20 cm/s (§5) 120 s covers 24 m of approach; a look waits for a few 800 ms
  // detection cycles (§4); 20 min in line is a long coffee queue.
  double choose_line_s = 10;
  double approach_s = 120;
  // [s/m] the approach also gets this much per metre of the straight distance to its view pose
  // when it begins: a planned approach from another room goes round walls and furniture.
  // Chosen: twice the paper's 20 cm/s (5 s/m) for the detours.
  double approach_s_per_m = 10;
  double look_s = 5;
  double move_s = 60;
  double enter_s = 60;
  double in_line_s = 1200;
  double ask_s = 15;  // waiting for the answer; no answer = "yes" (stay, the polite default)
  double pass_s = 60;
  double wait_for_server_s = 600;
  double go_to_server_s = 60;

  static StandInLineTimeouts Load(OptionReader& reader);
  void Validate() const;
};

struct StandInLineOptions {
  double look_distance_m = 1.5;  // [m] view the line from 150 cm (paper §3.2, §5)
  double max_speed_mps = 0.2;    // [m/s] (paper §5: 20 cm/s for safety)
  // [rad/s] chosen: a quarter turn in ~3 s, slow enough for the stereo images to stay sharp.
  double max_turn_rate_radps = 0.5;
  // [m], [rad] a motion goal is reached within these (chosen: the 10 cm and ~10 deg a
  // probabilistic localizer keeps indoors).
  double goal_tolerance_m = 0.10;
  double goal_tolerance_rad = 0.2;
  // [m], [s] a server's place is the customer's spot at a counter: when the robot has come
  // within server_reach_m of it and got no closer (by 2 cm) for server_settle_s, something
  // (the counter's edge, a customer still stepping away) keeps it there, and it is at the server
  // (within goal_tolerance_m it is only turning to face the counter).
  double server_reach_m = 0.3;
  double server_settle_s = 5.0;
  // [m] a detection this close to a known person is that person (stereo centres are good to
  // ~10 cm, people sway; the queue spacing is >= 0.56 m).
  double same_person_m = 0.3;
  // [rad] a re-detected person whose facing differs from the known one by more than this is
  // taken as a front-back flip of the detector and keeps the known facing (chosen: 120 deg, well
  // beyond the line model's 45 deg facing tolerance and people's shuffling in line).
  double flip_rad = 2.0943951023931953;
  // Give up after this many looks down the line (chosen: 12 looks of ~0.73 m = a line of ~9 m).
  int max_looks = 12;
  // [m] body centre of a person behind the nearest range return from their back (chest depth
  // ~25-30 cm: the back is ~15 cm behind the centre).
  double person_center_offset_m = 0.15;
  // [m] in line, no motion while the spacing to the person ahead is within this of the
  // in-between distance (chosen: people do not shuffle for every 10 cm).
  double spacing_deadband_m = 0.10;
  double follow_gain = 0.8;  // [1/s] speed per metre of spacing error, capped at max speed
  double turn_gain = 1.0;    // [1/s] turn rate per radian of heading error
  // [m] a route point (where a person stood) is passed when the robot comes this close.
  double waypoint_reached_m = 0.3;
  // In line, the robot steers towards the person the laser sees ahead (FrontObservation's
  // bearing) while that return lies near the route the people ahead stood on; farther off
  // (someone leaving the counter, a passer-by) it steers along the route. "Near" is
  // laser_follow_m plus the return's range times tan(laser_follow_drift_rad): the route is in
  // the map frame and the dead-reckoned heading drifts (0.24 rad measured after a 6-person line
  // with 3 %/sqrt(rad) odometry noise), which moves a return seen 1.2 m ahead ~0.3 m off it.
  double laser_follow_m = 0.5;          // [m]
  double laser_follow_drift_rad = 0.3;  // [rad]
  // [m] along the route the robot steers towards the first point at least this far away, so a
  // point the drifting pose has passed to one side does not swing it round (pure pursuit).
  double route_lookahead_m = 0.8;
  // [m] the counter is reached when the laser sees it this close (robot radius 0.3 m, §4's
  // 24 inch base, plus a 25 cm reach for the attendant).
  double counter_stop_distance_m = 0.55;
  // [m] without a counter (a line to several servers), the head is reached this close to the
  // point of service with nobody in front.
  double head_reached_m = 0.3;
  // "Excuse me, are you in line?" (§5: ask "if there is no movement after a reasonable period"):
  double still_time_s = 30;      // [s] the person ahead has not moved for this long
  double still_motion_m = 0.15;  // [m] ... by more than this
  double off_axis_m = 0.35;      // [m] ... and stands this far off the line's axis
  std::string ask_text = "Excuse me, are you in line?";
  double pan_limit_rad = 2.775;  // [rad] the pan unit's range (Directed Perception: +-159 deg)
  FrontOptions front;
  StandInLineTimeouts timeouts;

  // Keys as the member names; `front` and `timeouts` are sections.
  static StandInLineOptions Load(OptionReader& reader);
  void Validate() const;
};

// One point of service and the line that forms at it.
struct ServicePoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // [m] map frame: where the head person stands
  double direction = 0;  // [rad] map frame: approximate direction the line extends
  // +1: the robot views the line from its left-hand side (CCW of `direction`), -1: right.
  int side = 1;
  // [s] mean time to serve one person, for the expected wait (people in line x this).
  double mean_service_s = 60;
  // Several servers fed by this one line (banks, airports, §5): the head goes to whichever frees;
  // empty = the point of service itself serves (a counter).
  std::vector<Pose2> servers;
};

struct StandInLineTask {
  std::vector<ServicePoint> services;  // one, or several lines to choose from
  void Validate() const;               // throws std::invalid_argument
};

enum class Answer { kNone, kYes, kNo };

struct StandInLineInput {
  double time = 0;  // [s]
  Pose2 robot;      // map frame
  // People from the last detection, in the map frame; empty = nobody seen. Used only when
  // `fresh_detection` (a new detection arrived this cycle), taken at `detection_time` [s].
  std::vector<perception::DetectedPerson> people;
  bool fresh_detection = false;
  double detection_time = 0;
  RangeReadings ranges;
  Answer answer = Answer::kNone;   // the reply to the last question, if one came this cycle
  std::vector<bool> servers_free;  // per server of the chosen service point
};

struct PanTilt {
  double pan = 0;   // [rad] CCW from the robot's front
  double tilt = 0;  // [rad] up positive
};

enum class LineState {
  kChooseLine,
  kApproach,
  kLook,
  kMoveDownLine,
  kTakeHead,
  kEnterLine,
  kInLine,
  kAskInLine,
  kPass,
  kWaitForServer,
  kGoToServer,
  kDone,
  kFailed,
};
const char* ToString(LineState state);
// The robot stands in line (a trial judge's entry; its place counts): in line, asking, passing,
// waiting for or going to a server, done.
bool InLineState(LineState state);

struct StandInLineOutput {
  std::optional<Pose2> goal;          // motion goal, map frame (navigation drives there)
  std::optional<Velocity> velocity;   // or a direct velocity command (stop = zero)
  std::optional<PanTilt> pan_tilt;    // camera request
  std::optional<std::string> speech;  // say this (once, on the cycle it appears)
  LineState state = LineState::kApproach;
  std::string state_name;
  std::string reason;  // why the machine is in this state
  bool done = false;
  bool failed = false;
  int service = 0;            // index of the chosen service point
  std::optional<int> server;  // the server gone to, for a multi-server line
};

class StandInLine {
 public:
  // Throws OptionError on bad options and std::invalid_argument on a bad task.
  StandInLine(StandInLineOptions options, social::LineModel model, StandInLineTask task);
  // The line model from the next Step on (its tolerances tuned live, dynamic_reconfigure); the
  // line already recognised is judged by it at the next look.
  void SetLineModel(social::LineModel model) { model_ = std::move(model); }

  StandInLineOutput Step(const StandInLineInput& in);
  // A cycle without sensing (no robot pose: the state cannot be stepped), at `time` [s]: the
  // current state's time-out still runs. When it has expired the behaviour fails, its reason
  // naming the state, the time-out and `cause` (what sensing lacked); returns true then.
  bool TimeOut(double time, const std::string& cause);
  // Holds the current state's clock for `seconds` (the time its input was away, as a camera that
  // restarts): its time-out counts from `seconds` later. Negative or NaN holds nothing.
  void Postpone(double seconds);
  // True in the states that wait for a fresh detection to go on (choosing the line, looking):
  // without detections they can only time out.
  bool WaitsForDetection() const;

  LineState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  // Where the robot views the (chosen, else first) line from: 150 cm beside the point of service,
  // facing the line (§3.2); the coffee task navigates here.
  Pose2 ApproachPose() const;
  // The people believed to be in line ahead of the robot, from the head (map frame).
  const std::vector<perception::DetectedPerson>& line() const { return line_; }
  // [m] centre-to-centre distance the robot keeps behind `ahead` (in-between case, §3.2), and
  // the closest it lets them come before backing up.
  double KeepDistance(const Pose2& robot, const Pose2& ahead) const;
  double BackUpDistance(const Pose2& robot, const Pose2& ahead) const;

 private:
  using Handler = void (StandInLine::*)(const StandInLineInput&, StandInLineOutput*);

  void ChooseLine(const StandInLineInput& in, StandInLineOutput* out);
  void Approach(const StandInLineInput& in, StandInLineOutput* out);
  void Look(const StandInLineInput& in, StandInLineOutput* out);
  void MoveDownLine(const StandInLineInput& in, StandInLineOutput* out);
  void TakeHead(const StandInLineInput& in, StandInLineOutput* out);
  void EnterLine(const StandInLineInput& in, StandInLineOutput* out);
  void InLine(const StandInLineInput& in, StandInLineOutput* out);
  void AskInLine(const StandInLineInput& in, StandInLineOutput* out);
  void Pass(const StandInLineInput& in, StandInLineOutput* out);
  void WaitForServer(const StandInLineInput& in, StandInLineOutput* out);
  void GoToServer(const StandInLineInput& in, StandInLineOutput* out);
  void Finished(const StandInLineInput& in, StandInLineOutput* out);

  static Handler HandlerOf(LineState state);
  double TimeoutOf(LineState state) const;
  void Enter(LineState state, double time, std::string reason);
  void Fail(double time, const std::string& reason);

  // Motion helpers.
  void GoTo(const Pose2& goal, const StandInLineInput& in, StandInLineOutput* out) const;
  bool Reached(const Pose2& goal, const Pose2& robot) const;
  void LookAt(const Eigen::Vector2d& target, const Pose2& robot, StandInLineOutput* out) const;
  void Stop(StandInLineOutput* out) const;

  // Line bookkeeping.
  const ServicePoint& service() const { return task_.services[service_]; }
  social::LineQuery Query() const;
  // Known line plus the new detections (a detection near a known person updates them).
  std::vector<perception::DetectedPerson> Merge(
      const std::vector<perception::DetectedPerson>& detected) const;
  // Re-finds the line from a fresh detection; true when it grew (someone new at its end).
  bool Reobserve(const StandInLineInput& in);
  // While moving into place: a fresh detection that shows a new end of the line re-plans the
  // goal behind it (state kEnterLine, reason `why` + where). True when it did.
  bool ReplanBehindNewEnd(const StandInLineInput& in, const std::string& why);
  Pose2 ViewPoseAcross(const Pose2& join, double direction) const;
  void AtHead(double time, const std::string& why);
  void StartInLine(double time, const std::string& why);
  // In line: follows the person detected ahead and whether they have been still.
  void UpdateFront(const StandInLineInput& in);
  // Asks the person ahead whether they are in line when still and off the axis; true if asked.
  bool MaybeAsk(const StandInLineInput& in, StandInLineOutput* out);
  // Forward speed [m/s] keeping the spacing to what is ahead.
  double FollowSpeed(const FrontObservation& front, const Pose2& robot);
  // [rad] heading error towards the next route point (the curve of the line).
  // With `front`, towards the person the laser sees ahead when they stand on the route.
  double HeadingError(const Pose2& robot, const FrontObservation* front = nullptr) const;
  // The turn rate [rad/s] that reduces a heading error [rad] (none within 0.05 rad).
  double TurnRate(double error) const;
  // Whether the person the laser sees ahead (front.bearing set) stands near the route: within
  // laser_follow_m plus their range times tan(laser_follow_drift_rad).
  bool PersonAheadOnRoute(const Pose2& robot, const FrontObservation& front) const;
  // [m] distance from `point` to the route's polyline (from the robot's next point to the head).
  double RouteDistance(const Eigen::Vector2d& point) const;
  // Whether the route's points from the robot's end to the head lie on one straight line.
  bool RestIsStraight() const;
  // [m] how far the person ahead (route_ point `index`) stands from the axis the people ahead
  // of them define.
  double AxisOffset(size_t index) const;

  StandInLineOptions options_;
  social::LineModel model_;
  StandInLineTask task_;

  LineState state_;
  std::string reason_;
  bool started_ = false;
  double entered_ = 0;  // [s] time the current state was entered
  size_t service_ = 0;
  int looks_ = 0;

  std::vector<perception::DetectedPerson> line_;  // in line ahead of the robot, from the head
  social::LineResult last_;                       // the last line found
  Pose2 goal_;                                    // current motion goal
  double approach_began_ = -1.0;  // [s] when the approach whose extra time is measured began
  double approach_extra_s_ = 0;   // [s] the approach's time for its distance
  Eigen::Vector2d look_at_ = Eigen::Vector2d::Zero();

  // In line: where the people ahead stood when the robot joined, from the head (the route the
  // robot follows, §3.2 curved lines); the point of service is route_[0].
  std::vector<Pose2> route_;
  bool backing_up_ = false;
  // The person ahead as last detected, and since when they have been still.
  std::optional<Pose2> front_;
  Pose2 still_at_;  // where the person ahead was when they last moved
  double still_since_ = 0;
  bool asked_front_ = false;
  size_t ask_index_ = 0;         // route_ index of the person asked
  bool followed_laser_ = false;  // in line, the last person the laser saw ahead was on the route
  std::optional<int> server_;
  double server_closest_m_ = 0;     // [m] nearest the robot came to the server's place so far
  double server_closer_since_ = 0;  // [s] when it last came 2 cm closer
};

}  // namespace stand_in_line::behavior
