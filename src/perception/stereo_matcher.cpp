#include "stand_in_line/perception/stereo_matcher.h"

#include <stdexcept>
#include <utility>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace stand_in_line::perception {
namespace {
constexpr const char* kSection = "stereo";

cv::Mat ToGrey(const cv::Mat& image, const char* which) {
  if (image.empty()) throw std::invalid_argument(std::string(which) + " image is empty");
  if (image.depth() != CV_8U) {
    throw std::invalid_argument(std::string(which) + " image must be 8-bit");
  }
  if (image.channels() == 1) return image;
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    throw std::invalid_argument(std::string(which) + " image has an unsupported channel count");
  }
  return grey;
}
}  // namespace

StereoMatcherOptions StereoMatcherOptions::Load(OptionReader& reader) {
  StereoMatcherOptions o;
  reader.Get("algorithm", &o.algorithm);
  reader.Get("num_disparities", &o.num_disparities);
  reader.Get("min_disparity", &o.min_disparity);
  reader.Get("block_size", &o.block_size);
  reader.Get("uniqueness_ratio", &o.uniqueness_ratio);
  reader.Get("speckle_window_size", &o.speckle_window_size);
  reader.Get("speckle_range", &o.speckle_range);
  reader.Get("disp12_max_diff", &o.disp12_max_diff);
  reader.Get("pre_filter_cap", &o.pre_filter_cap);
  reader.Get("sgbm_mode", &o.sgbm_mode);
  reader.Finish();
  o.Validate();
  return o;
}

void StereoMatcherOptions::Validate() const {
  if (algorithm != "sgbm" && algorithm != "bm") {
    throw OptionError(std::string(kSection) + ".algorithm: must be 'sgbm' or 'bm', got '" +
                      algorithm + "'");
  }
  if (sgbm_mode != "sgbm" && sgbm_mode != "hh" && sgbm_mode != "3way") {
    throw OptionError(std::string(kSection) + ".sgbm_mode: must be 'sgbm', 'hh' or '3way', got '" +
                      sgbm_mode + "'");
  }
  RequireOption(num_disparities > 0 && num_disparities % 16 == 0 && num_disparities <= 512,
                kSection, "num_disparities", "must be a positive multiple of 16, at most 512",
                num_disparities);
  RequireOption(block_size % 2 == 1 && block_size >= 1 && block_size <= 51, kSection,
                "block_size", "must be odd, in [1, 51]", block_size);
  if (algorithm == "bm") {
    RequireOption(block_size >= 5, kSection, "block_size", "must be >= 5 for bm", block_size);
  }
  RequireInRange(uniqueness_ratio, 0, 100, kSection, "uniqueness_ratio");
  RequireNonNegative(speckle_window_size, kSection, "speckle_window_size");
  RequireNonNegative(speckle_range, kSection, "speckle_range");
  RequireInRange(pre_filter_cap, 1, 63, kSection, "pre_filter_cap");
}

StereoMatcher::StereoMatcher(StereoMatcherOptions options) : options_(std::move(options)) {
  options_.Validate();
}

cv::Mat StereoMatcher::Compute(const cv::Mat& left, const cv::Mat& right) const {
  const cv::Mat l = ToGrey(left, "left");
  const cv::Mat r = ToGrey(right, "right");
  if (l.size() != r.size()) {
    throw std::invalid_argument("left and right images differ in size");
  }
  if (l.cols <= options_.num_disparities + options_.block_size) {
    throw std::invalid_argument("image is narrower than the disparity search range");
  }
  const auto& o = options_;
  cv::Mat disparity;
  if (o.algorithm == "bm") {
    auto bm = cv::StereoBM::create(o.num_disparities, o.block_size);
    bm->setMinDisparity(o.min_disparity);
    bm->setUniquenessRatio(o.uniqueness_ratio);
    bm->setSpeckleWindowSize(o.speckle_window_size);
    bm->setSpeckleRange(o.speckle_range);
    bm->setDisp12MaxDiff(o.disp12_max_diff);
    bm->setPreFilterCap(o.pre_filter_cap);
    bm->compute(l, r, disparity);
  } else {
    // P1, P2: OpenCV's recommended smoothness penalties 8*cn*bs^2 and 32*cn*bs^2.
    const int area = o.block_size * o.block_size;
    const int mode = o.sgbm_mode == "hh"     ? cv::StereoSGBM::MODE_HH
                     : o.sgbm_mode == "3way" ? cv::StereoSGBM::MODE_SGBM_3WAY
                                             : cv::StereoSGBM::MODE_SGBM;
    auto sgbm = cv::StereoSGBM::create(o.min_disparity, o.num_disparities, o.block_size, 8 * area,
                                       32 * area, o.disp12_max_diff, o.pre_filter_cap,
                                       o.uniqueness_ratio, o.speckle_window_size, o.speckle_range,
                                       mode);
    sgbm->compute(l, r, disparity);
  }
  return disparity;
}

}  // namespace stand_in_line::perception
