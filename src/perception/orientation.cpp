#include "stand_in_line/perception/orientation.h"

#include <cmath>
#include <utility>

#include "stand_in_line/perception/person.h"

namespace stand_in_line::perception {
namespace {
constexpr const char* kSection = "orientation";
}

OrientationOptions OrientationOptions::Load(OptionReader& reader) {
  OrientationOptions o;
  reader.Get("min_head_offset_m", &o.min_head_offset_m);
  reader.Get("ambiguous_facing", &o.ambiguous_facing);
  reader.Finish();
  o.Validate();
  return o;
}

void OrientationOptions::Validate() const {
  RequireInRange(min_head_offset_m, 0.0, 0.5, kSection, "min_head_offset_m");
  if (ambiguous_facing != "camera" && ambiguous_facing != "away") {
    throw OptionError(std::string(kSection) +
                      ".ambiguous_facing: must be 'camera' or 'away', got '" + ambiguous_facing +
                      "'");
  }
}

OrientationEstimator::OrientationEstimator(OrientationOptions options)
    : options_(std::move(options)) {
  options_.Validate();
}

Orientation OrientationEstimator::Estimate(double theta, const Eigen::Vector2d& chest,
                                           const std::optional<Eigen::Vector2d>& head,
                                           const Eigen::Vector2d& camera) const {
  const Eigen::Vector2d minor(std::cos(theta + M_PI_2), std::sin(theta + M_PI_2));
  double sign = 0.0;
  if (head) {
    const double offset = (*head - chest).dot(minor);
    if (std::abs(offset) >= options_.min_head_offset_m) sign = offset > 0.0 ? 1.0 : -1.0;
  }
  Orientation out;
  if (sign == 0.0) {
    out.ambiguous = true;
    const double towards = (camera - chest).dot(minor);
    sign = (towards >= 0.0) == (options_.ambiguous_facing == "camera") ? 1.0 : -1.0;
  }
  out.facing = WrapAngle(std::atan2(sign * minor.y(), sign * minor.x()));
  return out;
}

}  // namespace stand_in_line::perception
