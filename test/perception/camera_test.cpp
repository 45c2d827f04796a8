#include "stand_in_line/perception/camera.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace stand_in_line::perception {
namespace {

namespace fs = std::filesystem;

class CameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sil_camera_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    calib_.width = 640;
    calib_.height = 480;
    calib_.fx = 400;
    calib_.fy = 400;
    calib_.cx = 320;
    calib_.cy = 240;
    calib_.baseline = 0.2;
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  fs::path dir_;
  StereoCalibration calib_;
};

TEST_F(CameraTest, RoundTripThroughCameraInfoFiles) {
  SaveCameraInfo(dir_ / "left.yaml", calib_.LeftInfo());
  SaveCameraInfo(dir_ / "right.yaml", calib_.RightInfo());
  const auto loaded = StereoCalibration::Load(dir_.string());
  EXPECT_EQ(loaded.width, 640);
  EXPECT_EQ(loaded.height, 480);
  EXPECT_DOUBLE_EQ(loaded.fx, 400);
  EXPECT_DOUBLE_EQ(loaded.cy, 240);
  EXPECT_NEAR(loaded.baseline, 0.2, 1e-12);
  EXPECT_NEAR(loaded.cx_offset, 0.0, 1e-12);
}

// The format camera_calibration writes (from a real ROS calibration file, values changed).
TEST_F(CameraTest, ReadsRosCalibrationFormatAndBaselineFromRightP) {
  const std::string common = R"(image_width: 320
image_height: 240
camera_matrix:
  rows: 3
  cols: 3
  data: [250.1, 0, 161.2, 0, 250.3, 119.8, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.1, 0.02, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
)";
  Write("left.yaml", "camera_name: narrow_stereo/left\n" + common +
                         "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [255.0, 0, 158.0, 0, "
                         "0, 255.0, 121.0, 0, 0, 0, 1, 0]\n");
  Write("right.yaml", "camera_name: narrow_stereo/right\n" + common +
                          "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [255.0, 0, 150.0, "
                          "-30.6, 0, 255.0, 121.0, 0, 0, 0, 1, 0]\n");
  const auto c = StereoCalibration::Load(dir_.string());
  EXPECT_NEAR(c.baseline, 0.12, 1e-12);  // -(-30.6) / 255
  EXPECT_NEAR(c.cx_offset, 8.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.fx, 255.0);
}

TEST_F(CameraTest, RejectsPairsThatAreNotRectified) {
  auto left = calib_.LeftInfo();
  auto right = calib_.RightInfo();
  auto bad = right;
  bad.P[5] = 410;  // different fy
  EXPECT_THROW(StereoCalibration::FromCameraInfo(left, bad), std::runtime_error);
  bad = right;
  bad.P[7] = 5;  // vertical baseline
  EXPECT_THROW(StereoCalibration::FromCameraInfo(left, bad), std::runtime_error);
  bad = right;
  bad.P[3] = 0;  // no baseline
  EXPECT_THROW(StereoCalibration::FromCameraInfo(left, bad), std::runtime_error);
  bad = right;
  bad.width = 320;
  EXPECT_THROW(StereoCalibration::FromCameraInfo(left, bad), std::runtime_error);
  bad = right;
  bad.P[6] = 250;  // rows not aligned
  EXPECT_THROW(StereoCalibration::FromCameraInfo(left, bad), std::runtime_error);
  EXPECT_NO_THROW(StereoCalibration::FromCameraInfo(left, right));
}

TEST_F(CameraTest, BadFilesNameTheProblem) {
  EXPECT_THROW(StereoCalibration::Load((dir_ / "missing").string()), std::runtime_error);
  Write("left.yaml", "image_width: 640\nimage_height: 480\n");
  try {
    LoadCameraInfo((dir_ / "left.yaml").string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos) << e.what();
  }
  Write("left.yaml", "image_width: [640\n");
  EXPECT_THROW(LoadCameraInfo((dir_ / "left.yaml").string()), std::runtime_error);
  Write("left.yaml",
        "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [1, 2]}\n"
        "projection_matrix: {rows: 3, cols: 4, data: [1,0,0,0,0,1,0,0,0,0,1,0]}\n");
  EXPECT_THROW(LoadCameraInfo((dir_ / "left.yaml").string()), std::runtime_error);
}

}  // namespace
}  // namespace stand_in_line::perception
