// Runs `sil detect` end to end on the shipped sample and on bad input.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sil_runner.h"

namespace {

namespace fs = std::filesystem;
using stand_in_line::testing::Lines;
using stand_in_line::testing::ReadAll;
using stand_in_line::testing::RunSil;

const std::string kSample = std::string(SIL_SOURCE_DIR) + "/data/samples/two_people";

class DetectCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sil_detect_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
  }
  fs::path dir_;
};

TEST_F(DetectCommand, HelpPrintsUsage) {
  const auto run = RunSil("detect --help");
  EXPECT_EQ(run.code, 0);
  EXPECT_NE(run.out.find("--calib"), std::string::npos);
  EXPECT_NE(RunSil("--help").out.find("detect"), std::string::npos);
}

TEST_F(DetectCommand, DetectsTheSamplePeopleAndWritesJsonAndOverlay) {
  const auto run =
      RunSil("detect --left " + kSample + "/left.png --right " + kSample + "/right.png --calib " +
             kSample + " --json " + Path("out.json") + " --overlay " + Path("overlay.png") +
             " --truth " + kSample + "/truth.json");
  ASSERT_EQ(run.code, 0) << run.err;
  const auto doc = nlohmann::json::parse(run.out);
  EXPECT_EQ(doc, nlohmann::json::parse(ReadAll(Path("out.json"))));
  const auto truth = nlohmann::json::parse(ReadAll(kSample + "/truth.json")).at("people");
  const auto& people = doc.at("people");
  ASSERT_EQ(people.size(), truth.size());
  for (const auto& t : truth) {
    bool matched = false;
    for (const auto& p : people) {
      for (const char* key : {"x", "y", "facing", "head_height", "chest_height", "points"}) {
        ASSERT_TRUE(p.contains(key)) << key;
      }
      const double d = std::hypot(p["x"].get<double>() - t["x"].get<double>(),
                                  p["y"].get<double>() - t["y"].get<double>());
      const double df =
          std::remainder(p["facing"].get<double>() - t["facing"].get<double>(), 2 * M_PI);
      if (d < 0.05 && std::abs(df) < 20 * M_PI / 180) matched = true;
    }
    EXPECT_TRUE(matched) << t.dump();
  }
  for (const char* stage :
       {"stereo", "distance_map", "smoothing", "clustering", "landmarks", "hough", "orientation"}) {
    EXPECT_TRUE(doc.at("timing_ms").contains(stage)) << stage;
  }
  const cv::Mat overlay = cv::imread(Path("overlay.png"));
  ASSERT_FALSE(overlay.empty());
  EXPECT_GT(overlay.cols, overlay.rows);  // top view beside the disparity image
}

TEST_F(DetectCommand, AcceptsADisparityImageInstead) {
  // Disparity written by OpenCV's convention (16-bit, 1/16 px): the detector must read it back.
  const auto pair = RunSil("detect --left " + kSample + "/left.png --right " + kSample +
                           "/right.png --calib " + kSample);
  ASSERT_EQ(pair.code, 0) << pair.err;
  // A flat plane at 2 m: 40 px at f = 400, b = 0.2 -> 640 in 1/16 px; no people in it.
  cv::Mat plane(480, 640, CV_16UC1, cv::Scalar(640));
  ASSERT_TRUE(cv::imwrite(Path("plane.png"), plane));
  const auto run = RunSil("detect --disparity " + Path("plane.png") + " --calib " + kSample);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(nlohmann::json::parse(run.out).at("people").empty());
}

TEST_F(DetectCommand, BadInputGivesOneLineAndNonZero) {
  // A calibration whose right camera is shifted vertically: not rectified.
  fs::create_directories(dir_ / "unrectified");
  fs::copy_file(kSample + "/left.yaml", dir_ / "unrectified/left.yaml");
  std::string right = ReadAll(kSample + "/right.yaml");
  const auto at = right.find("projection_matrix");
  ASSERT_NE(at, std::string::npos);
  right = right.substr(0, at) +
          "projection_matrix: {rows: 3, cols: 4, data: [400, 0, 320, -80, 0, 400, 240, 12, 0, 0, "
          "1, 0]}\n";
  Write("unrectified/right.yaml", right);
  cv::Mat small(240, 320, CV_8UC1, cv::Scalar(100));
  ASSERT_TRUE(cv::imwrite(Path("small.png"), small));
  Write("not_an_image.png", "hello");
  Write("empty.png", "");
  Write("unknown_key.yaml", "clustering: {tolerance_m: 0.05, min_pionts: 100}\n");
  Write("out_of_range.yaml", "smoothing: {max_gap_m: -1}\n");
  const std::string pair = "--left " + kSample + "/left.png --right " + kSample + "/right.png";
  const std::string calib = " --calib " + kSample;
  const struct {
    std::string args;
    std::string mention;
  } cases[] = {
      {"--left /nonexistent.png --right " + kSample + "/right.png" + calib, "/nonexistent.png"},
      {pair + " --calib /nonexistent_dir", "/nonexistent_dir/left.yaml"},
      {"--left " + kSample + "/left.png --right " + Path("small.png") + calib, "differ in size"},
      {"--left " + Path("not_an_image.png") + " --right " + kSample + "/right.png" + calib,
       "not a readable image"},
      {"--left " + Path("empty.png") + " --right " + kSample + "/right.png" + calib,
       "not a readable image"},
      {pair + " --calib " + Path("unrectified"), "not a rectified"},
      {pair + calib + " --config " + Path("unknown_key.yaml"), "clustering.min_pionts"},
      {pair + calib + " --config " + Path("out_of_range.yaml"), "smoothing.max_gap_m"},
      {pair + calib + " --config /nonexistent.yaml", "/nonexistent.yaml"},
      {pair + calib + " --tilt abc", "--tilt"},
      {pair + calib + " --frobnicate 1", "--frobnicate"},
      {pair, "--calib"},
      {"--left " + kSample + "/left.png" + calib, "--right"},
      {"--disparity " + kSample + "/left.png" + calib, "16-bit"},
      {pair + calib + " --overlay /nonexistent_dir/o.png", "/nonexistent_dir/o.png"},
      {"--left " + Path("small.png") + " --right " + Path("small.png") + calib, "calibration"},
  };
  for (const auto& c : cases) {
    const auto run = RunSil("detect " + c.args);
    EXPECT_NE(run.code, 0) << c.args;
    EXPECT_LT(run.code, 128) << "crashed: " << c.args;
    EXPECT_EQ(Lines(run.err), 1) << c.args << ": " << run.err;
    EXPECT_NE(run.err.find(c.mention), std::string::npos) << c.args << ": " << run.err;
  }
  EXPECT_EQ(RunSil("frobnicate").code, 2);
}

}  // namespace
