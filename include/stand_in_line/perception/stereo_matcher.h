#pragma once

// Table 1 step 2: a rectified pair -> disparity, with OpenCV's matchers (StereoSGBM by default,
// StereoBM as an option). The paper used SRI's SVS engine [6]; any dense matcher fits here.

#include <string>

#include <opencv2/core.hpp>

#include "stand_in_line/common/options.h"
#include "stand_in_line/perception/camera.h"

namespace stand_in_line::perception {

struct StereoMatcherOptions {
  std::string algorithm = "sgbm";  // "sgbm" (cv::StereoSGBM) or "bm" (cv::StereoBM)
  // [px] search range, a multiple of 16; 0 = just enough for min_range_m with the calibration
  // in use (fx * baseline / min_range_m, rounded up): 112 px for the default head.
  int num_disparities = 0;
  // [m] nearest surface the automatic range must see. The paper viewed people from 1.5 m
  // (stereo "not reliable closer in"); a person 1 m away seen side-on is 0.79 m at the chest.
  double min_range_m = 0.75;
  // OpenCV's matchers give no disparity in the left num_disparities columns (the search would
  // leave the right image): with pad_left both images are padded with black on the left first,
  // so those columns get the disparities that stay inside the right image.
  bool pad_left = true;
  int min_disparity = 0;  // [px]
  // [px] odd matching window. 5 keeps body edges sharp at 640x480; BM needs >= 5.
  int block_size = 5;
  int uniqueness_ratio = 10;      // [%] OpenCV's default range is 5-15
  int speckle_window_size = 100;  // [px] blobs smaller than this are invalidated (0 = off)
  int speckle_range = 2;          // [px] max disparity variation within a blob
  int disp12_max_diff = 1;        // [px] left-right check
  int pre_filter_cap = 31;
  std::string sgbm_mode = "sgbm";  // "sgbm", "hh" (full 8-path) or "3way"
  // [grey levels] pixels whose left-image standard deviation over a texture_window square is
  // below this are invalidated: matchers invent disparities on blank surfaces (a dark sky, a
  // plain wall), and those stick to the outline of people. SVS, the paper's engine, has the same
  // "texture filter". 0 turns it off.
  double texture_threshold = 2.5;
  int texture_window = 7;  // [px] odd
  // Sub-pixel refinement: OpenCV's matchers interpolate the matching cost, which pulls
  // disparities towards whole pixels ("pixel locking": -0.2..+0.2 px, a 4 cm depth bias at 4 m
  // for the default head). Each valid disparity is refined by Gauss-Newton steps on the
  // intensity difference over a refine_window square (1-D Lucas-Kanade along the row), by at
  // most 1 px. 0 iterations turn it off.
  int refine_iterations = 2;
  int refine_window = 5;  // [px] odd
  // After refinement, a disparity whose two refine_window patches correlate (zero-mean NCC)
  // below this is dropped: on weak texture (hair, the back of a head) the matcher fills in the
  // disparity of the textured surface below, and the patches then do not match. -1 = off.
  double min_correlation = 0.5;

  static StereoMatcherOptions Load(OptionReader& reader);
  void Validate() const;  // throws OptionError naming the key
  // The search range for this calibration [px]: num_disparities, or the automatic one.
  int DisparitiesFor(const StereoCalibration& calibration) const;
};

// The sub-pixel refinement above, on its own: refines `disparity` (CV_16S, 1/16 px) in place.
// Pixels whose patches correlate below `min_correlation` become invalid (-16).
void RefineDisparity(const cv::Mat& left, const cv::Mat& right, int window, int iterations,
                     double min_correlation, cv::Mat* disparity);

class StereoMatcher {
 public:
  explicit StereoMatcher(StereoMatcherOptions options);

  // Left/right rectified images (8-bit grey or BGR, same size) -> CV_16S disparity in 1/16 px
  // (OpenCV's convention), invalid pixels < 0. `num_disparities` overrides the options' (it must
  // be given when they say 0 = automatic; see DisparitiesFor). Throws std::invalid_argument on
  // bad images.
  cv::Mat Compute(const cv::Mat& left, const cv::Mat& right, int num_disparities = 0) const;

  const StereoMatcherOptions& options() const { return options_; }

 private:
  StereoMatcherOptions options_;
};

}  // namespace stand_in_line::perception
