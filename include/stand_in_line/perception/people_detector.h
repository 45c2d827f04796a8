#pragma once

// The whole of Table 1: stereo pair (or disparity) -> people (position, facing).

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "stand_in_line/common/options.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/perception/clustering.h"
#include "stand_in_line/perception/distance_map.h"
#include "stand_in_line/perception/hough.h"
#include "stand_in_line/perception/landmarks.h"
#include "stand_in_line/perception/orientation.h"
#include "stand_in_line/perception/person.h"
#include "stand_in_line/perception/smoothing.h"
#include "stand_in_line/perception/stereo_matcher.h"

namespace stand_in_line::perception {

// All stages' options; a perception YAML file has one section per stage:
// stereo, distance_map, smoothing, clustering, landmarks, hough, orientation.
struct PerceptionOptions {
  StereoMatcherOptions stereo;
  DistanceMapOptions distance_map;
  SmoothingOptions smoothing;
  ClusteringOptions clustering;
  LandmarkOptions landmarks;
  HoughOptions hough;
  OrientationOptions orientation;

  static PerceptionOptions Load(OptionReader& reader);
  static PerceptionOptions LoadFile(const std::string& path);
  void Validate() const;
};

struct DetectionResult {
  std::vector<DetectedPerson> people;
  cv::Mat disparity;                                   // CV_16S, 1/16 px
  int num_disparities = 0;                             // [px] search range used (Detect only)
  std::vector<std::pair<std::string, double>> timing;  // [ms] per stage, in pipeline order
  int clusters = 0;                                    // clusters before the person tests
};

class PeopleDetector {
 public:
  // `clock`: optional monotonic time source [s] used only to report stage timings; the core
  // reads no clock itself.
  explicit PeopleDetector(PerceptionOptions options, std::function<double()> clock = {});

  DetectionResult Detect(const cv::Mat& left, const cv::Mat& right,
                         const StereoCalibration& calibration, const CameraMount& mount) const;
  // From a disparity image (CV_16S in 1/16 px, or CV_16U as stored in PNGs, or CV_32F px).
  DetectionResult DetectFromDisparity(const cv::Mat& disparity,
                                      const StereoCalibration& calibration,
                                      const CameraMount& mount) const;

  const PerceptionOptions& options() const { return options_; }

 private:
  void Run(DetectionResult* result, const StereoCalibration& calibration,
           const CameraMount& mount) const;
  double Now() const { return clock_ ? clock_() : 0.0; }

  PerceptionOptions options_;
  std::function<double()> clock_;
  StereoMatcher matcher_;
  DistanceMapBuilder builder_;
  Smoother smoother_;
  Clusterer clusterer_;
  LandmarkFinder landmarks_;
  HoughFitter hough_;
  OrientationEstimator orientation_;
};

}  // namespace stand_in_line::perception
