#include "stand_in_line/perception/orientation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stand_in_line::perception {
namespace {

const Eigen::Vector2d kCamera(0, 0);

TEST(Orientation, HeadInFrontOfTheChestTellsTheFacing) {
  const OrientationEstimator est{OrientationOptions{}};
  const Eigen::Vector2d chest(2.0, 0.0);
  // Major axis along y (seen face-on or from the back): minor axis along x.
  auto o = est.Estimate(M_PI / 2, chest, Eigen::Vector2d(1.95, 0.0), kCamera);
  EXPECT_NEAR(std::abs(o.facing), M_PI, 1e-9);  // head towards the robot: facing it
  EXPECT_FALSE(o.ambiguous);
  o = est.Estimate(M_PI / 2, chest, Eigen::Vector2d(2.05, 0.0), kCamera);
  EXPECT_NEAR(o.facing, 0.0, 1e-9);  // head away: back to the robot
  // Side view: major axis along x, head offset to +y -> facing +y.
  o = est.Estimate(0.0, chest, Eigen::Vector2d(2.0, 0.05), kCamera);
  EXPECT_NEAR(o.facing, M_PI / 2, 1e-9);
  o = est.Estimate(0.0, chest, Eigen::Vector2d(2.0, -0.05), kCamera);
  EXPECT_NEAR(o.facing, -M_PI / 2, 1e-9);
}

TEST(Orientation, FacingIsInMinusPiToPi) {
  const OrientationEstimator est{OrientationOptions{}};
  for (int k = 0; k < 24; ++k) {
    const double theta = k * M_PI / 24;
    const Eigen::Vector2d minor(std::cos(theta + M_PI_2), std::sin(theta + M_PI_2));
    for (double s : {-1.0, 1.0}) {
      const auto o = est.Estimate(theta, {2, 0}, Eigen::Vector2d(2, 0) + 0.05 * s * minor, kCamera);
      EXPECT_GT(o.facing, -M_PI);
      EXPECT_LE(o.facing, M_PI);
      EXPECT_NEAR(std::cos(o.facing), s * minor.x(), 1e-9);
    }
  }
}

TEST(Orientation, NoHeadFallsBackToFacingTheCamera) {
  const OrientationEstimator est{OrientationOptions{}};
  auto o = est.Estimate(M_PI / 2, {2.0, 0.0}, std::nullopt, kCamera);
  EXPECT_TRUE(o.ambiguous);
  EXPECT_NEAR(std::abs(o.facing), M_PI, 1e-9);
  o = est.Estimate(M_PI / 2, {2.0, 0.0}, Eigen::Vector2d(2.005, 0.0), kCamera);  // 5 mm: unsure
  EXPECT_TRUE(o.ambiguous);
  OrientationOptions away;
  away.ambiguous_facing = "away";
  o = OrientationEstimator(away).Estimate(M_PI / 2, {2.0, 0.0}, std::nullopt, kCamera);
  EXPECT_NEAR(o.facing, 0.0, 1e-9);
}

TEST(OrientationOptions, Validation) {
  OrientationOptions o;
  o.ambiguous_facing = "left";
  EXPECT_THROW(o.Validate(), OptionError);
}

}  // namespace
}  // namespace stand_in_line::perception
