#pragma once

// The error model of a detection: its confidence and the covariance of its position and facing.

#include <cmath>
#include <vector>

#include "stand_in_line/perception/person.h"

namespace stand_in_line::perception {

// How sure a detection is and how far off it may be: what a detection carries beyond the
// detector's own output (the ROS layer's stand_in_line_msgs/Person, the tracker's gating). The
// paper gives no error model; the defaults are chosen as follows.
struct PersonErrorModel {
  // [px] disparity noise after sub-pixel refinement (stereo_matcher.h's refine step); stereo
  // range noise then grows as range^2 * sigma_d / (fx * baseline).
  double disparity_sigma_px = 0.25;
  // [m] floor under the position noise in every direction: the end-to-end test puts 24 of 25
  // rendered people within 5 cm (README, "Performance").
  double min_position_sigma_m = 0.05;
  // [rad] facing noise: the same test's bound of 20 deg.
  double facing_sigma_rad = 20.0 * M_PI / 180.0;
  // Stereo geometry, for the range term (from the calibration).
  double fx = 0.0;        // [px]
  double baseline = 0.0;  // [m]
  // The chest model, for the confidence: the ellipse's semi-axes [m] and the width of one slice
  // column [m] (perception/hough.h, landmarks.h).
  double ellipse_a_m = 0.21;
  double ellipse_b_m = 0.12;
  double slice_column_m = 0.01;
};

// Confidence in [0, 1]: the chest ellipse's Hough score (the chest-slice points on its rim) over
// the number of slice columns a chest of the model's size would show the camera at that bearing
// and inclination. 1 = the whole visible rim voted.
double DetectionConfidence(const DetectedPerson& person, const PersonErrorModel& model);

// Row-major 3x3 covariance of (x, y, facing): range noise along the camera's bearing to the
// person (floored by min_position_sigma_m), min_position_sigma_m across it, facing_sigma_rad^2.
std::vector<double> DetectionCovariance(const DetectedPerson& person,
                                        const PersonErrorModel& model);

}  // namespace stand_in_line::perception
