#include "stand_in_line/perception/distance_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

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

// A depth camera's image gives the same grid as the disparity of the same scene (d = f b / Z).
TEST(DistanceMap, DepthImageIsTheSameGridAsItsDisparity) {
  const auto calib = Calib();
  cv::Mat disparity(240, 320, CV_16SC1, cv::Scalar(0));
  cv::Mat depth_mm(240, 320, CV_16UC1, cv::Scalar(0));
  cv::Mat depth_m(240, 320, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  // A slanted surface, 1.6 m at the left edge to 3.2 m at the right; Z chosen so that the
  // disparity is a whole 1/16 px.
  for (int v = 20; v < 220; ++v) {
    for (int u = 0; u < 320; ++u) {
      const int fixed = static_cast<int>(std::lround(16.0 * (25.0 - 12.5 * u / 320.0)));
      const double z = calib.fx * calib.baseline / (fixed / 16.0);
      disparity.at<int16_t>(v, u) = static_cast<int16_t>(fixed);
      depth_mm.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(1000.0 * z));
      depth_m.at<float>(v, u) = static_cast<float>(z);
    }
  }
  depth_m.at<float>(100, 100) = std::numeric_limits<float>::infinity();  // REP-118: too far
  CameraMount mount;
  mount.height_m = 1.3;
  mount.tilt_rad = 0.1;
  const DistanceMapBuilder builder({});
  const auto from_disparity = builder.Build(disparity, calib, mount);
  const auto from_mm = builder.BuildFromDepth(depth_mm, calib.Left(), mount);
  const auto from_m = builder.BuildFromDepth(depth_m, calib.Left(), mount);
  ASSERT_GT(from_disparity.Occupied(), 5000U);
  for (const auto* map : {&from_mm, &from_m}) {
    ASSERT_EQ(map->depth.size(), from_disparity.depth.size());
    size_t same = 0, both = 0;
    for (size_t i = 0; i < map->depth.size(); ++i) {
      const float a = from_disparity.depth[i];
      const float b = map->depth[i];
      if (a > 0.0F && b > 0.0F) {
        ++both;
        EXPECT_NEAR(a, b, 0.01);  // millimetre rounding moves pixels between cells
      }
      same += (a > 0.0F) == (b > 0.0F) ? 1 : 0;
    }
    // Millimetre rounding moves a few pixels across cell borders.
    EXPECT_GT(static_cast<double>(same), 0.999 * map->depth.size());
    EXPECT_GT(both, 5000U);
  }
  EXPECT_THROW(builder.BuildFromDepth(cv::Mat(240, 320, CV_8UC1), calib.Left(), mount),
               std::invalid_argument);
  EXPECT_THROW(builder.BuildFromDepth(cv::Mat(100, 100, CV_16UC1), calib.Left(), mount),
               std::invalid_argument);
}

// A rolled camera: the floor point straight below the optical centre's ray stays at height 0.
TEST(DistanceMap, RollTurnsTheImageBackLevel) {
  const auto calib = Calib();
  CameraMount mount;
  mount.height_m = 1.2;
  mount.roll_rad = 0.2;
  mount.tilt_rad = 0.15;
  // A point 3 m ahead, 0.5 m to the left, 1.0 m above the floor, in the rolled and tilted
  // optical frame: down = (sin r cos t, cos r cos t, sin t), forward and left likewise.
  const double ct = std::cos(mount.tilt_rad), st = std::sin(mount.tilt_rad);
  const double cr = std::cos(mount.roll_rad), sr = std::sin(mount.roll_rad);
  const Eigen::Vector3d down(sr * ct, cr * ct, st);
  const Eigen::Vector3d forward(-sr * st, -cr * st, ct);
  const Eigen::Vector3d left(-cr, sr, 0.0);
  const Eigen::Vector3d p = 3.0 * forward + 0.5 * left + (1.2 - 1.0) * down;
  const int u = static_cast<int>(std::lround(calib.cx + calib.fx * p.x() / p.z()));
  const int v = static_cast<int>(std::lround(calib.cy + calib.fy * p.y() / p.z()));
  cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.0F));
  depth.at<float>(v, u) = static_cast<float>(p.z());
  const auto map = DistanceMapBuilder({}).BuildFromDepth(depth, calib.Left(), mount);
  ASSERT_GE(map.Occupied(), 1U);  // a pixel at 3 m covers 1.5 cm: a few cells
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      if (map.at(r, c) <= 0.0F) continue;
      const auto q = map.Point(r, c);
      EXPECT_NEAR(q.x(), 3.0, 0.03);  // the pixel's rounding and footprint
      EXPECT_NEAR(q.y(), 0.5, 0.03);
      EXPECT_NEAR(q.z(), 1.0, 0.03);
    }
  }
}

// The mount from a camera's pose in the base frame (tf's base_link -> optical frame): a point of
// the base frame, seen by a camera posed by Eigen's own rotations (not by the map's formulas),
// lands in the distance map where it is, for a fixed camera on a mast tilted down, a pan-tilt
// head turned and tilted up, and a camera rolled on its mount.
TEST(DistanceMap, MountFromOpticalPosePutsPointsWhereTheyAre) {
  const auto calib = Calib();
  // A level camera's optical frame in the base: x right = -y, y down = -z, z forward = +x.
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  struct Case {
    double pan, tilt, roll;  // [rad] tilt positive = down (REP-103: +pitch about y)
    Eigen::Vector3d target;  // [m] in the base frame
  };
  const std::vector<Case> cases = {{0.0, 0.26, 0.0, {3.3, 0.4, 0.9}},
                                   {0.5, -0.12, 0.0, {2.4, 1.6, 1.5}},
                                   {-0.3, 0.1, 0.15, {2.8, -0.6, 1.1}},
                                   {0.0, 0.0, -0.2, {2.0, 0.2, 1.3}}};
  for (const Case& k : cases) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.3, 0.1, 1.25);
    pose.linear() = (Eigen::AngleAxisd(k.pan, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(k.tilt, Eigen::Vector3d::UnitY()))
                        .toRotationMatrix() *
                    level * Eigen::AngleAxisd(k.roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const CameraMount mount = MountFromOpticalPose(pose);
    EXPECT_NEAR(mount.height_m, 1.25, 1e-9);
    EXPECT_NEAR(mount.pan_rad, k.pan, 1e-9);
    EXPECT_NEAR(mount.tilt_rad, k.tilt, 1e-9);
    EXPECT_NEAR(mount.roll_rad, k.roll, 1e-9);  // about the optical axis, as Eigen turns it
    const Eigen::Vector3d p = pose.inverse() * k.target;  // in the optical frame
    ASSERT_GT(p.z(), 0.5);
    const int u = static_cast<int>(std::lround(calib.cx + calib.fx * p.x() / p.z()));
    const int v = static_cast<int>(std::lround(calib.cy + calib.fy * p.y() / p.z()));
    ASSERT_TRUE(u >= 0 && u < 320 && v >= 0 && v < 240) << u << "," << v;
    cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(0.0F));
    depth.at<float>(v, u) = static_cast<float>(p.z());
    const auto map = DistanceMapBuilder({}).BuildFromDepth(depth, calib.Left(), mount);
    ASSERT_GE(map.Occupied(), 1U);
    for (int r = 0; r < map.rows; ++r) {
      for (int c = 0; c < map.cols; ++c) {
        if (map.at(r, c) <= 0.0F) continue;
        // The map is in the frame on the floor under the camera, aligned with the base.
        const Eigen::Vector3d q = map.Point(r, c) + Eigen::Vector3d(0.3, 0.1, 0.0);
        EXPECT_NEAR(q.x(), k.target.x(), 0.04) << "pan " << k.pan << " tilt " << k.tilt;
        EXPECT_NEAR(q.y(), k.target.y(), 0.04) << "pan " << k.pan << " tilt " << k.tilt;
        EXPECT_NEAR(q.z(), k.target.z(), 0.04) << "pan " << k.pan << " tilt " << k.tilt;
      }
    }
  }
}

TEST(DistanceMap, MountFromOpticalPoseRefusesWhatIsNotACameraPose) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // optical z up: looking at the ceiling
  pose.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  EXPECT_THROW(MountFromOpticalPose(pose), std::invalid_argument);
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  pose.linear() = level;
  EXPECT_NO_THROW(MountFromOpticalPose(pose));
  pose.linear() = 2.0 * level;  // not a rotation
  EXPECT_THROW(MountFromOpticalPose(pose), std::invalid_argument);
  pose.linear() = -level;  // a reflection
  EXPECT_THROW(MountFromOpticalPose(pose), std::invalid_argument);
  pose.linear() = level * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_THROW(MountFromOpticalPose(pose), std::invalid_argument);  // upside down
  pose.linear() = level;
  pose.translation().z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(MountFromOpticalPose(pose), std::invalid_argument);
  pose.translation().z() = -0.5;  // below the floor
  EXPECT_THROW(MountFromOpticalPose(pose), std::invalid_argument);
}

// A mount the grid cannot be built for is an error naming the field, never an out-of-bounds
// cell: a NaN tilt once indexed the grid with INT_MIN.
TEST(DistanceMap, RefusesAMountThatIsNotFiniteOrOutOfRange) {
  const auto calib = Calib();
  const cv::Mat disparity(240, 320, CV_16SC1, cv::Scalar(20 * 16));
  const cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(2.0F));
  const DistanceMapBuilder builder({});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    double CameraMount::*member;
    double value;
  };
  const std::vector<Case> cases = {
      {"tilt_rad", &CameraMount::tilt_rad, nan},  {"tilt_rad", &CameraMount::tilt_rad, inf},
      {"tilt_rad", &CameraMount::tilt_rad, -inf}, {"tilt_rad", &CameraMount::tilt_rad, M_PI / 2},
      {"tilt_rad", &CameraMount::tilt_rad, -2.0}, {"pan_rad", &CameraMount::pan_rad, nan},
      {"pan_rad", &CameraMount::pan_rad, inf},    {"pan_rad", &CameraMount::pan_rad, 1e300},
      {"roll_rad", &CameraMount::roll_rad, nan},  {"roll_rad", &CameraMount::roll_rad, 3.0},
      {"height_m", &CameraMount::height_m, nan},  {"height_m", &CameraMount::height_m, 0.0},
      {"height_m", &CameraMount::height_m, -1.0}, {"height_m", &CameraMount::height_m, 1e9},
  };
  for (const Case& c : cases) {
    CameraMount mount;
    mount.*c.member = c.value;
    SCOPED_TRACE(std::string(c.field) + " = " + std::to_string(c.value));
    for (int input = 0; input < 2; ++input) {
      try {
        if (input == 0) {
          builder.Build(disparity, calib, mount);
        } else {
          builder.BuildFromDepth(depth, calib.Left(), mount);
        }
        ADD_FAILURE() << "accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
      }
    }
  }
  // Within range, the extremes of the head's joints build as before.
  CameraMount mount;
  mount.tilt_rad = 0.82;
  mount.pan_rad = -2.775;
  EXPECT_NO_THROW(builder.Build(disparity, calib, mount));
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
