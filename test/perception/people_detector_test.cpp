#include "stand_in_line/perception/people_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace stand_in_line::perception {
namespace {

const std::string kConfig = std::string(SIL_SOURCE_DIR) + "/config/perception.yaml";

// The shipped config lists every option at its built-in default, so a user's copy starts right.
TEST(PerceptionOptions, ShippedConfigEqualsTheDefaults) {
  const auto loaded = PerceptionOptions::LoadFile(kConfig);
  const PerceptionOptions d;
  EXPECT_EQ(loaded.stereo.algorithm, d.stereo.algorithm);
  EXPECT_EQ(loaded.stereo.num_disparities, d.stereo.num_disparities);
  EXPECT_EQ(loaded.stereo.block_size, d.stereo.block_size);
  EXPECT_EQ(loaded.stereo.refine_iterations, d.stereo.refine_iterations);
  EXPECT_DOUBLE_EQ(loaded.stereo.min_correlation, d.stereo.min_correlation);
  EXPECT_EQ(loaded.stereo.num_disparities, d.stereo.num_disparities);
  EXPECT_DOUBLE_EQ(loaded.stereo.min_range_m, d.stereo.min_range_m);
  EXPECT_EQ(loaded.stereo.pad_left, d.stereo.pad_left);
  EXPECT_DOUBLE_EQ(loaded.distance_map.max_depth_m, d.distance_map.max_depth_m);
  EXPECT_DOUBLE_EQ(loaded.stereo.texture_threshold, d.stereo.texture_threshold);
  EXPECT_DOUBLE_EQ(loaded.distance_map.cell_size_m, d.distance_map.cell_size_m);
  EXPECT_DOUBLE_EQ(loaded.distance_map.min_height_m, d.distance_map.min_height_m);
  EXPECT_DOUBLE_EQ(loaded.smoothing.max_range_m, 4.0);    // paper
  EXPECT_DOUBLE_EQ(loaded.smoothing.max_gap_m, 0.10);     // paper
  EXPECT_DOUBLE_EQ(loaded.clustering.tolerance_m, 0.05);  // paper
  EXPECT_EQ(loaded.clustering.min_points, d.clustering.min_points);
  EXPECT_DOUBLE_EQ(loaded.landmarks.chest_below_neck_m, 0.20);  // paper
  EXPECT_DOUBLE_EQ(loaded.landmarks.min_top_height_m, d.landmarks.min_top_height_m);
  EXPECT_EQ(loaded.hough.planes, 12);                // paper
  EXPECT_DOUBLE_EQ(loaded.hough.grid_cell_m, 0.01);  // paper
  EXPECT_DOUBLE_EQ(loaded.hough.ellipse_a_m, d.hough.ellipse_a_m);
  EXPECT_DOUBLE_EQ(loaded.hough.rim_half_width_m, d.hough.rim_half_width_m);
  EXPECT_EQ(loaded.hough.visible_arc_only, d.hough.visible_arc_only);
  EXPECT_EQ(loaded.orientation.ambiguous_facing, d.orientation.ambiguous_facing);
}

TEST(PerceptionOptions, UnknownSectionOrKeyIsAnError) {
  auto r = OptionReader::FromString("stereo: {algorithm: bm}\nclusterng: {}\n", "p.yaml");
  try {
    PerceptionOptions::Load(r);
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml: clusterng"), std::string::npos) << e.what();
  }
  auto bad = OptionReader::FromString("hough: {planes: 0}\n", "p.yaml");
  EXPECT_THROW(PerceptionOptions::Load(bad), OptionError);
}

TEST(PeopleDetector, EmptySceneGivesNoPeopleAndStageTimings) {
  StereoCalibration c;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = 200;
  c.cx = 160;
  c.cy = 120;
  c.baseline = 0.2;
  double t = 0.0;
  const PeopleDetector detector(PerceptionOptions{}, [&t] { return t += 0.001; });
  const cv::Mat nothing(240, 320, CV_16SC1, cv::Scalar(-16));
  const auto result = detector.DetectFromDisparity(nothing, c, CameraMount{});
  EXPECT_TRUE(result.people.empty());
  ASSERT_EQ(result.timing.size(), 6U);
  EXPECT_EQ(result.timing.front().first, "distance_map");
  EXPECT_NEAR(result.timing.front().second, 1.0, 1e-9);  // one tick of the injected clock
  const cv::Mat wrong(100, 100, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(detector.Detect(wrong, wrong, c, CameraMount{}), std::invalid_argument);
  // A mount that is not one (a NaN tilt from a bad joint_states) is refused by every entry.
  CameraMount bad;
  bad.tilt_rad = std::nan("");
  const cv::Mat grey(240, 320, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(detector.Detect(grey, grey, c, bad), std::invalid_argument);
  EXPECT_THROW(detector.DetectFromDisparity(nothing, c, bad), std::invalid_argument);
  EXPECT_THROW(
      detector.DetectFromDepth(cv::Mat(240, 320, CV_32FC1, cv::Scalar(2.0F)), c.Left(), bad),
      std::invalid_argument);
}

}  // namespace
}  // namespace stand_in_line::perception
