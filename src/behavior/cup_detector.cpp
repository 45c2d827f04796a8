#include "stand_in_line/behavior/cup_detector.h"

#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace stand_in_line::behavior {
namespace {
constexpr const char* kSection = "coffee_task.cup_detector";
}

CupDetectorOptions CupDetectorOptions::Load(OptionReader& reader) {
  CupDetectorOptions o;
  reader.Get("blur_kernel_px", &o.blur_kernel_px);
  reader.Get("blur_sigma_px", &o.blur_sigma_px);
  reader.Get("pixel_threshold", &o.pixel_threshold);
  reader.Get("changed_fraction", &o.changed_fraction);
  reader.Get("consecutive_frames", &o.consecutive_frames);
  reader.Finish();
  o.Validate();
  return o;
}

void CupDetectorOptions::Validate() const {
  RequireInRange(blur_kernel_px, 1, 31, kSection, "blur_kernel_px");
  RequireOption(blur_kernel_px % 2 == 1, kSection, "blur_kernel_px", "must be odd", blur_kernel_px);
  RequireInRange(blur_sigma_px, 0.0, 20.0, kSection, "blur_sigma_px");
  RequireInRange(pixel_threshold, 0, 254, kSection, "pixel_threshold");
  RequireInRange(changed_fraction, 0.0, 1.0, kSection, "changed_fraction");
  RequireInRange(consecutive_frames, 1, 1000, kSection, "consecutive_frames");
}

CupDetector::CupDetector(CupDetectorOptions options) : options_(options) { options_.Validate(); }

cv::Mat CupDetector::Prepare(const cv::Mat& image, const char* what) const {
  if (image.empty()) throw std::invalid_argument(std::string("cup detector: empty ") + what);
  if (image.depth() != CV_8U) {
    throw std::invalid_argument(std::string("cup detector: ") + what +
                                " must be 8-bit, got depth " + std::to_string(image.depth()));
  }
  cv::Mat grey;
  switch (image.channels()) {
    case 1:
      grey = image;
      break;
    case 3:
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw std::invalid_argument(std::string("cup detector: ") + what + " has " +
                                  std::to_string(image.channels()) + " channels");
  }
  cv::Mat blurred;
  const int k = options_.blur_kernel_px;
  cv::GaussianBlur(grey, blurred, cv::Size(k, k), options_.blur_sigma_px);
  return blurred;
}

void CupDetector::SetReference(const cv::Mat& image) {
  reference_ = Prepare(image, "reference image");
  consecutive_ = 0;
}

void CupDetector::Reset() {
  reference_.release();
  consecutive_ = 0;
  last_fraction_ = 0;
}

double CupDetector::ChangedFraction(const cv::Mat& frame) const {
  if (reference_.empty()) throw std::invalid_argument("cup detector: no reference image set");
  const cv::Mat current = Prepare(frame, "frame");
  if (current.size() != reference_.size()) {
    throw std::invalid_argument("cup detector: frame is " + std::to_string(current.cols) + "x" +
                                std::to_string(current.rows) + ", the reference " +
                                std::to_string(reference_.cols) + "x" +
                                std::to_string(reference_.rows));
  }
  cv::Mat diff;
  cv::absdiff(current, reference_, diff);
  const int changed = cv::countNonZero(diff > options_.pixel_threshold);
  return static_cast<double>(changed) / static_cast<double>(diff.total());
}

bool CupDetector::Update(const cv::Mat& frame) {
  last_fraction_ = ChangedFraction(frame);
  consecutive_ = last_fraction_ > options_.changed_fraction ? consecutive_ + 1 : 0;
  return consecutive_ >= options_.consecutive_frames;
}

}  // namespace stand_in_line::behavior
