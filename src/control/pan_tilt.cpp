#include "stand_in_line/control/pan_tilt.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stand_in_line::control {

namespace {

constexpr const char* kSection = "pan_tilt";

double SpeedLimit(const JointRange& range, double max_speed) {
  return range.max_velocity > 0.0 ? std::min(range.max_velocity, max_speed) : max_speed;
}

// Moves `*value` towards `target` by at most `max_step`; returns the change.
double MoveTowards(double* value, double target, double max_step) {
  const double change = std::clamp(target - *value, -max_step, max_step);
  *value = std::abs(target - *value) <= max_step ? target : *value + change;
  return change;
}

bool Clamp(double value, const JointRange& range, double* out) {
  *out = std::clamp(value, range.lower, range.upper);
  return *out == value;
}

}  // namespace

PanTiltOptions PanTiltOptions::Load(OptionReader& reader) {
  PanTiltOptions o;
  reader.Get("max_speed_rad_s", &o.max_speed_rad_s);
  reader.Get("rate_hz", &o.rate_hz);
  reader.Finish();
  return o;
}

void PanTiltOptions::Validate() const {
  RequirePositive(max_speed_rad_s, kSection, "max_speed_rad_s");
  RequireInRange(rate_hz, 1.0, 1000.0, kSection, "rate_hz");
}

PanTiltController::PanTiltController(JointRange pan, JointRange tilt, double max_speed_rad_s)
    : pan_range_(pan), tilt_range_(tilt) {
  if (!(pan.lower <= pan.upper) || !(tilt.lower <= tilt.upper)) {
    throw std::invalid_argument("pan-tilt: a joint's lower limit is above its upper limit");
  }
  if (!(max_speed_rad_s > 0.0)) throw std::invalid_argument("pan-tilt: speed must be > 0");
  pan_speed_ = SpeedLimit(pan, max_speed_rad_s);
  tilt_speed_ = SpeedLimit(tilt, max_speed_rad_s);
  // Start at zero, or at the nearest limit when zero is outside the range.
  Clamp(0.0, pan_range_, &pan_);
  Clamp(0.0, tilt_range_, &tilt_);
  pan_target_ = pan_;
  tilt_target_ = tilt_;
}

bool PanTiltController::SetTarget(double pan, double tilt) {
  const bool pan_ok = SetPanTarget(pan);
  const bool tilt_ok = SetTiltTarget(tilt);
  return pan_ok && tilt_ok;
}

bool PanTiltController::SetPanTarget(double pan) {
  if (!std::isfinite(pan)) throw std::invalid_argument("pan-tilt: pan target is not finite");
  return Clamp(pan, pan_range_, &pan_target_);
}

bool PanTiltController::SetTiltTarget(double tilt) {
  if (!std::isfinite(tilt)) throw std::invalid_argument("pan-tilt: tilt target is not finite");
  return Clamp(tilt, tilt_range_, &tilt_target_);
}

void PanTiltController::Step(double dt) {
  if (!(dt >= 0.0)) throw std::invalid_argument("pan-tilt: time step must be >= 0");
  if (dt == 0.0) {
    pan_velocity_ = tilt_velocity_ = 0.0;
    return;
  }
  pan_velocity_ = MoveTowards(&pan_, pan_target_, pan_speed_ * dt) / dt;
  tilt_velocity_ = MoveTowards(&tilt_, tilt_target_, tilt_speed_ * dt) / dt;
}

}  // namespace stand_in_line::control
