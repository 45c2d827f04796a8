#include "stand_in_line/perception/stereo_matcher.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace stand_in_line::perception {
namespace {

// A random-texture pair with a known constant disparity.
void MakePair(int disparity, cv::Mat* left, cv::Mat* right) {
  cv::RNG rng(7);
  cv::Mat noise(240, 320 + disparity, CV_8UC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(3, 3), 0.8);
  // A scene point at column x of the left image is at x - d in the right one.
  *left = noise(cv::Rect(0, 0, 320, 240)).clone();
  *right = noise(cv::Rect(disparity, 0, 320, 240)).clone();
}

double MedianValid(const cv::Mat& disparity16) {
  std::vector<float> v;
  for (int r = 20; r < disparity16.rows - 20; ++r) {
    for (int c = 120; c < disparity16.cols - 20; ++c) {
      const int16_t d = disparity16.at<int16_t>(r, c);
      if (d > 0) v.push_back(d / 16.0F);
    }
  }
  if (v.empty()) return -1;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(StereoMatcher, SgbmRecoversAKnownDisparity) {
  cv::Mat left;
  cv::Mat right;
  MakePair(24, &left, &right);
  StereoMatcherOptions o;
  o.num_disparities = 64;
  const cv::Mat d = StereoMatcher(o).Compute(left, right);
  EXPECT_EQ(d.type(), CV_16SC1);
  EXPECT_NEAR(MedianValid(d), 24.0, 0.25);
}

TEST(StereoMatcher, BmRecoversAKnownDisparity) {
  cv::Mat left;
  cv::Mat right;
  MakePair(17, &left, &right);
  StereoMatcherOptions o;
  o.algorithm = "bm";
  o.block_size = 9;
  o.num_disparities = 64;
  EXPECT_NEAR(MedianValid(StereoMatcher(o).Compute(left, right)), 17.0, 0.25);
}

TEST(StereoMatcher, BadImagesThrow) {
  cv::Mat left;
  cv::Mat right;
  MakePair(10, &left, &right);
  StereoMatcherOptions o;
  o.num_disparities = 64;
  const StereoMatcher m(o);
  ASSERT_NO_THROW(m.Compute(left, right));
  EXPECT_THROW(m.Compute(cv::Mat(), right), std::invalid_argument);
  EXPECT_THROW(m.Compute(left, right(cv::Rect(0, 0, 300, 240)).clone()), std::invalid_argument);
  cv::Mat wide16;
  left.convertTo(wide16, CV_16U);
  EXPECT_THROW(m.Compute(wide16, right), std::invalid_argument);
  EXPECT_THROW(
      m.Compute(left(cv::Rect(0, 0, 60, 240)).clone(), right(cv::Rect(0, 0, 60, 240)).clone()),
      std::invalid_argument);
}

TEST(StereoMatcher, PaddingGivesTheLeftColumnsDisparities) {
  cv::Mat left;
  cv::Mat right;
  MakePair(24, &left, &right);
  StereoMatcherOptions o;
  o.num_disparities = 64;
  const auto left_columns = [](const cv::Mat& d) {
    int valid = 0;
    for (int r = 20; r < d.rows - 20; ++r) {
      for (int c = 30; c < 60; ++c) valid += d.at<int16_t>(r, c) > 0 ? 1 : 0;
    }
    return valid;
  };
  o.pad_left = false;
  EXPECT_EQ(left_columns(StereoMatcher(o).Compute(left, right)), 0);  // OpenCV's blind strip
  o.pad_left = true;
  const cv::Mat d = StereoMatcher(o).Compute(left, right);
  EXPECT_GT(left_columns(d), 0.9 * 200 * 30);
  EXPECT_EQ(d.size(), left.size());
}

TEST(StereoMatcherOptions, AutomaticRangeCoversTheNearestSurface) {
  StereoCalibration c;
  c.fx = 400;
  c.baseline = 0.2;
  StereoMatcherOptions o;               // num_disparities 0: automatic
  EXPECT_EQ(o.DisparitiesFor(c), 112);  // 400 * 0.2 / 0.75 = 106.7 -> 112
  o.min_range_m = 1.5;
  EXPECT_EQ(o.DisparitiesFor(c), 64);  // 53.3 -> 64
  o.num_disparities = 48;
  EXPECT_EQ(o.DisparitiesFor(c), 48);
  cv::Mat left;
  cv::Mat right;
  MakePair(10, &left, &right);
  EXPECT_THROW(StereoMatcher(StereoMatcherOptions{}).Compute(left, right), std::invalid_argument);
}

TEST(StereoMatcherOptions, ValidationNamesTheKey) {
  StereoMatcherOptions o;
  o.num_disparities = 50;
  try {
    o.Validate();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("stereo.num_disparities"), std::string::npos);
  }
  o = {};
  o.algorithm = "svs";
  EXPECT_THROW(o.Validate(), OptionError);
  auto r = OptionReader::FromString("block_size: 4\n", "p.yaml: stereo");
  EXPECT_THROW(StereoMatcherOptions::Load(r), OptionError);
}

}  // namespace
}  // namespace stand_in_line::perception
