// The pan-tilt head's limits and speed (include/stand_in_line/control/pan_tilt.h).

#include "stand_in_line/control/pan_tilt.h"

#include <cmath>

#include <gtest/gtest.h>

namespace stand_in_line::control {
namespace {

// urdf/xavier.urdf's head.
const JointRange kPan{-2.775, 2.775, 2.0};
const JointRange kTilt{-0.541, 0.820, 2.0};

TEST(PanTilt, TargetsAreClampedIntoTheLimits) {
  PanTiltController head(kPan, kTilt, 1.0);
  EXPECT_FALSE(head.SetTarget(4.0, -1.0));
  EXPECT_DOUBLE_EQ(head.pan_target(), 2.775);
  EXPECT_DOUBLE_EQ(head.tilt_target(), -0.541);
  EXPECT_TRUE(head.SetTarget(0.5, 0.2));
  EXPECT_DOUBLE_EQ(head.pan_target(), 0.5);
  EXPECT_THROW(head.SetPanTarget(std::nan("")), std::invalid_argument);
}

TEST(PanTilt, MovesAtNoMoreThanTheSpeedAndStopsOnTarget) {
  PanTiltController head(kPan, kTilt, 1.0);
  head.SetTarget(2.0, -0.3);
  double previous_pan = head.pan();
  int steps = 0;
  while (!head.AtTarget() && steps < 1000) {
    head.Step(0.05);
    EXPECT_LE(std::abs(head.pan() - previous_pan), 1.0 * 0.05 + 1e-12);
    previous_pan = head.pan();
    ++steps;
  }
  EXPECT_TRUE(head.AtTarget());
  EXPECT_EQ(steps, 40);  // 2 rad at 1 rad/s in 50 ms steps
  EXPECT_DOUBLE_EQ(head.pan(), 2.0);
  EXPECT_DOUBLE_EQ(head.tilt(), -0.3);
  head.Step(0.05);
  EXPECT_DOUBLE_EQ(head.pan_velocity(), 0.0);
}

TEST(PanTilt, TheUrdfVelocityLimitWinsWhenSmaller) {
  PanTiltController head({-1.0, 1.0, 0.5}, kTilt, 1.0);
  EXPECT_DOUBLE_EQ(head.pan_speed_limit(), 0.5);
  EXPECT_DOUBLE_EQ(head.tilt_speed_limit(), 1.0);
  head.SetPanTarget(1.0);
  head.Step(1.0);
  EXPECT_DOUBLE_EQ(head.pan(), 0.5);
  EXPECT_DOUBLE_EQ(head.pan_velocity(), 0.5);
}

TEST(PanTilt, BadRangesAndOptionsAreRefused) {
  EXPECT_THROW(PanTiltController({1.0, -1.0, 0.0}, kTilt, 1.0), std::invalid_argument);
  EXPECT_THROW(PanTiltController(kPan, kTilt, 0.0), std::invalid_argument);
  PanTiltController head(kPan, kTilt, 1.0);
  EXPECT_THROW(head.Step(-0.1), std::invalid_argument);
  PanTiltOptions o;
  o.rate_hz = 0.0;
  EXPECT_THROW(o.Validate(), OptionError);
  auto reader = OptionReader::FromString("max_sped_rad_s: 2\n", "pan_tilt.yaml");
  EXPECT_THROW(PanTiltOptions::Load(reader), OptionError);
}

}  // namespace
}  // namespace stand_in_line::control
