#include "stand_in_line/sim/robot_model.h"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include "stand_in_line/common/options.h"

namespace stand_in_line::sim {
namespace {

const std::string kUrdf = std::string(SIL_SOURCE_DIR) + "/urdf/xavier.urdf";
const std::string kSensors = std::string(SIL_SOURCE_DIR) + "/urdf/xavier_sensors.yaml";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The shipped URDF with `from` replaced by `to` (which must occur).
std::string EditedUrdf(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadText(kUrdf);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return WriteTemp(name, text);
}

// The shipped URDF without link `name` and the joint that attaches it.
std::string WithoutLink(const std::string& file, const std::string& name) {
  const std::regex link(R"(<link name=")" + name + R"("/>\s*<joint name=")" + name +
                        R"(_joint"[\s\S]*?</joint>)");
  const std::string text = ReadText(kUrdf);
  const std::string edited = std::regex_replace(text, link, "");
  EXPECT_NE(edited, text) << name;
  return WriteTemp(file, edited);
}

// Expects Load to throw a message containing `part`.
void ExpectLoadError(const std::string& urdf, const std::string& yaml, const std::string& part) {
  try {
    RobotModel::Load(urdf, yaml);
    ADD_FAILURE() << "no error, expected one mentioning '" << part << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(RobotModel, BaseIsTheTwentyFourInchCylinder) {
  const RobotModel model = RobotModel::Load(kUrdf, kSensors);
  EXPECT_NEAR(model.BaseRadius(), 0.305, 1e-9);  // 24 inch diameter (paper, Sec. 4)
}

TEST(RobotModel, TwentyFourSonarsEvenlyAroundTheBaseFacingOutward) {
  const RobotModel model = RobotModel::Load(kUrdf, kSensors);
  ASSERT_EQ(model.Sonars().size(), 24u);
  for (int i = 0; i < 24; ++i) {
    const SensorMount& s = model.Sonars()[i];
    EXPECT_EQ(s.link, "sonar_" + std::to_string(i));
    const double expected = 2.0 * M_PI * i / 24.0;
    EXPECT_NEAR(std::remainder(s.yaw - expected, 2.0 * M_PI), 0.0, 1e-6) << i;
    // On the base's skin, facing away from the centre.
    EXPECT_NEAR(s.position.head<2>().norm(), model.BaseRadius(), 1e-3) << i;
    const double bearing = std::atan2(s.position.y(), s.position.x());
    EXPECT_NEAR(std::remainder(bearing - s.yaw, 2.0 * M_PI), 0.0, 1e-5) << i;
    EXPECT_NEAR(s.position.z(), 0.30, 0.05) << i;
  }
}

TEST(RobotModel, LaserPointsForwardAtLegHeight) {
  const RobotModel model = RobotModel::Load(kUrdf, kSensors);
  EXPECT_EQ(model.Laser().link, "laser");
  EXPECT_NEAR(model.Laser().yaw, 0.0, 1e-9);
  EXPECT_GT(model.Laser().position.x(), 0.0);
  EXPECT_NEAR(model.Laser().position.y(), 0.0, 1e-9);
  EXPECT_NEAR(model.Laser().position.z(), 0.45, 0.1);
  EXPECT_DOUBLE_EQ(model.SensorOptions().laser.fov_deg, 30.0);  // paper, Sec. 4
}

TEST(RobotModel, StereoCamerasTwentyCentimetresApartOnTheHead) {
  const RobotModel model = RobotModel::Load(kUrdf, kSensors);
  const Eigen::Isometry3d left = model.CameraLeft();
  const Eigen::Isometry3d right = model.CameraRight();
  EXPECT_NEAR((left.translation() - right.translation()).norm(), 0.20, 1e-9);
  EXPECT_GT(left.translation().y(), right.translation().y());  // left is +y (REP-103)
  EXPECT_NEAR(left.translation().z(), 1.35, 0.1);
  EXPECT_TRUE(left.linear().isApprox(Eigen::Matrix3d::Identity()));
}

TEST(RobotModel, OpticalFramesLookAlongTheCameraAxis) {
  // The images' frames (ROS camera convention): z = the camera body's x (forward), x = its -y
  // (right), y = its -z (down).
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kUrdf);
  ASSERT_TRUE(model);
  for (const std::string side : {"left", "right"}) {
    const urdf::JointConstSharedPtr joint = model->getJoint("camera_" + side + "_optical_joint");
    ASSERT_TRUE(joint) << side;
    EXPECT_EQ(joint->parent_link_name, "camera_" + side);
    EXPECT_EQ(joint->child_link_name, "camera_" + side + "_optical");
    const urdf::Pose& pose = joint->parent_to_joint_origin_transform;
    EXPECT_NEAR(pose.position.x * pose.position.x + pose.position.y * pose.position.y +
                    pose.position.z * pose.position.z,
                0.0, 1e-18);
    const auto expect = [&](const urdf::Vector3& axis, double x, double y, double z) {
      const urdf::Vector3 v = pose.rotation * axis;
      EXPECT_NEAR(v.x, x, 1e-9) << side;
      EXPECT_NEAR(v.y, y, 1e-9) << side;
      EXPECT_NEAR(v.z, z, 1e-9) << side;
    };
    expect(urdf::Vector3(0, 0, 1), 1, 0, 0);
    expect(urdf::Vector3(1, 0, 0), 0, -1, 0);
    expect(urdf::Vector3(0, 1, 0), 0, 0, -1);
  }
}

TEST(RobotModel, PanTurnsAndTiltPitchesTheCameras) {
  const RobotModel model = RobotModel::Load(kUrdf, kSensors);
  const Eigen::Isometry3d panned = model.CameraLeft(M_PI / 2.0, 0.0);
  const Eigen::Vector3d view = panned.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(view.y(), 1.0, 1e-9);  // looking left
  // After a quarter pan the left camera sits behind the head centre (its +y is now -x).
  EXPECT_LT(panned.translation().x(), 0.0);
  const double down = 0.5;
  ASSERT_LT(down, model.TiltLimits().upper);
  const Eigen::Vector3d tilted = model.CameraLeft(0.0, down).linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(tilted.z(), -std::sin(down), 1e-9);  // positive tilt looks down
}

TEST(RobotModel, HeadLimitsComeFromTheUrdfAndAreEnforced) {
  const RobotModel model = RobotModel::Load(kUrdf, kSensors);
  EXPECT_LT(model.PanLimits().lower, 0.0);
  EXPECT_GT(model.PanLimits().upper, 0.0);
  EXPECT_LT(model.TiltLimits().lower, 0.0);
  EXPECT_GT(model.TiltLimits().upper, 0.0);
  EXPECT_THROW(model.CameraLeft(model.PanLimits().upper + 0.01, 0.0), std::out_of_range);
  EXPECT_THROW(model.CameraRight(0.0, model.TiltLimits().lower - 0.01), std::out_of_range);

  const std::string edited = EditedUrdf("pan_limits.urdf", R"(lower="-2.775" upper="2.775")",
                                        R"(lower="-1.5" upper="1.0")");
  const RobotModel changed = RobotModel::Load(edited, kSensors);
  EXPECT_DOUBLE_EQ(changed.PanLimits().lower, -1.5);
  EXPECT_DOUBLE_EQ(changed.PanLimits().upper, 1.0);
}

TEST(RobotModel, ChangeTheUrdfAndTheSensorMoves) {
  const std::string laser = EditedUrdf("laser_moved.urdf", R"(<origin xyz="0.30 0 0.45")",
                                       R"(<origin xyz="0.20 0.05 0.60")");
  const RobotModel model = RobotModel::Load(laser, kSensors);
  EXPECT_NEAR(model.Laser().position.x(), 0.20, 1e-9);
  EXPECT_NEAR(model.Laser().position.y(), 0.05, 1e-9);
  EXPECT_NEAR(model.Laser().position.z(), 0.60, 1e-9);

  std::string text = ReadText(kUrdf);
  text = std::regex_replace(text, std::regex(R"(radius="0\.305")"), R"(radius="0.40")");
  const RobotModel wider = RobotModel::Load(WriteTemp("wider.urdf", text), kSensors);
  EXPECT_NEAR(wider.BaseRadius(), 0.40, 1e-9);
}

TEST(RobotModel, BadFilesAreErrorsNamingTheProblem) {
  ExpectLoadError("/nonexistent/xavier.urdf", kSensors, "cannot open");
  ExpectLoadError(WriteTemp("garbage.urdf", "<robot><link"), kSensors, "not a valid URDF");
  ExpectLoadError(WithoutLink("edit_a.urdf", "laser"), kSensors, "missing link 'laser'");
  ExpectLoadError(WithoutLink("edit_b.urdf", "sonar_0"), kSensors, "missing link 'sonar_0'");
  std::string text = ReadText(kUrdf);
  text = std::regex_replace(text, std::regex(R"(<cylinder radius="0\.305" length="0\.80"/>)"),
                            R"(<box size="0.6 0.6 0.8"/>)");
  ExpectLoadError(WriteTemp("edit_c.urdf", text), kSensors, "must be a cylinder");
  ExpectLoadError(EditedUrdf("edit_d.urdf", R"(name="pan_joint" type="revolute")",
                             R"(name="pan_joint" type="continuous")"),
                  kSensors, "joint 'pan_joint' must be revolute");
}

TEST(RobotModel, BadSensorOptionsAreErrorsNamingTheKey) {
  ExpectLoadError(kUrdf, "/nonexistent/sensors.yaml", "cannot open");
  ExpectLoadError(kUrdf, WriteTemp("typo.yaml", "laser: {fov_dge: 30}\n"), "laser.fov_dge");
  ExpectLoadError(kUrdf, WriteTemp("beams.yaml", "laser: {beams: 1}\n"), "laser.beams");
  ExpectLoadError(kUrdf, WriteTemp("noise.yaml", "sonar: {noise_sigma_m: -1}\n"),
                  "sonar.noise_sigma_m");
}

}  // namespace
}  // namespace stand_in_line::sim
