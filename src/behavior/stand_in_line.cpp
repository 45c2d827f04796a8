#include "stand_in_line/behavior/stand_in_line.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "stand_in_line/common/format.h"

namespace stand_in_line::behavior {
namespace {
constexpr const char* kSection = "stand_in_line";
constexpr const char* kTimeouts = "stand_in_line.timeouts";

Eigen::Vector2d Xy(const perception::DetectedPerson& p) { return {p.x, p.y}; }
Eigen::Vector2d Unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

std::string Fmt(double v, int digits = 2) { return FormatFixed(v, digits); }
std::string At(const Eigen::Vector2d& p) { return "(" + Fmt(p.x()) + ", " + Fmt(p.y()) + ")"; }

void RequireFinitePositive(double v, const char* section, const char* key) {
  RequireOption(std::isfinite(v) && v > 0, section, key, "must be finite and > 0", v);
}
}  // namespace

// --- options -----------------------------------------------------------------------------------

StandInLineTimeouts StandInLineTimeouts::Load(OptionReader& reader) {
  StandInLineTimeouts t;
  reader.Get("choose_line_s", &t.choose_line_s);
  reader.Get("approach_s", &t.approach_s);
  reader.Get("approach_s_per_m", &t.approach_s_per_m);
  reader.Get("look_s", &t.look_s);
  reader.Get("move_s", &t.move_s);
  reader.Get("enter_s", &t.enter_s);
  reader.Get("in_line_s", &t.in_line_s);
  reader.Get("ask_s", &t.ask_s);
  reader.Get("pass_s", &t.pass_s);
  reader.Get("wait_for_server_s", &t.wait_for_server_s);
  reader.Get("go_to_server_s", &t.go_to_server_s);
  reader.Finish();
  t.Validate();
  return t;
}

void StandInLineTimeouts::Validate() const {
  RequireFinitePositive(choose_line_s, kTimeouts, "choose_line_s");
  RequireFinitePositive(approach_s, kTimeouts, "approach_s");
  RequireInRange(approach_s_per_m, 0.0, 600.0, kTimeouts, "approach_s_per_m");
  RequireFinitePositive(look_s, kTimeouts, "look_s");
  RequireFinitePositive(move_s, kTimeouts, "move_s");
  RequireFinitePositive(enter_s, kTimeouts, "enter_s");
  RequireFinitePositive(in_line_s, kTimeouts, "in_line_s");
  RequireFinitePositive(ask_s, kTimeouts, "ask_s");
  RequireFinitePositive(pass_s, kTimeouts, "pass_s");
  RequireFinitePositive(wait_for_server_s, kTimeouts, "wait_for_server_s");
  RequireFinitePositive(go_to_server_s, kTimeouts, "go_to_server_s");
}

StandInLineOptions StandInLineOptions::Load(OptionReader& reader) {
  StandInLineOptions o;
  reader.Get("look_distance_m", &o.look_distance_m);
  reader.Get("max_speed_mps", &o.max_speed_mps);
  reader.Get("max_turn_rate_radps", &o.max_turn_rate_radps);
  reader.Get("goal_tolerance_m", &o.goal_tolerance_m);
  reader.Get("goal_tolerance_rad", &o.goal_tolerance_rad);
  reader.Get("server_reach_m", &o.server_reach_m);
  reader.Get("server_settle_s", &o.server_settle_s);
  reader.Get("same_person_m", &o.same_person_m);
  reader.Get("flip_rad", &o.flip_rad);
  reader.Get("max_looks", &o.max_looks);
  reader.Get("person_center_offset_m", &o.person_center_offset_m);
  reader.Get("spacing_deadband_m", &o.spacing_deadband_m);
  reader.Get("follow_gain", &o.follow_gain);
  reader.Get("turn_gain", &o.turn_gain);
  reader.Get("waypoint_reached_m", &o.waypoint_reached_m);
  reader.Get("laser_follow_m", &o.laser_follow_m);
  reader.Get("laser_follow_drift_rad", &o.laser_follow_drift_rad);
  reader.Get("route_lookahead_m", &o.route_lookahead_m);
  reader.Get("counter_stop_distance_m", &o.counter_stop_distance_m);
  reader.Get("head_reached_m", &o.head_reached_m);
  reader.Get("still_time_s", &o.still_time_s);
  reader.Get("still_motion_m", &o.still_motion_m);
  reader.Get("off_axis_m", &o.off_axis_m);
  reader.Get("ask_text", &o.ask_text);
  reader.Get("pan_limit_rad", &o.pan_limit_rad);
  auto front = reader.Child("front");
  o.front = FrontOptions::Load(front);
  auto timeouts = reader.Child("timeouts");
  o.timeouts = StandInLineTimeouts::Load(timeouts);
  reader.Finish();
  o.Validate();
  return o;
}

void StandInLineOptions::Validate() const {
  RequireInRange(look_distance_m, 0.3, 5.0, kSection, "look_distance_m");
  RequireInRange(max_speed_mps, 0.01, 2.0, kSection, "max_speed_mps");
  RequireInRange(max_turn_rate_radps, 0.01, 5.0, kSection, "max_turn_rate_radps");
  RequireInRange(goal_tolerance_m, 0.01, 1.0, kSection, "goal_tolerance_m");
  RequireInRange(goal_tolerance_rad, 0.01, M_PI, kSection, "goal_tolerance_rad");
  RequireInRange(server_reach_m, goal_tolerance_m, 1.0, kSection, "server_reach_m");
  RequireInRange(server_settle_s, 0.5, 60.0, kSection, "server_settle_s");
  RequireInRange(same_person_m, 0.01, 2.0, kSection, "same_person_m");
  RequireInRange(flip_rad, 0.5, M_PI, kSection, "flip_rad");
  RequireInRange(max_looks, 1, 1000, kSection, "max_looks");
  RequireInRange(person_center_offset_m, 0.0, 1.0, kSection, "person_center_offset_m");
  RequireInRange(spacing_deadband_m, 0.0, 1.0, kSection, "spacing_deadband_m");
  RequireInRange(follow_gain, 0.01, 100.0, kSection, "follow_gain");
  RequireInRange(turn_gain, 0.01, 100.0, kSection, "turn_gain");
  RequireInRange(waypoint_reached_m, 0.01, 2.0, kSection, "waypoint_reached_m");
  RequireInRange(laser_follow_m, 0.0, 5.0, kSection, "laser_follow_m");
  RequireInRange(laser_follow_drift_rad, 0.0, 1.2, kSection, "laser_follow_drift_rad");
  RequireInRange(route_lookahead_m, 0.0, 5.0, kSection, "route_lookahead_m");
  RequireInRange(counter_stop_distance_m, 0.05, 3.0, kSection, "counter_stop_distance_m");
  RequireInRange(head_reached_m, 0.01, 2.0, kSection, "head_reached_m");
  RequireFinitePositive(still_time_s, kSection, "still_time_s");
  RequireInRange(still_motion_m, 0.0, 2.0, kSection, "still_motion_m");
  RequireInRange(off_axis_m, 0.0, 5.0, kSection, "off_axis_m");
  RequireOption(!ask_text.empty(), kSection, "ask_text", "must not be empty", 0);
  RequireInRange(pan_limit_rad, 0.0, M_PI, kSection, "pan_limit_rad");
  front.Validate();
  timeouts.Validate();
}

void StandInLineTask::Validate() const {
  if (services.empty()) throw std::invalid_argument("stand-in-line task: no point of service");
  for (size_t i = 0; i < services.size(); ++i) {
    const auto& s = services[i];
    const std::string who = "stand-in-line task: service " + std::to_string(i) + ": ";
    if (!s.point.allFinite() || !std::isfinite(s.direction)) {
      throw std::invalid_argument(who + "point and direction must be finite");
    }
    if (s.side != 1 && s.side != -1) throw std::invalid_argument(who + "side must be +1 or -1");
    if (!(s.mean_service_s > 0) || !std::isfinite(s.mean_service_s)) {
      throw std::invalid_argument(who + "mean_service_s must be finite and > 0");
    }
    for (const auto& server : s.servers) {
      if (!std::isfinite(server.x) || !std::isfinite(server.y) || !std::isfinite(server.yaw)) {
        throw std::invalid_argument(who + "server poses must be finite");
      }
    }
  }
}

const char* ToString(LineState state) {
  switch (state) {
    case LineState::kChooseLine:
      return "choose_line";
    case LineState::kApproach:
      return "approach";
    case LineState::kLook:
      return "look";
    case LineState::kMoveDownLine:
      return "move_down_line";
    case LineState::kTakeHead:
      return "take_head";
    case LineState::kEnterLine:
      return "enter_line";
    case LineState::kInLine:
      return "in_line";
    case LineState::kAskInLine:
      return "ask_in_line";
    case LineState::kPass:
      return "pass";
    case LineState::kWaitForServer:
      return "wait_for_server";
    case LineState::kGoToServer:
      return "go_to_server";
    case LineState::kDone:
      return "done";
    case LineState::kFailed:
      return "failed";
  }
  return "?";
}

bool InLineState(LineState state) {
  return state == LineState::kInLine || state == LineState::kAskInLine ||
         state == LineState::kPass || state == LineState::kWaitForServer ||
         state == LineState::kGoToServer || state == LineState::kDone;
}

// --- the machine -------------------------------------------------------------------------------

StandInLine::StandInLine(StandInLineOptions options, social::LineModel model, StandInLineTask task)
    : options_(std::move(options)), model_(std::move(model)), task_(std::move(task)) {
  options_.Validate();
  task_.Validate();
  state_ = task_.services.size() > 1 ? LineState::kChooseLine : LineState::kApproach;
  reason_ = task_.services.size() > 1 ? "several lines: choosing the shortest expected wait"
                                      : "going to view the line";
  look_at_ = service().point;
}

StandInLine::Handler StandInLine::HandlerOf(LineState state) {
  switch (state) {
    case LineState::kChooseLine:
      return &StandInLine::ChooseLine;
    case LineState::kApproach:
      return &StandInLine::Approach;
    case LineState::kLook:
      return &StandInLine::Look;
    case LineState::kMoveDownLine:
      return &StandInLine::MoveDownLine;
    case LineState::kTakeHead:
      return &StandInLine::TakeHead;
    case LineState::kEnterLine:
      return &StandInLine::EnterLine;
    case LineState::kInLine:
      return &StandInLine::InLine;
    case LineState::kAskInLine:
      return &StandInLine::AskInLine;
    case LineState::kPass:
      return &StandInLine::Pass;
    case LineState::kWaitForServer:
      return &StandInLine::WaitForServer;
    case LineState::kGoToServer:
      return &StandInLine::GoToServer;
    case LineState::kDone:
    case LineState::kFailed:
      break;
  }
  return &StandInLine::Finished;
}

double StandInLine::TimeoutOf(LineState state) const {
  const auto& t = options_.timeouts;
  switch (state) {
    case LineState::kChooseLine:
      return t.choose_line_s;
    case LineState::kApproach:
      return t.approach_s + approach_extra_s_;
    case LineState::kLook:
      return t.look_s;
    case LineState::kMoveDownLine:
      return t.move_s;
    case LineState::kTakeHead:
    case LineState::kEnterLine:
      return t.enter_s;
    case LineState::kInLine:
      return t.in_line_s;
    case LineState::kPass:
      return t.pass_s;
    case LineState::kWaitForServer:
      return t.wait_for_server_s;
    case LineState::kGoToServer:
      return t.go_to_server_s;
    case LineState::kAskInLine:  // no answer is "yes" (AskInLine), not a failure
    case LineState::kDone:
    case LineState::kFailed:
      break;
  }
  return 0;
}

StandInLineOutput StandInLine::Step(const StandInLineInput& in) {
  if (!started_) {
    started_ = true;
    entered_ = in.time;
  }
  StandInLineOutput out;
  if (state_ == LineState::kApproach && entered_ != approach_began_) {
    approach_began_ = entered_;
    const Pose2 view = ApproachPose();
    approach_extra_s_ =
        options_.timeouts.approach_s_per_m * std::hypot(view.x - in.robot.x, view.y - in.robot.y);
  }
  const double limit = TimeoutOf(state_);
  if (limit > 0 && in.time - entered_ > limit) {
    Fail(in.time, std::string(ToString(state_)) + ": time-out after " + Fmt(limit, 0) +
                      " s (while: " + reason_ + ")");
  } else {
    (this->*HandlerOf(state_))(in, &out);
  }
  if (state_ == LineState::kDone || state_ == LineState::kFailed) {
    out.goal.reset();
    Stop(&out);
  }
  out.state = state_;
  out.state_name = ToString(state_);
  out.reason = reason_;
  out.done = state_ == LineState::kDone;
  out.failed = state_ == LineState::kFailed;
  out.service = static_cast<int>(service_);
  out.server = server_;
  return out;
}

bool StandInLine::TimeOut(double time, const std::string& cause) {
  if (!started_) {
    started_ = true;
    entered_ = time;
  }
  const double limit = TimeoutOf(state_);
  if (!(limit > 0 && time - entered_ > limit)) return false;
  Fail(time, std::string(ToString(state_)) + ": time-out after " + Fmt(limit, 0) +
                 " s (while: " + cause + ")");
  return true;
}

void StandInLine::Postpone(double seconds) {
  if (seconds > 0) entered_ += seconds;
}

bool StandInLine::WaitsForDetection() const {
  return state_ == LineState::kChooseLine || state_ == LineState::kLook;
}

void StandInLine::Enter(LineState state, double time, std::string reason) {
  state_ = state;
  entered_ = time;
  reason_ = std::move(reason);
}

void StandInLine::Fail(double time, const std::string& reason) {
  Enter(LineState::kFailed, time, reason);
}

// --- states ------------------------------------------------------------------------------------

void StandInLine::ChooseLine(const StandInLineInput& in, StandInLineOutput* out) {
  Stop(out);
  Eigen::Vector2d middle = Eigen::Vector2d::Zero();
  for (const auto& s : task_.services) middle += s.point;
  LookAt(middle / static_cast<double>(task_.services.size()), in.robot, out);
  if (!in.fresh_detection || in.detection_time < entered_) return;
  size_t best = 0;
  double best_wait = std::numeric_limits<double>::infinity();
  std::string waits;
  for (size_t i = 0; i < task_.services.size(); ++i) {
    const auto& s = task_.services[i];
    const auto found = model_.Find(in.people, {s.point, s.direction});
    const double wait = static_cast<double>(found.line.size()) * s.mean_service_s;
    waits += (i ? ", " : "") + std::string("service ") + std::to_string(i) + ": " +
             std::to_string(found.line.size()) + " x " + Fmt(s.mean_service_s, 0) + " s";
    if (wait < best_wait) {
      best_wait = wait;
      best = i;
    }
  }
  service_ = best;
  look_at_ = service().point;
  Enter(LineState::kApproach, in.time,
        "chose service " + std::to_string(best) + " (shortest expected wait " + Fmt(best_wait, 0) +
            " s; " + waits + ")");
}

void StandInLine::Approach(const StandInLineInput& in, StandInLineOutput* out) {
  GoTo(ApproachPose(), in, out);
  LookAt(service().point, in.robot, out);
  if (Reached(ApproachPose(), in.robot)) {
    Enter(LineState::kLook, in.time,
          "at " + Fmt(options_.look_distance_m) + " m from the point of service, looking");
  }
}

void StandInLine::Look(const StandInLineInput& in, StandInLineOutput* out) {
  Stop(out);
  LookAt(look_at_, in.robot, out);
  if (!in.fresh_detection || in.detection_time < entered_) return;
  if (!Reobserve(in)) {
    if (line_.empty()) {
      goal_ = {service().point.x(), service().point.y(), WrapAngle(service().direction + M_PI)};
      look_at_ = service().point;
      Enter(LineState::kTakeHead, in.time,
            "nobody at the point of service: moving forward to be the head of the line");
    } else {
      goal_ = last_.join;
      look_at_ = Xy(last_.join);
      Enter(LineState::kEnterLine, in.time,
            "nobody new behind the end at " + At(Xy(line_.back())) + " (" +
                std::to_string(line_.size()) + " in line): entering at " + At(Xy(goal_)));
    }
    return;
  }
  if (++looks_ > options_.max_looks) {
    Fail(in.time, "the line goes on beyond " + std::to_string(options_.max_looks) + " looks");
    return;
  }
  goal_ = ViewPoseAcross(last_.join, last_.direction);
  look_at_ = Xy(last_.join);
  Enter(LineState::kMoveDownLine, in.time,
        std::to_string(line_.size()) + " in line, end at " + At(Xy(line_.back())) +
            ": moving down the line to view " + At(look_at_));
}

void StandInLine::MoveDownLine(const StandInLineInput& in, StandInLineOutput* out) {
  GoTo(goal_, in, out);
  LookAt(look_at_, in.robot, out);
  if (Reached(goal_, in.robot)) {
    Enter(LineState::kLook, in.time, "looking for the next person at " + At(look_at_));
  }
}

void StandInLine::TakeHead(const StandInLineInput& in, StandInLineOutput* out) {
  GoTo(goal_, in, out);
  LookAt(look_at_, in.robot, out);
  if (ReplanBehindNewEnd(in, "someone took the head first (at ")) return;
  if (Reached(goal_, in.robot)) AtHead(in.time, "nobody was at the point of service");
}

void StandInLine::EnterLine(const StandInLineInput& in, StandInLineOutput* out) {
  GoTo(goal_, in, out);
  LookAt(look_at_, in.robot, out);
  // Keep watching while moving into place (§5): whoever joins first is the new end.
  if (ReplanBehindNewEnd(in, "someone joined first (new end at ")) return;
  if (Reached(goal_, in.robot)) {
    StartInLine(in.time,
                line_.empty() ? std::string("in line") : "in line behind " + At(Xy(line_.back())));
  }
}

void StandInLine::InLine(const StandInLineInput& in, StandInLineOutput* out) {
  out->pan_tilt = PanTilt{};
  // Route points the robot reaches were left by the people who moved up. Steering by the laser,
  // the robot may pass one wider than waypoint_reached_m (its pose drifts, the people do not):
  // a point is passed too once the robot is nearer the next one than the point itself is.
  while (route_.size() > 1) {
    const Eigen::Vector2d back = Xy(route_.back()), next = Xy(route_[route_.size() - 2]);
    const double to_back = (back - Xy(in.robot)).norm();
    const bool passed = (next - Xy(in.robot)).norm() < (next - back).norm() - 0.05;
    if (to_back >= options_.waypoint_reached_m && !passed) break;
    route_.pop_back();
    if (!line_.empty()) line_.pop_back();
  }
  UpdateFront(in);
  const FrontObservation front = ObserveFront(in.ranges, options_.front);
  // A line feeding several servers has no counter at its head (a "wait here" spot): a counter
  // seen ahead is the servers' one beyond it, and the head is the point of service itself.
  const bool counter_at_head = service().servers.empty();
  if (counter_at_head && front.kind == FrontKind::kCounter &&
      front.range <= options_.counter_stop_distance_m) {
    Stop(out);
    AtHead(in.time, "at the head: the laser sees a smooth surface (counter) " + Fmt(front.range) +
                        " m ahead, residual " + Fmt(front.residual, 4) + " m");
    return;
  }
  if (route_.size() == 1) {  // only the point of service is left ahead
    const Eigen::Vector2d from_point = Xy(in.robot) - service().point;
    const bool at_point = from_point.norm() <= options_.head_reached_m;
    if (at_point && front.kind == FrontKind::kNothing) {
      Stop(out);
      AtHead(in.time, "at the head: nobody in front at the point of service");
      return;
    }
    // At a post that feeds servers nobody beyond the post is in line: the one ahead who walks
    // on is going to a server, and following them would take the robot to the tills, where it
    // is no longer at the head. Within head_reached_m of the post, or past it along the line,
    // it is the head.
    const Eigen::Vector2d along(std::cos(service().direction), std::sin(service().direction));
    if (!counter_at_head && (at_point || from_point.dot(along) <= 0)) {
      Stop(out);
      AtHead(in.time, "at the head: at the post (" + Fmt(from_point.norm()) +
                          " m from the point of service)");
      return;
    }
  }
  if (MaybeAsk(in, out)) return;
  double v = FollowSpeed(front, in.robot);
  // Turn towards the route before moving up along it (a sharp bend, or after a pass).
  if (front.kind == FrontKind::kPerson && front.bearing) {
    followed_laser_ = PersonAheadOnRoute(in.robot, front);
  }
  const double error = HeadingError(in.robot, &front);
  if (v > 0 && std::abs(error) > 0.6) v = 0;
  out->velocity = Velocity{v, TurnRate(error)};
}

void StandInLine::AskInLine(const StandInLineInput& in, StandInLineOutput* out) {
  Stop(out);
  const bool no_answer = in.time - entered_ > options_.timeouts.ask_s;
  if (in.answer == Answer::kYes || (no_answer && in.answer == Answer::kNone)) {
    asked_front_ = true;
    still_since_ = in.time;
    Enter(LineState::kInLine, in.time,
          no_answer ? "no answer: assuming they are in line, staying behind"
                    : "they are in line: staying behind");
    return;
  }
  if (in.answer != Answer::kNo) return;
  // Pass them: stand behind the one ahead of them (or at the head).
  const size_t k = ask_index_ - 1;
  const Pose2 passed = route_[ask_index_];
  followed_laser_ = false;  // the route bends round the one passed: follow it until someone is seen
  route_.erase(route_.begin() + static_cast<std::ptrdiff_t>(ask_index_));
  line_.erase(line_.begin() + static_cast<std::ptrdiff_t>(ask_index_ - 1));
  if (k == 0) {
    goal_ = {service().point.x(), service().point.y(), WrapAngle(service().direction + M_PI)};
  } else {
    const Eigen::Vector2d along = Xy(route_[k]) - Xy(route_[k - 1]);
    const double direction =
        along.norm() > 0.2 ? std::atan2(along.y(), along.x()) : service().direction;
    goal_ = model_.JoinBehind(route_[k], direction);
  }
  look_at_ = Xy(goal_);
  Enter(LineState::kPass, in.time,
        "the person at " + At(Xy(passed)) + " is not in line: passing them to " + At(Xy(goal_)));
}

void StandInLine::Pass(const StandInLineInput& in, StandInLineOutput* out) {
  GoTo(goal_, in, out);
  LookAt(look_at_, in.robot, out);
  if (Reached(goal_, in.robot)) {
    StartInLine(in.time, "passed; in line" +
                             (line_.empty() ? std::string() : " behind " + At(Xy(line_.back()))));
  }
}

void StandInLine::WaitForServer(const StandInLineInput& in, StandInLineOutput* out) {
  Stop(out);
  const auto& servers = service().servers;
  for (size_t i = 0; i < servers.size() && i < in.servers_free.size(); ++i) {
    if (!in.servers_free[i]) continue;
    server_ = static_cast<int>(i);
    goal_ = servers[i];
    server_closest_m_ = std::numeric_limits<double>::infinity();
    server_closer_since_ = in.time;
    Enter(LineState::kGoToServer, in.time,
          "server " + std::to_string(i) + " is free: going to " + At(Xy(goal_)));
    return;
  }
}

void StandInLine::GoToServer(const StandInLineInput& in, StandInLineOutput* out) {
  GoTo(goal_, in, out);
  LookAt(Xy(goal_), in.robot, out);
  if (Reached(goal_, in.robot)) {
    Enter(LineState::kDone, in.time, "at server " + std::to_string(*server_));
    return;
  }
  const double d = (Xy(goal_) - Xy(in.robot)).norm();
  if (d < server_closest_m_ - 0.02) {
    server_closest_m_ = d;
    server_closer_since_ = in.time;
  } else if (d > options_.goal_tolerance_m && d <= options_.server_reach_m &&
             in.time - server_closer_since_ >= options_.server_settle_s) {
    Enter(LineState::kDone, in.time,
          "at server " + std::to_string(*server_) + " (" + Fmt(d) + " m short, no closer for " +
              Fmt(in.time - server_closer_since_) + " s)");
  }
}

void StandInLine::Finished(const StandInLineInput& /*in*/, StandInLineOutput* out) { Stop(out); }

// --- in line -----------------------------------------------------------------------------------

void StandInLine::StartInLine(double time, const std::string& why) {
  route_.assign(1,
                {service().point.x(), service().point.y(), WrapAngle(service().direction + M_PI)});
  for (const auto& p : line_) route_.push_back(social::ToPose(p));
  backing_up_ = false;
  followed_laser_ = false;
  front_.reset();
  if (!line_.empty()) front_ = social::ToPose(line_.back());
  if (front_) still_at_ = *front_;
  still_since_ = time;
  asked_front_ = false;
  Enter(LineState::kInLine, time, why);
}

void StandInLine::UpdateFront(const StandInLineInput& in) {
  if (!in.fresh_detection) return;
  // The person ahead: the nearest detection within the camera's view ahead of the robot.
  const double reach = options_.front.max_range_m + options_.person_center_offset_m;
  std::optional<Pose2> nearest;
  for (const auto& p : in.people) {
    const Pose2 pose = social::ToPose(p);
    const double d = (Xy(pose) - Xy(in.robot)).norm();
    if (d > reach || std::abs(social::Bearing(in.robot, pose)) > M_PI / 6) continue;
    if (!nearest || d < (Xy(*nearest) - Xy(in.robot)).norm()) nearest = pose;
  }
  if (!nearest) return;
  if (!front_ || (Xy(*nearest) - Xy(*front_)).norm() > options_.same_person_m) {
    asked_front_ = false;  // someone else is ahead now
  }
  if (!front_ || (Xy(*nearest) - Xy(still_at_)).norm() > options_.still_motion_m) {
    still_at_ = *nearest;
    still_since_ = in.time;
  }
  front_ = nearest;
}

bool StandInLine::MaybeAsk(const StandInLineInput& in, StandInLineOutput* out) {
  if (!front_ || asked_front_ || in.time - still_since_ < options_.still_time_s) return false;
  // The still person is where the route says someone stood: find them on it.
  size_t index = 0;
  double best = options_.same_person_m;
  for (size_t j = 1; j < route_.size(); ++j) {
    const double d = (Xy(route_[j]) - Xy(*front_)).norm();
    if (d <= best) {
      best = d;
      index = j;
    }
  }
  if (index == 0) return false;
  const double offset = AxisOffset(index);
  if (offset < options_.off_axis_m) return false;
  ask_index_ = index;
  Stop(out);
  out->speech = options_.ask_text;
  Enter(LineState::kAskInLine, in.time,
        "the person ahead at " + At(Xy(*front_)) + " has not moved for " +
            Fmt(in.time - still_since_, 0) + " s and stands " + Fmt(offset) +
            " m off the line's axis: asking");
  return true;
}

double StandInLine::AxisOffset(size_t index) const {
  const Eigen::Vector2d q = Xy(route_[index - 1]);
  Eigen::Vector2d axis = Unit(service().direction);
  if (index >= 2) {
    const Eigen::Vector2d along = q - Xy(route_[index - 2]);
    if (along.norm() > 0.2) axis = along.normalized();
  }
  return std::abs(Cross(axis, Xy(route_[index]) - q));
}

double StandInLine::FollowSpeed(const FrontObservation& front, const Pose2& robot) {
  const double vmax = options_.max_speed_mps;
  const double gain = options_.follow_gain;
  if (front.kind == FrontKind::kNothing) {
    backing_up_ = false;
    return vmax;  // nobody within range ahead: move up along the line
  }
  if (front.kind == FrontKind::kCounter) {
    // Creep at a quarter of the top speed at least, so the stop distance is reached.
    return std::clamp(gain * (front.range - options_.counter_stop_distance_m), 0.25 * vmax, vmax);
  }
  const double centre = front.range + options_.person_center_offset_m;
  Pose2 ahead{robot.x + centre * std::cos(robot.yaw), robot.y + centre * std::sin(robot.yaw),
              front_ ? front_->yaw : robot.yaw};
  const double keep = KeepDistance(robot, ahead);
  if (centre < BackUpDistance(robot, ahead)) backing_up_ = true;
  if (backing_up_ && centre >= keep - options_.spacing_deadband_m) backing_up_ = false;
  if (backing_up_) return -std::min(vmax, gain * (keep - centre));
  if (centre > keep + options_.spacing_deadband_m) return std::min(vmax, gain * (centre - keep));
  return 0;
}

bool StandInLine::RestIsStraight() const {
  // [m] chosen: a person stands ~0.2 m off the axis without anyone calling the line bent.
  constexpr double kStraightM = 0.2;
  const Eigen::Vector2d head = Xy(route_.front()), end = Xy(route_.back());
  const Eigen::Vector2d axis = end - head;
  if (axis.norm() < 1e-6) return true;
  for (const auto& p : route_) {
    if (std::abs(Cross(axis.normalized(), Xy(p) - head)) > kStraightM) return false;
  }
  return true;
}

bool StandInLine::PersonAheadOnRoute(const Pose2& robot, const FrontObservation& front) const {
  const double centre = front.range + options_.person_center_offset_m;
  const double at = robot.yaw + *front.bearing;
  const Eigen::Vector2d seen = Xy(robot) + centre * Eigen::Vector2d(std::cos(at), std::sin(at));
  return RouteDistance(seen) <=
         options_.laser_follow_m + centre * std::tan(options_.laser_follow_drift_rad);
}

double StandInLine::RouteDistance(const Eigen::Vector2d& point) const {
  double best = (point - Xy(route_.back())).norm();
  for (size_t k = 1; k < route_.size(); ++k) {
    const Eigen::Vector2d a = Xy(route_[k - 1]), b = Xy(route_[k]);
    const Eigen::Vector2d ab = b - a;
    const double t =
        ab.squaredNorm() > 0 ? std::clamp((point - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (point - (a + t * ab)).norm());
  }
  return best;
}

double StandInLine::HeadingError(const Pose2& robot, const FrontObservation* front) const {
  // What the laser measures now beats the map-frame route, which the dead-reckoned pose drifts
  // away from (0.6 m and 0.29 rad measured at the head of a 6-person line): face a counter
  // squarely, and steer towards the person ahead when they stand on the route.
  if (front != nullptr && front->kind == FrontKind::kCounter && front->bearing) {
    return WrapAngle(*front->bearing);
  }
  if (front != nullptr && front->kind == FrontKind::kPerson && front->bearing &&
      PersonAheadOnRoute(robot, *front)) {
    return WrapAngle(*front->bearing);
  }
  // Nobody to follow after following someone along a straight rest of the line (the person
  // ahead was served, or moved on out of range): the robot stands on the line's axis, facing
  // along it, so it keeps its heading rather than trust the drifted pose with the route.
  if (front != nullptr && followed_laser_ && RestIsStraight()) return 0;
  // Towards the first route point (from the robot's end) at least route_lookahead_m away, the
  // point of service if none is; at the head, face the service.
  size_t target = 0;
  for (size_t k = route_.size(); k-- > 0;) {
    if ((Xy(route_[k]) - Xy(robot)).norm() >= options_.route_lookahead_m) {
      target = k;
      break;
    }
  }
  const Eigen::Vector2d to = Xy(route_[target]) - Xy(robot);
  const double heading = target > 0 || to.norm() > options_.waypoint_reached_m
                             ? std::atan2(to.y(), to.x())
                             : route_.front().yaw;
  return WrapAngle(heading - robot.yaw);
}

double StandInLine::TurnRate(double error) const {
  if (std::abs(error) < 0.05) return 0;
  return std::clamp(options_.turn_gain * error, -options_.max_turn_rate_radps,
                    options_.max_turn_rate_radps);
}

double StandInLine::KeepDistance(const Pose2& robot, const Pose2& ahead) const {
  return social::InBetweenDistance(model_.space(), robot, ahead);
}

double StandInLine::BackUpDistance(const Pose2& robot, const Pose2& ahead) const {
  return social::ClosestDistance(model_.space(), robot, ahead);
}

void StandInLine::AtHead(double time, const std::string& why) {
  if (service().servers.empty()) {
    Enter(LineState::kDone, time, why);
  } else {
    Enter(LineState::kWaitForServer, time, why + "; waiting for a free server");
  }
}

// --- geometry and bookkeeping ------------------------------------------------------------------

Pose2 StandInLine::ApproachPose() const {
  return ViewPoseAcross({service().point.x(), service().point.y(), 0.0}, service().direction);
}

Pose2 StandInLine::ViewPoseAcross(const Pose2& join, double direction) const {
  const Eigen::Vector2d normal = service().side * Unit(direction + M_PI / 2);
  const Eigen::Vector2d p = Xy(join) + options_.look_distance_m * normal;
  return {p.x(), p.y(), std::atan2(-normal.y(), -normal.x())};
}

social::LineQuery StandInLine::Query() const { return {service().point, service().direction}; }

std::vector<perception::DetectedPerson> StandInLine::Merge(
    const std::vector<perception::DetectedPerson>& detected) const {
  std::vector<perception::DetectedPerson> merged = line_;
  const size_t known = merged.size();
  for (const auto& d : detected) {
    size_t match = known;
    double best = options_.same_person_m;
    for (size_t i = 0; i < known; ++i) {
      const double dist = (Xy(merged[i]) - Xy(d)).norm();
      if (dist <= best) {
        best = dist;
        match = i;
      }
    }
    if (match < known) {
      // A front-back flip is the detector's typical error on a person seen from behind (the
      // paper's §5; the back of the head is weakly textured): someone already found standing in
      // line does not turn round, so a new facing almost opposite to the known one keeps the
      // known facing (measured in the simulator's coffee run: a flipped second person made the
      // line end at the head, and the robot drove at them).
      const double before = merged[match].facing;
      merged[match] = d;
      if (std::abs(WrapAngle(d.facing - before)) > options_.flip_rad) {
        merged[match].facing = before;
      }
    } else {
      merged.push_back(d);
    }
  }
  return merged;
}

bool StandInLine::ReplanBehindNewEnd(const StandInLineInput& in, const std::string& why) {
  if (!in.fresh_detection || in.detection_time < entered_ || !Reobserve(in)) return false;
  goal_ = last_.join;
  look_at_ = Xy(last_.join);
  Enter(LineState::kEnterLine, in.time,
        why + At(Xy(line_.back())) + "): re-planned behind them at " + At(Xy(goal_)));
  return true;
}

bool StandInLine::Reobserve(const StandInLineInput& in) {
  const size_t known = line_.size();
  const auto merged = Merge(in.people);
  last_ = model_.Find(merged, Query());
  std::vector<perception::DetectedPerson> line;
  line.reserve(last_.line.size());
  for (int i : last_.line) line.push_back(merged[static_cast<size_t>(i)]);
  line_ = std::move(line);
  return line_.size() > known;
}

// --- motion ------------------------------------------------------------------------------------

void StandInLine::GoTo(const Pose2& goal, const StandInLineInput& /*in*/,
                       StandInLineOutput* out) const {
  out->goal = goal;
  out->velocity.reset();
}

bool StandInLine::Reached(const Pose2& goal, const Pose2& robot) const {
  return (Xy(goal) - Xy(robot)).norm() <= options_.goal_tolerance_m &&
         std::abs(WrapAngle(goal.yaw - robot.yaw)) <= options_.goal_tolerance_rad;
}

void StandInLine::LookAt(const Eigen::Vector2d& target, const Pose2& robot,
                         StandInLineOutput* out) const {
  const Eigen::Vector2d to = target - Xy(robot);
  double pan = 0;
  if (to.norm() > 0.5) pan = WrapAngle(std::atan2(to.y(), to.x()) - robot.yaw);
  out->pan_tilt = PanTilt{std::clamp(pan, -options_.pan_limit_rad, options_.pan_limit_rad), 0.0};
}

void StandInLine::Stop(StandInLineOutput* out) const { out->velocity = Velocity{}; }

}  // namespace stand_in_line::behavior
