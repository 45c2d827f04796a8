#pragma once

// Table 1 step 2: a rectified pair -> disparity, with OpenCV's matchers (StereoSGBM by default,
// StereoBM as an option). The paper used SRI's SVS engine [6]; any dense matcher fits here.

#include <string>

#include <opencv2/core.hpp>

#include "stand_in_line/common/options.h"

namespace stand_in_line::perception {

struct StereoMatcherOptions {
  std::string algorithm = "sgbm";  // "sgbm" (cv::StereoSGBM) or "bm" (cv::StereoBM)
  // [px] search range, a multiple of 16. 96 px covers 0.83 m and beyond for the default head
  // (fx = 400 px, baseline 0.20 m); the paper viewed people from 1.5 m and farther.
  int num_disparities = 96;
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

  static StereoMatcherOptions Load(OptionReader& reader);
  void Validate() const;  // throws OptionError naming the key
};

// The sub-pixel refinement above, on its own: refines `disparity` (CV_16S, 1/16 px) in place.
void RefineDisparity(const cv::Mat& left, const cv::Mat& right, int window, int iterations,
                     cv::Mat* disparity);

class StereoMatcher {
 public:
  explicit StereoMatcher(StereoMatcherOptions options);

  // Left/right rectified images (8-bit grey or BGR, same size) -> CV_16S disparity in 1/16 px
  // (OpenCV's convention), invalid pixels < 0. Throws std::invalid_argument on bad images.
  cv::Mat Compute(const cv::Mat& left, const cv::Mat& right) const;

  const StereoMatcherOptions& options() const { return options_; }

 private:
  StereoMatcherOptions options_;
};

}  // namespace stand_in_line::perception
