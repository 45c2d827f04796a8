#pragma once

// Has a cup been put into the holder? (paper §4, Table 2 step 7: the robot "tilts its camera so
// that it can view the cup holder and waits until the camera image changes significantly".)
// An image-change detector: a reference image of the empty holder, then frames; a frame has
// changed when enough of its pixels differ from the reference by more than a grey-level
// threshold after a small Gaussian blur (which keeps sensor noise from counting); the cup is there
// when that holds for several consecutive frames (a hand passing by does not count).

#include <opencv2/core.hpp>

#include "stand_in_line/common/options.h"

namespace stand_in_line::behavior {

struct CupDetectorOptions {
  // Gaussian blur before differencing (chosen: a 5x5 kernel, sigma 1.5 px, averages out
  // per-pixel sensor noise of a few grey levels while keeping a cup's edges).
  int blur_kernel_px = 5;  // odd
  double blur_sigma_px = 1.5;
  // [grey levels of 255] a pixel differs above this (chosen: ~10x the noise left after the blur
  // of a camera with 3-5 levels of noise, well below a cup's contrast with the holder).
  int pixel_threshold = 25;
  // Fraction of pixels that must differ for a frame to count as changed (chosen: a cup fills
  // roughly a fifth of a view of the holder; 5% leaves margin for a partial view).
  double changed_fraction = 0.05;
  // Consecutive changed frames for "a cup is there" (chosen: 3 frames, ~2.4 s at the 800 ms
  // vision cycle of §4, longer than a hand placing the cup stays in view).
  int consecutive_frames = 3;

  static CupDetectorOptions Load(OptionReader& reader);
  void Validate() const;
};

class CupDetector {
 public:
  explicit CupDetector(CupDetectorOptions options);

  // The empty holder; 8-bit grey, BGR or BGRA. An empty image throws std::invalid_argument.
  void SetReference(const cv::Mat& image);
  bool HasReference() const { return !reference_.empty(); }
  // Forgets the reference and the frame count.
  void Reset();

  // Fraction [0, 1] of pixels of `frame` that differ from the reference. Throws
  // std::invalid_argument for an empty frame, an unsupported type, a size different from the
  // reference's, or when there is no reference.
  double ChangedFraction(const cv::Mat& frame) const;

  // Feeds one frame; true once `consecutive_frames` frames in a row have changed (and from then
  // on while they keep changing). Same errors as ChangedFraction.
  bool Update(const cv::Mat& frame);
  int consecutive() const { return consecutive_; }
  double last_fraction() const { return last_fraction_; }

  const CupDetectorOptions& options() const { return options_; }

 private:
  cv::Mat Prepare(const cv::Mat& image, const char* what) const;

  CupDetectorOptions options_;
  cv::Mat reference_;  // blurred grey
  int consecutive_ = 0;
  double last_fraction_ = 0;
};

}  // namespace stand_in_line::behavior
