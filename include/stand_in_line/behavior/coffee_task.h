#pragma once

// The coffee errand of Table 2 (paper §4), as one state machine on top of StandInLine:
//
//   WaitForOrder ─► NavigateToCounter ─► StandInLine ─► PlaceOrder ─► WaitForCup ─► Thank
//                                                     ─► NavigateBack ─► Announce ─► Done
//
// Every state but WaitForOrder has a time-out; any failure ends in Failed with a reason naming
// the state. No clock and no ROS: the caller hands in time, sensing and the events of the
// navigation and speech modules, and carries out the requests.

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "stand_in_line/behavior/cup_detector.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/common/options.h"
#include "stand_in_line/social/personal_space.h"

namespace stand_in_line::behavior {

struct CoffeeTimeouts {
  // [s] per state (chosen: navigation across a building floor at 20 cm/s, §5, takes minutes;
  // speech takes seconds; an attendant takes a minute or two to pour a coffee).
  double navigate_to_counter_s = 600;
  double stand_in_line_s = 1800;
  double place_order_s = 30;
  double wait_for_cup_s = 240;
  double thank_s = 30;
  double navigate_back_s = 600;
  double announce_s = 30;

  static CoffeeTimeouts Load(OptionReader& reader);
  void Validate() const;
};

struct CoffeeTaskOptions {
  std::string order_text = "Hello. One cup of coffee, please.";
  std::string thank_text = "Thank you. Please put it on my tab.";  // §4: "on its tab"
  std::string announce_text = "I am back with your coffee.";
  // [rad] camera tilt that views the cup holder on the robot's front. The holder of
  // urdf/xavier.urdf lies ~63 deg below the cameras, beyond the pan-tilt unit's 47 deg (0.82 rad)
  // limit; at that limit the holder sits in the lower part of the 62 deg vertical field of view.
  double cup_tilt_rad = -0.82;
  // [s] wait after the tilt request before taking the reference image (a pan/tilt unit moves
  // ~1 rad/s; 1.5 s leaves it time to stop).
  double tilt_settle_s = 1.5;
  CupDetectorOptions cup_detector;
  CoffeeTimeouts timeouts;

  // Keys as the member names; `cup_detector` and `timeouts` are sections.
  static CoffeeTaskOptions Load(OptionReader& reader);
  void Validate() const;
};

struct Order {
  Pose2 user;  // map frame: where the order was given; the robot brings the cup here
  std::string item = "coffee";
};

struct CoffeeTaskInput {
  StandInLineInput sensing;         // time [s], robot pose, people, range readings, answer, servers
  std::optional<Order> order;       // an order arrived this cycle (used in WaitForOrder)
  bool navigation_arrived = false;  // the navigation goal has been reached
  bool navigation_failed = false;   // navigation gave up on the goal
  std::string navigation_failure;   // why, when known (ends the failure's reason)
  bool speech_done = false;         // the last speech request has been spoken
  cv::Mat camera;                   // a camera frame this cycle (empty = none)
};

enum class CoffeeState {
  kWaitForOrder,
  kNavigateToCounter,
  kStandInLine,
  kPlaceOrder,
  kWaitForCup,
  kThank,
  kNavigateBack,
  kAnnounce,
  kDone,
  kFailed,
};
const char* ToString(CoffeeState state);

// The errand is at the line (standing in line, ordering, waiting for the cup, thanking): the
// robot perceives people and dead-reckons (the laser sees legs, not the map).
bool AtLine(CoffeeState state);

// The camera the errand looks through in each state (paper Figure 12): the stereo pair while it
// stands in line (the stereo module's people), the cup holder while it waits for the cup, and
// none while it orders, thanks or drives (nothing looks at the frames then). The headless trials
// and the ROS coffee task both render or enable only this camera.
enum class CoffeeCamera { kNone, kStereo, kCupHolder };
CoffeeCamera CameraFor(CoffeeState state);

// Table 2's step (1-8) of a state (and of the line behaviour's state while standing in line):
// 1 wait for the order, 2 navigate to the counter, 3 find the end of the line, 4 enter it, 5 in
// line, 6 order, 7 wait for the cup and thank, 8 navigate back and announce; 0 once failed.
int TableStep(CoffeeState state, std::optional<LineState> line);

struct CoffeeTaskOutput {
  std::optional<Pose2> goal;         // motion / navigation goal, map frame
  std::optional<Velocity> velocity;  // direct velocity command (in line)
  std::optional<PanTilt> pan_tilt;
  std::optional<std::string> speech;  // say this (once)
  CoffeeState state = CoffeeState::kWaitForOrder;
  std::string state_name;
  std::string reason;
  bool done = false;
  bool failed = false;
  std::optional<StandInLineOutput> line;  // the stand-in-line step, while in line
  double cup_changed_fraction = 0;        // the last frame's changed fraction, waiting for the cup
};

class CoffeeTask {
 public:
  // Throws OptionError on bad options.
  CoffeeTask(CoffeeTaskOptions options, StandInLine line);

  CoffeeTaskOutput Step(const CoffeeTaskInput& in);
  // A cycle without sensing at `time` [s]: the current state's time-out (and, while standing in
  // line, the line behaviour's) still runs; when one has expired the errand fails, its reason
  // naming the state, the time-out and `cause`. Returns true then.
  bool TimeOut(double time, const std::string& cause);
  // Holds the current state's clock (and, standing in line, the line behaviour's) for `seconds`
  // (StandInLine::Postpone).
  void Postpone(double seconds);
  // Standing in line, in a state that waits for a fresh detection (StandInLine::WaitsForDetection).
  bool WaitsForDetection() const {
    return state_ == CoffeeState::kStandInLine && line_.WaitsForDetection();
  }

  CoffeeState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  const StandInLine& line() const { return line_; }
  void SetLineModel(social::LineModel model) { line_.SetLineModel(std::move(model)); }

 private:
  using Handler = void (CoffeeTask::*)(const CoffeeTaskInput&, CoffeeTaskOutput*);

  void WaitForOrder(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void NavigateToCounter(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void StandInLineStep(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void PlaceOrder(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void WaitForCup(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void Thank(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void NavigateBack(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void Announce(const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  void Finished(const CoffeeTaskInput& in, CoffeeTaskOutput* out);

  static Handler HandlerOf(CoffeeState state);
  double TimeoutOf(CoffeeState state) const;
  void Enter(CoffeeState state, double time, std::string reason);
  // Says `text` once on entering the state; true once it has been spoken.
  bool Say(const std::string& text, const CoffeeTaskInput& in, CoffeeTaskOutput* out);
  // Sends `goal` to navigation; true once it reports arrival (a failure fails the task).
  bool Navigate(const Pose2& goal, const char* what, const CoffeeTaskInput& in,
                CoffeeTaskOutput* out);

  CoffeeTaskOptions options_;
  StandInLine line_;
  CupDetector cup_;
  CoffeeState state_ = CoffeeState::kWaitForOrder;
  std::string reason_ = "waiting for an order";
  double entered_ = 0;
  bool started_ = false;
  bool requested_ = false;  // this state's speech / goal has been sent
  Order order_;
};

}  // namespace stand_in_line::behavior
