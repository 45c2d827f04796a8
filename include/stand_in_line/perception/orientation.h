#pragma once

// Table 1 step 8: the body's orientation (paper §3.1): the minor axis of the chest ellipse gives
// it up to front/back; the head juts out in front of the body, so the side of the chest centre
// the head circle lies on says which way the person faces.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "stand_in_line/common/options.h"

namespace stand_in_line::perception {

struct OrientationOptions {
  // [m] head offsets along the minor axis smaller than this are too small to tell front from
  // back (the head juts ~4-6 cm forward of the chest centre in adults); the fallback decides.
  double min_head_offset_m = 0.01;
  // What an undecided person faces: "camera" (towards the robot, the safer guess for a robot
  // about to move near them) or "away".
  std::string ambiguous_facing = "camera";

  static OrientationOptions Load(OptionReader& reader);
  void Validate() const;
};

struct Orientation {
  double facing = 0.0;     // [rad] in (-pi, pi], 0 along +x
  bool ambiguous = false;  // the head did not decide
};

class OrientationEstimator {
 public:
  explicit OrientationEstimator(OrientationOptions options);

  // `theta`: major-axis direction of the chest ellipse [rad]; `chest`, `head`: centres [m] in the
  // robot frame (head absent when no circle was fitted); `camera`: camera position [m].
  Orientation Estimate(double theta, const Eigen::Vector2d& chest,
                       const std::optional<Eigen::Vector2d>& head,
                       const Eigen::Vector2d& camera) const;

 private:
  OrientationOptions options_;
};

}  // namespace stand_in_line::perception
