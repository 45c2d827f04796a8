#include "stand_in_line/robot/errand.h"

#include <cmath>
#include <string>
#include <utility>

#include "stand_in_line/common/format.h"

namespace stand_in_line::robot {

using behavior::CoffeeState;

Errand::Errand(Kind kind, const RobotConfig& config, behavior::StandInLineTask task,
               const navigation::OccupancyMap* map)
    : kind_(kind),
      task_(std::move(task)),
      sensing_timeout_s_(config.loop.sensing_timeout_s),
      localize_beyond_m_(config.loop.localize_beyond_m) {
  if (map != nullptr && config.loop.plan_short_goals) {
    router_.emplace(*map, config.navigation.planner.robot_radius_m, config.loop.direct_goal_max_m,
                    config.loop.handover_m);
  }
  behavior::StandInLine line(config.line, social::LineModel(config.space, config.line_model),
                             task_);
  if (kind_ == Kind::kCoffee) {
    coffee_.emplace(config.coffee, std::move(line));
  } else {
    line_.emplace(std::move(line));
  }
}

namespace {

// The states whose goals may be planned: all but taking the head. Its goal is the point of
// service, the one spot people step onto: a planner moves a goal a person stands on to the
// nearest free cell, which may lie beyond them, towards the servers, where the line behaviour
// then has no way back behind them; driven directly the robot stops behind whoever took the
// head and re-plans behind them. Measured on the 100 generated line scenarios:
// keeping every goal at the line direct (take the head, enter, go to a server) cost 5 more
// collisions and 4 more line cuts, as entering behind someone who took the head first was no
// longer planned round them.
bool RoutedState(behavior::LineState s) { return s != behavior::LineState::kTakeHead; }

}  // namespace

bool Errand::AtLine() const { return !coffee_ || behavior::AtLine(coffee_->state()); }

bool Errand::HoldsLocalization(const Pose2& robot) const {
  if (!AtLine()) return false;
  // The coffee errand's legs bring the robot to the counter localized; its line part is short and
  // among people from its start.
  if (coffee_) return true;
  const behavior::LineState s = Line().state();
  if (s != behavior::LineState::kChooseLine && s != behavior::LineState::kApproach) return true;
  for (const behavior::ServicePoint& p : task_.services) {
    if (std::hypot(p.point.x() - robot.x, p.point.y() - robot.y) <= localize_beyond_m_) return true;
  }
  return false;
}

behavior::CoffeeCamera Errand::Camera() const {
  return coffee_ ? behavior::CameraFor(coffee_->state()) : behavior::CoffeeCamera::kStereo;
}

const behavior::StandInLine& Errand::Line() const { return coffee_ ? coffee_->line() : *line_; }

void Errand::SetLineModel(const social::LineModel& model) {
  if (coffee_) {
    coffee_->SetLineModel(model);
  } else {
    line_->SetLineModel(model);
  }
}

ErrandDecision Errand::StepUnsensed(double time, const std::string& missing,
                                    const std::string& hint) {
  ResumeHeldClock(time);  // a pose lost while detections are away: the clock runs from here
  if (!unsensed_since_) unsensed_since_ = time;
  const bool timed_out = coffee_ ? coffee_->TimeOut(time, missing) : line_->TimeOut(time, missing);
  ErrandDecision d = Stopped(missing);
  if (timed_out) {
    d.reason = coffee_ ? coffee_->reason() : line_->reason();
    d.failed = true;
  } else {
    EndIfLostTooLong(time - *unsensed_since_, missing, hint, &d);
  }
  return d;
}

bool Errand::WaitsForDetection() const {
  return coffee_ ? coffee_->WaitsForDetection() : line_->WaitsForDetection();
}

ErrandDecision Errand::StepWithoutDetections(double time, const std::string& missing,
                                             const std::string& hint) {
  if (!held_since_) held_since_ = time;
  ErrandDecision d = Stopped(missing);
  EndIfLostTooLong(time - *held_since_, missing, hint, &d);
  return d;
}

void Errand::ResumeHeldClock(double time) {
  if (!held_since_) return;
  const double held = time - *held_since_;
  if (coffee_) {
    coffee_->Postpone(held);
  } else {
    line_->Postpone(held);
  }
  held_since_.reset();
}

ErrandDecision Errand::Stopped(const std::string& missing) const {
  ErrandDecision d;
  d.velocity = Velocity{};  // no sensing, no motion
  if (coffee_) {
    const CoffeeState cs = coffee_->state();
    d.state = behavior::ToString(cs);
    d.coffee_state = cs;
    if (cs == CoffeeState::kStandInLine) {
      d.state += std::string("/") + behavior::ToString(coffee_->line().state());
      d.line_state = coffee_->line().state();
    }
    d.table_step = behavior::TableStep(cs, d.line_state);
  } else {
    d.state = behavior::ToString(line_->state());
    d.line_state = line_->state();
  }
  d.why = missing;
  d.reason = missing;
  return d;
}

void Errand::EndIfLostTooLong(double lost_for, const std::string& missing, const std::string& hint,
                              ErrandDecision* d) {
  if (!lost_ && lost_for < sensing_timeout_s_) return;
  if (!lost_) {
    lost_ = missing + " for " + FormatFixed(sensing_timeout_s_, 0) + " s" +
            (hint.empty() ? "" : ": " + hint);
  }
  d->reason = *lost_;
  d->failed = true;
}

ErrandDecision Errand::Step(const ErrandInput& in) {
  unsensed_since_.reset();
  ResumeHeldClock(in.sensing.time);
  if (lost_) {  // ended for lack of sensing: stays ended
    ErrandDecision d = StepUnsensed(in.sensing.time, *lost_);
    d.why = d.reason = *lost_;
    return d;
  }
  ErrandDecision d = Decide(in);
  // The line task's goals only: the coffee errand's legs bring it to the counter, and routing its
  // short line goals was measured worse (8 of the first 40 generated errands against 10).
  if (router_ && line_ && d.goal && !d.leg && !d.velocity && d.line_state &&
      RoutedState(*d.line_state)) {
    d.leg =
        router_->Planned(in.sensing.robot, *d.goal, in.navigation_arrived, in.navigation_failed);
  }
  return d;
}

ErrandDecision Errand::Decide(const ErrandInput& in) {
  ErrandDecision d;
  if (line_) {
    behavior::StandInLineOutput out = line_->Step(in.sensing);
    d.goal = out.goal;
    d.velocity = out.velocity;
    d.pan_tilt = out.pan_tilt;
    d.speech = std::move(out.speech);
    d.state = out.state_name;
    d.why = out.reason;
    d.reason = out.reason;
    d.in_line = behavior::InLineState(out.state);
    d.place = d.in_line ? static_cast<int>(line_->line().size()) : -1;
    d.done = out.done;
    d.failed = out.failed;
    d.service = out.service;
    d.server = out.server;
    d.line_state = out.state;
    return d;
  }
  behavior::CoffeeTaskInput cin;
  cin.sensing = in.sensing;
  if (!AtLine()) {  // perception serves the line: no people on the legs
    cin.sensing.people.clear();
    cin.sensing.fresh_detection = false;
  }
  cin.order = in.order;
  cin.navigation_arrived = in.navigation_arrived;
  cin.navigation_failed = in.navigation_failed;
  cin.navigation_failure = in.navigation_failure;
  cin.speech_done = in.speech_done;
  cin.camera = in.camera;
  behavior::CoffeeTaskOutput out = coffee_->Step(cin);
  const CoffeeState cs = out.state;
  d.goal = out.goal;
  d.velocity = out.velocity;
  d.pan_tilt = out.pan_tilt;
  d.speech = std::move(out.speech);
  d.leg = cs == CoffeeState::kNavigateToCounter || cs == CoffeeState::kNavigateBack;
  d.state = out.state_name;
  d.why = out.reason;
  d.reason = out.reason;
  d.done = out.done;
  d.failed = out.failed;
  d.coffee_state = cs;
  const bool served =
      cs == CoffeeState::kPlaceOrder || cs == CoffeeState::kWaitForCup || cs == CoffeeState::kThank;
  if (out.line) {
    d.state += "/" + out.line->state_name;
    d.service = out.line->service;
    d.line_state = out.line->state;
    if (cs == CoffeeState::kStandInLine) {
      d.server = out.line->server;
      d.why = out.line->reason;
      if (behavior::InLineState(out.line->state)) {
        d.in_line = true;
        d.place = static_cast<int>(coffee_->line().line().size());
      }
    }
  }
  if (served) {
    d.in_line = true;
    d.place = 0;
  }
  d.table_step = behavior::TableStep(cs, d.line_state);
  return d;
}

}  // namespace stand_in_line::robot
