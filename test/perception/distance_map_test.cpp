#include "stand_in_line/perception/distance_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace stand_in_line::perception {
namespace {

StereoCalibration Calib() {
  StereoCalibration c;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = 200;
  c.cx = 160;
  c.cy = 120;
  c.baseline = 0.2;
  return c;
}

TEST(DistanceMap, ConstantDisparityGivesEq1Depth) {
  const auto calib = Calib();
  // d = f b / Z: 20 px <-> Z = 2 m.
  cv::Mat disparity(240, 320, CV_16SC1, cv::Scalar(20 * 16));
  CameraMount mount;
  mount.height_m = 1.4;
  const auto map = DistanceMapBuilder({}).Build(disparity, calib, mount);
  ASSERT_GT(map.Occupied(), 1000U);
  for (float d : map.depth) {
    if (d > 0.0F) {
      EXPECT_NEAR(d, 2.0, 1e-5);
    }
  }
}

TEST(DistanceMap, PixelLandsInTheRightCell) {
  const auto calib = Calib();
  cv::Mat disparity(240, 320, CV_16SC1, cv::Scalar(0));
  // Pixel 40 px right of and 30 px above the centre at Z = 2 m: X = 0.4 m right (-y),
  // 0.3 m above the camera.
  disparity.at<int16_t>(90, 200) = 20 * 16;
  CameraMount mount;
  mount.height_m = 1.4;
  const auto map = DistanceMapBuilder({}).Build(disparity, calib, mount);
  ASSERT_EQ(map.Occupied(), 1U);
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      if (map.at(r, c) <= 0.0F) continue;
      const auto p = map.Point(r, c);
      EXPECT_NEAR(p.x(), 2.0, 1e-5);
      EXPECT_NEAR(p.y(), -0.4, 0.01);
      EXPECT_NEAR(p.z(), 1.7, 0.01);
    }
  }
}

TEST(DistanceMap, TiltAndPanMoveThePointIntoTheRobotFrame) {
  const auto calib = Calib();
  cv::Mat disparity(240, 320, CV_16SC1, cv::Scalar(0));
  disparity.at<int16_t>(120, 160) = 20 * 16;  // on the optical axis, 2 m along it
  CameraMount mount;
  mount.height_m = 1.4;
  mount.tilt_rad = 30.0 * M_PI / 180.0;  // looking down
  mount.pan_rad = 90.0 * M_PI / 180.0;   // looking left
  const auto map = DistanceMapBuilder({}).Build(disparity, calib, mount);
  ASSERT_EQ(map.Occupied(), 1U);
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      if (map.at(r, c) <= 0.0F) continue;
      const auto p = map.Point(r, c);
      EXPECT_NEAR(p.x(), 0.0, 0.01);
      EXPECT_NEAR(p.y(), 2.0 * std::cos(M_PI / 6), 0.01);
      EXPECT_NEAR(p.z(), 1.4 - 2.0 * std::sin(M_PI / 6), 0.01);
    }
  }
}

TEST(DistanceMap, NearerSurfaceWinsACell) {
  StereoCalibration calib = Calib();
  cv::Mat disparity(240, 320, CV_32FC1, cv::Scalar(0));
  // Two neighbouring pixels that fall into one 1 cm cell at 0.5 m (1 px = 2.5 mm there).
  disparity.at<float>(120, 160) = 80.0F;  // 0.5 m
  disparity.at<float>(120, 161) = 40.0F;  // 1.0 m, other cell
  disparity.at<float>(121, 160) = 79.0F;  // 0.506 m, same surface
  CameraMount mount;
  mount.height_m = 1.205;  // puts both rows well inside one 1 cm cell row
  const auto map = DistanceMapBuilder({}).Build(disparity, calib, mount);
  EXPECT_EQ(map.Occupied(), 2U);
  float nearest = 10.0F;
  for (float d : map.depth) {
    if (d > 0.0F) nearest = std::min(nearest, d);
  }
  EXPECT_NEAR(nearest, 0.5 * 0.5 + 0.5 * (200 * 0.2 / 79.0), 1e-4);  // the two averaged
}

TEST(DistanceMap, RejectsDisparityOfTheWrongSize) {
  cv::Mat disparity(100, 100, CV_16SC1, cv::Scalar(0));
  EXPECT_THROW(DistanceMapBuilder({}).Build(disparity, Calib(), {}), std::invalid_argument);
  EXPECT_THROW(DistanceMapBuilder({}).Build(cv::Mat(), Calib(), {}), std::invalid_argument);
  cv::Mat colour(240, 320, CV_8UC3);
  EXPECT_THROW(DistanceMapBuilder({}).Build(colour, Calib(), {}), std::invalid_argument);
}

TEST(DistanceMapOptions, ValidationNamesTheKey) {
  DistanceMapOptions o;
  o.max_depth_m = 0.1;
  try {
    o.Validate();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("distance_map.max_depth_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace stand_in_line::perception
