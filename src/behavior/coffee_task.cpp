#include "stand_in_line/behavior/coffee_task.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "stand_in_line/common/format.h"

namespace stand_in_line::behavior {
namespace {
constexpr const char* kSection = "coffee_task";
constexpr const char* kTimeouts = "coffee_task.timeouts";

void RequireFinitePositive(double v, const char* section, const char* key) {
  RequireOption(std::isfinite(v) && v > 0, section, key, "must be finite and > 0", v);
}

std::string Fmt(double v, int digits) { return FormatFixed(v, digits); }
}  // namespace

CoffeeTimeouts CoffeeTimeouts::Load(OptionReader& reader) {
  CoffeeTimeouts t;
  reader.Get("navigate_to_counter_s", &t.navigate_to_counter_s);
  reader.Get("stand_in_line_s", &t.stand_in_line_s);
  reader.Get("place_order_s", &t.place_order_s);
  reader.Get("wait_for_cup_s", &t.wait_for_cup_s);
  reader.Get("thank_s", &t.thank_s);
  reader.Get("navigate_back_s", &t.navigate_back_s);
  reader.Get("announce_s", &t.announce_s);
  reader.Finish();
  t.Validate();
  return t;
}

void CoffeeTimeouts::Validate() const {
  RequireFinitePositive(navigate_to_counter_s, kTimeouts, "navigate_to_counter_s");
  RequireFinitePositive(stand_in_line_s, kTimeouts, "stand_in_line_s");
  RequireFinitePositive(place_order_s, kTimeouts, "place_order_s");
  RequireFinitePositive(wait_for_cup_s, kTimeouts, "wait_for_cup_s");
  RequireFinitePositive(thank_s, kTimeouts, "thank_s");
  RequireFinitePositive(navigate_back_s, kTimeouts, "navigate_back_s");
  RequireFinitePositive(announce_s, kTimeouts, "announce_s");
}

CoffeeTaskOptions CoffeeTaskOptions::Load(OptionReader& reader) {
  CoffeeTaskOptions o;
  reader.Get("order_text", &o.order_text);
  reader.Get("thank_text", &o.thank_text);
  reader.Get("announce_text", &o.announce_text);
  reader.Get("cup_tilt_rad", &o.cup_tilt_rad);
  reader.Get("tilt_settle_s", &o.tilt_settle_s);
  auto cup = reader.Child("cup_detector");
  o.cup_detector = CupDetectorOptions::Load(cup);
  auto timeouts = reader.Child("timeouts");
  o.timeouts = CoffeeTimeouts::Load(timeouts);
  reader.Finish();
  o.Validate();
  return o;
}

void CoffeeTaskOptions::Validate() const {
  RequireOption(!order_text.empty(), kSection, "order_text", "must not be empty", 0);
  RequireOption(!thank_text.empty(), kSection, "thank_text", "must not be empty", 0);
  RequireOption(!announce_text.empty(), kSection, "announce_text", "must not be empty", 0);
  RequireInRange(cup_tilt_rad, -M_PI / 2, M_PI / 2, kSection, "cup_tilt_rad");
  RequireInRange(tilt_settle_s, 0.0, 30.0, kSection, "tilt_settle_s");
  cup_detector.Validate();
  timeouts.Validate();
}

const char* ToString(CoffeeState state) {
  switch (state) {
    case CoffeeState::kWaitForOrder:
      return "wait_for_order";
    case CoffeeState::kNavigateToCounter:
      return "navigate_to_counter";
    case CoffeeState::kStandInLine:
      return "stand_in_line";
    case CoffeeState::kPlaceOrder:
      return "place_order";
    case CoffeeState::kWaitForCup:
      return "wait_for_cup";
    case CoffeeState::kThank:
      return "thank";
    case CoffeeState::kNavigateBack:
      return "navigate_back";
    case CoffeeState::kAnnounce:
      return "announce";
    case CoffeeState::kDone:
      return "done";
    case CoffeeState::kFailed:
      return "failed";
  }
  return "?";
}

bool AtLine(CoffeeState state) {
  return state == CoffeeState::kStandInLine || state == CoffeeState::kPlaceOrder ||
         state == CoffeeState::kWaitForCup || state == CoffeeState::kThank;
}

CoffeeCamera CameraFor(CoffeeState state) {
  switch (state) {
    case CoffeeState::kStandInLine:
      return CoffeeCamera::kStereo;
    case CoffeeState::kWaitForCup:
      return CoffeeCamera::kCupHolder;
    default:
      return CoffeeCamera::kNone;
  }
}

int TableStep(CoffeeState state, std::optional<LineState> line) {
  switch (state) {
    case CoffeeState::kWaitForOrder:
      return 1;
    case CoffeeState::kNavigateToCounter:
      return 2;
    case CoffeeState::kStandInLine:
      if (!line) return 3;
      switch (*line) {
        case LineState::kChooseLine:
        case LineState::kApproach:
        case LineState::kLook:
        case LineState::kMoveDownLine:
        case LineState::kFailed:
          return 3;
        case LineState::kTakeHead:
        case LineState::kEnterLine:
          return 4;
        default:
          return 5;
      }
    case CoffeeState::kPlaceOrder:
      return 6;
    case CoffeeState::kWaitForCup:
    case CoffeeState::kThank:
      return 7;
    case CoffeeState::kNavigateBack:
    case CoffeeState::kAnnounce:
    case CoffeeState::kDone:
      return 8;
    case CoffeeState::kFailed:
      break;
  }
  return 0;
}

CoffeeTask::CoffeeTask(CoffeeTaskOptions options, StandInLine line)
    : options_(std::move(options)), line_(std::move(line)), cup_(options_.cup_detector) {
  options_.Validate();
}

CoffeeTask::Handler CoffeeTask::HandlerOf(CoffeeState state) {
  switch (state) {
    case CoffeeState::kWaitForOrder:
      return &CoffeeTask::WaitForOrder;
    case CoffeeState::kNavigateToCounter:
      return &CoffeeTask::NavigateToCounter;
    case CoffeeState::kStandInLine:
      return &CoffeeTask::StandInLineStep;
    case CoffeeState::kPlaceOrder:
      return &CoffeeTask::PlaceOrder;
    case CoffeeState::kWaitForCup:
      return &CoffeeTask::WaitForCup;
    case CoffeeState::kThank:
      return &CoffeeTask::Thank;
    case CoffeeState::kNavigateBack:
      return &CoffeeTask::NavigateBack;
    case CoffeeState::kAnnounce:
      return &CoffeeTask::Announce;
    case CoffeeState::kDone:
    case CoffeeState::kFailed:
      break;
  }
  return &CoffeeTask::Finished;
}

double CoffeeTask::TimeoutOf(CoffeeState state) const {
  const auto& t = options_.timeouts;
  switch (state) {
    case CoffeeState::kNavigateToCounter:
      return t.navigate_to_counter_s;
    case CoffeeState::kStandInLine:
      return t.stand_in_line_s;
    case CoffeeState::kPlaceOrder:
      return t.place_order_s;
    case CoffeeState::kWaitForCup:
      return t.wait_for_cup_s;
    case CoffeeState::kThank:
      return t.thank_s;
    case CoffeeState::kNavigateBack:
      return t.navigate_back_s;
    case CoffeeState::kAnnounce:
      return t.announce_s;
    case CoffeeState::kWaitForOrder:  // idle: waits for an order as long as it takes
    case CoffeeState::kDone:
    case CoffeeState::kFailed:
      break;
  }
  return 0;
}

CoffeeTaskOutput CoffeeTask::Step(const CoffeeTaskInput& in) {
  const double now = in.sensing.time;
  if (!started_) {
    started_ = true;
    entered_ = now;
  }
  CoffeeTaskOutput out;
  const double limit = TimeoutOf(state_);
  if (limit > 0 && now - entered_ > limit) {
    Enter(CoffeeState::kFailed, now,
          std::string(ToString(state_)) + ": time-out after " + Fmt(limit, 0) +
              " s (while: " + reason_ + ")");
  } else {
    (this->*HandlerOf(state_))(in, &out);
  }
  if (state_ == CoffeeState::kDone || state_ == CoffeeState::kFailed) {
    out.goal.reset();
    out.velocity = Velocity{};
  }
  out.state = state_;
  out.state_name = ToString(state_);
  out.reason = reason_;
  out.done = state_ == CoffeeState::kDone;
  out.failed = state_ == CoffeeState::kFailed;
  out.cup_changed_fraction = cup_.last_fraction();
  return out;
}

bool CoffeeTask::TimeOut(double time, const std::string& cause) {
  if (!started_) {
    started_ = true;
    entered_ = time;
  }
  const double limit = TimeoutOf(state_);
  if (limit > 0 && time - entered_ > limit) {
    Enter(CoffeeState::kFailed, time,
          std::string(ToString(state_)) + ": time-out after " + Fmt(limit, 0) +
              " s (while: " + cause + ")");
    return true;
  }
  if (state_ == CoffeeState::kStandInLine && line_.TimeOut(time, cause)) {
    Enter(CoffeeState::kFailed, time, "stand_in_line failed: " + line_.reason());
    return true;
  }
  return false;
}

void CoffeeTask::Postpone(double seconds) {
  if (!(seconds > 0)) return;
  entered_ += seconds;
  if (state_ == CoffeeState::kStandInLine) line_.Postpone(seconds);
}

void CoffeeTask::Enter(CoffeeState state, double time, std::string reason) {
  state_ = state;
  entered_ = time;
  reason_ = std::move(reason);
  requested_ = false;
}

bool CoffeeTask::Say(const std::string& text, const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  if (!requested_) {
    out->speech = text;
    requested_ = true;
    return false;
  }
  return in.speech_done;
}

bool CoffeeTask::Navigate(const Pose2& goal, const char* what, const CoffeeTaskInput& in,
                          CoffeeTaskOutput* out) {
  out->goal = goal;
  if (!requested_) {  // the arrival must answer this goal, not an earlier one
    requested_ = true;
    return false;
  }
  if (in.navigation_failed) {
    Enter(CoffeeState::kFailed, in.sensing.time,
          std::string(what) + ": navigation failed" +
              (in.navigation_failure.empty() ? "" : ": " + in.navigation_failure));
    return false;
  }
  return in.navigation_arrived;
}

void CoffeeTask::WaitForOrder(const CoffeeTaskInput& in, CoffeeTaskOutput* /*out*/) {
  if (!in.order) return;
  order_ = *in.order;
  Enter(CoffeeState::kNavigateToCounter, in.sensing.time,
        "order for " + order_.item + " received: navigating to the counter");
}

void CoffeeTask::NavigateToCounter(const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  if (Navigate(line_.ApproachPose(), "navigate_to_counter", in, out)) {
    Enter(CoffeeState::kStandInLine, in.sensing.time, "at the counter: standing in line");
  }
}

void CoffeeTask::StandInLineStep(const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  const StandInLineOutput step = line_.Step(in.sensing);
  out->goal = step.goal;
  out->velocity = step.velocity;
  out->pan_tilt = step.pan_tilt;
  out->speech = step.speech;
  out->line = step;
  if (step.failed) {
    Enter(CoffeeState::kFailed, in.sensing.time, "stand_in_line failed: " + step.reason);
  } else if (step.done) {
    Enter(CoffeeState::kPlaceOrder, in.sensing.time,
          "at the head of the line (" + step.reason + "): placing the order");
  }
}

void CoffeeTask::PlaceOrder(const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  out->velocity = Velocity{};
  if (Say(options_.order_text, in, out)) {
    cup_.Reset();
    Enter(CoffeeState::kWaitForCup, in.sensing.time,
          "order placed: watching the cup holder for a cup");
  }
}

void CoffeeTask::WaitForCup(const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  out->velocity = Velocity{};
  out->pan_tilt = PanTilt{0.0, options_.cup_tilt_rad};
  if (in.sensing.time - entered_ < options_.tilt_settle_s || in.camera.empty()) return;
  try {
    if (!cup_.HasReference()) {
      cup_.SetReference(in.camera);
      reason_ = "reference image of the empty holder taken: waiting for the image to change";
      return;
    }
    if (cup_.Update(in.camera)) {
      Enter(CoffeeState::kThank, in.sensing.time,
            "cup received: " + Fmt(100 * cup_.last_fraction(), 1) + "% of the holder image " +
                "changed for " + std::to_string(cup_.consecutive()) + " frames");
    }
  } catch (const std::invalid_argument& e) {
    Enter(CoffeeState::kFailed, in.sensing.time, std::string("wait_for_cup: ") + e.what());
  }
}

void CoffeeTask::Thank(const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  out->velocity = Velocity{};
  out->pan_tilt = PanTilt{};
  if (Say(options_.thank_text, in, out)) {
    Enter(CoffeeState::kNavigateBack, in.sensing.time,
          "thanked the attendant: navigating back to where the order was given");
  }
}

void CoffeeTask::NavigateBack(const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  if (Navigate(order_.user, "navigate_back", in, out)) {
    Enter(CoffeeState::kAnnounce, in.sensing.time, "back where the order was given: announcing");
  }
}

void CoffeeTask::Announce(const CoffeeTaskInput& in, CoffeeTaskOutput* out) {
  out->velocity = Velocity{};
  if (Say(options_.announce_text, in, out)) {
    Enter(CoffeeState::kDone, in.sensing.time, "delivered: arrival announced");
  }
}

void CoffeeTask::Finished(const CoffeeTaskInput& /*in*/, CoffeeTaskOutput* out) {
  out->velocity = Velocity{};
}

}  // namespace stand_in_line::behavior
