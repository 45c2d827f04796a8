#include "stand_in_line/perception/stereo_matcher.h"

#include <algorithm>
#include <cmath>
#include <vector>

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

// A smooth random texture and the same texture shifted right by `shift` px (bilinear), so a
// scene point at column x of the left image is at x - shift in the right one.
void MakeSubPixelPair(double shift, cv::Mat* left, cv::Mat* right, uint64_t seed = 11) {
  cv::RNG rng(seed);
  cv::Mat noise(60, 120, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);  // features wide enough to interpolate
  cv::normalize(noise, noise, 0.0, 255.0, cv::NORM_MINMAX);
  noise.convertTo(*left, CV_8U);
  cv::Mat map_x(noise.size(), CV_32F);
  cv::Mat map_y(noise.size(), CV_32F);
  for (int r = 0; r < noise.rows; ++r) {
    for (int c = 0; c < noise.cols; ++c) {
      map_x.at<float>(r, c) = static_cast<float>(c + shift);
      map_y.at<float>(r, c) = static_cast<float>(r);
    }
  }
  cv::Mat shifted;
  cv::remap(noise, shifted, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  shifted.convertTo(*right, CV_8U);
}

TEST(RefineDisparity, MovesWholePixelDisparitiesToTheSubPixelShift) {
  for (const double shift : {3.3, 6.75, 10.5}) {
    cv::Mat left;
    cv::Mat right;
    MakeSubPixelPair(shift, &left, &right);
    // The matcher's guess: the nearest whole pixel (as pixel-locked SGBM gives).
    cv::Mat d(left.size(), CV_16SC1, cv::Scalar(16 * static_cast<int>(std::lround(shift))));
    RefineDisparity(left, right, 5, 2, 0.5, &d);
    std::vector<double> error;
    for (int r = 2; r < d.rows - 2; ++r) {
      for (int c = 16; c < d.cols - 2; ++c) {  // (left of 16 patches leave the right image)
        const int16_t v = d.at<int16_t>(r, c);
        ASSERT_GT(v, 0) << "row " << r << " col " << c;
        error.push_back(std::abs(v / 16.0 - shift));
      }
    }
    std::sort(error.begin(), error.end());
    // The guess was 0.3, 0.25 and 0.5 px off; measured after: medians 0.01-0.06, 90 % <= 0.08.
    EXPECT_LT(error[error.size() / 2], 0.08) << "shift " << shift;
    EXPECT_LT(error[error.size() * 9 / 10], 0.13) << "shift " << shift;
    // The border rows and columns the window does not fit in are left as they were.
    EXPECT_EQ(d.at<int16_t>(0, 60), 16 * std::lround(shift));
    EXPECT_EQ(d.at<int16_t>(30, d.cols - 1), 16 * std::lround(shift));
  }
}

TEST(RefineDisparity, DropsDisparitiesWhosePatchesDoNotMatch) {
  cv::Mat left;
  cv::Mat right;
  MakeSubPixelPair(4.0, &left, &right);
  cv::Mat unrelated;
  cv::Mat unused;
  MakeSubPixelPair(4.0, &unrelated, &unused, 12);  // another texture
  const auto dropped_fraction = [&](const cv::Mat& right_image) {
    cv::Mat d(left.size(), CV_16SC1, cv::Scalar(16 * 4));
    RefineDisparity(left, right_image, 5, 2, 0.5, &d);
    int dropped = 0;
    int total = 0;
    for (int r = 2; r < d.rows - 2; ++r) {
      for (int c = 10; c < d.cols - 2; ++c) {
        dropped += d.at<int16_t>(r, c) == -16;
        ++total;
      }
    }
    return static_cast<double>(dropped) / total;
  };
  EXPECT_EQ(dropped_fraction(right), 0.0);
  // Smooth patches of two random textures still correlate above 0.5 now and then.
  EXPECT_GT(dropped_fraction(unrelated), 0.6);
  // Off (-1): nothing is dropped, whatever the patches look like.
  cv::Mat kept(left.size(), CV_16SC1, cv::Scalar(16 * 4));
  RefineDisparity(left, unrelated, 5, 2, -1.0, &kept);
  EXPECT_EQ(cv::countNonZero(kept < 0), 0);
}

TEST(RefineDisparity, InvalidAndZeroDisparitiesStayAsTheyAre) {
  cv::Mat left;
  cv::Mat right;
  MakeSubPixelPair(5.0, &left, &right);
  cv::Mat d(left.size(), CV_16SC1, cv::Scalar(-16));
  d(cv::Rect(40, 20, 10, 10)).setTo(0);
  const cv::Mat before = d.clone();
  RefineDisparity(left, right, 5, 2, 0.5, &d);
  EXPECT_EQ(cv::countNonZero(d != before), 0);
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
