#include "stand_in_line/behavior/cup_detector.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

namespace stand_in_line::behavior {
namespace {

// Real camera images: two frames of OpenCV's stereo-calibration chessboard sequence
// (test/data/real/README.md). left01 and left02 are two shots of the board held differently
// (the scene changed).
const std::string kData = SIL_SOURCE_DIR "/test/data/real/";

cv::Mat Load(const std::string& name) {
  const std::string path = kData + name;
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "missing real test image " << path;
    return {};
  }
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) ADD_FAILURE() << "cannot read " << path;
  return image;
}

// The same image with Gaussian sensor noise of `sigma` grey levels.
cv::Mat WithNoise(const cv::Mat& image, double sigma) {
  cv::Mat noise(image.size(), CV_MAKETYPE(CV_32F, image.channels()));
  cv::theRNG().state = 12345;
  cv::randn(noise, 0.0, sigma);
  cv::Mat f;
  image.convertTo(f, CV_32F);
  cv::Mat out;
  cv::Mat(f + noise).convertTo(out, image.type());  // saturating
  return out;
}

TEST(CupDetector, RealImagesThatDifferAreAChange) {
  const cv::Mat a = Load("left01.jpg");
  const cv::Mat b = Load("left02.jpg");
  ASSERT_FALSE(a.empty() || b.empty());
  CupDetectorOptions o;
  CupDetector d(o);
  d.SetReference(a);
  const double fraction = d.ChangedFraction(b);
  EXPECT_GT(fraction, 2 * o.changed_fraction) << fraction;
  // Changed only after `consecutive_frames` changed frames in a row.
  for (int i = 1; i < o.consecutive_frames; ++i) EXPECT_FALSE(d.Update(b)) << i;
  EXPECT_TRUE(d.Update(b));
}

TEST(CupDetector, TheSameRealImageWithSensorNoiseIsNoChange) {
  const cv::Mat a = Load("left01.jpg");
  ASSERT_FALSE(a.empty());
  const cv::Mat noisy = WithNoise(a, 4.0);
  ASSERT_GT(cv::norm(noisy, a, cv::NORM_INF), 8.0);  // the noise is really there
  CupDetectorOptions o;
  CupDetector d(o);
  d.SetReference(a);
  const double fraction = d.ChangedFraction(noisy);
  EXPECT_LT(fraction, 0.2 * o.changed_fraction) << fraction;
  for (int i = 0; i < 2 * o.consecutive_frames; ++i) EXPECT_FALSE(d.Update(noisy));
}

TEST(CupDetector, TheBlurIsWhatKeepsStrongNoiseFromCounting) {
  // With heavy noise (sigma 15) an unblurred difference crosses the threshold often; the blur
  // averages it away. Shows the blur option matters.
  const cv::Mat a = Load("left01.jpg");
  ASSERT_FALSE(a.empty());
  const cv::Mat noisy = WithNoise(a, 15.0);
  CupDetectorOptions sharp;
  sharp.blur_kernel_px = 1;
  sharp.blur_sigma_px = 0;
  CupDetector without_blur(sharp);
  without_blur.SetReference(a);
  CupDetector with_blur{CupDetectorOptions{}};
  with_blur.SetReference(a);
  EXPECT_GT(without_blur.ChangedFraction(noisy), CupDetectorOptions{}.changed_fraction);
  EXPECT_LT(with_blur.ChangedFraction(noisy), CupDetectorOptions{}.changed_fraction);
}

TEST(CupDetector, AnUnchangedFrameResetsTheCount) {
  const cv::Mat a = Load("left01.jpg");
  const cv::Mat b = Load("left02.jpg");
  ASSERT_FALSE(a.empty() || b.empty());
  CupDetectorOptions o;
  o.consecutive_frames = 2;
  CupDetector d(o);
  d.SetReference(a);
  EXPECT_FALSE(d.Update(b));
  EXPECT_FALSE(d.Update(a));  // a hand passed by
  EXPECT_FALSE(d.Update(b));
  EXPECT_TRUE(d.Update(b));
}

TEST(CupDetector, ColourAndGreyFramesAreComparable) {
  const cv::Mat a = Load("left01.jpg");
  ASSERT_FALSE(a.empty());
  cv::Mat colour;
  cv::Mat planes[] = {a, a, a};
  cv::merge(planes, 3, colour);
  CupDetector d{CupDetectorOptions{}};
  d.SetReference(colour);
  EXPECT_LT(d.ChangedFraction(a), 1e-3);
}

TEST(CupDetector, BadImagesThrow) {
  CupDetector d{CupDetectorOptions{}};
  const cv::Mat grey(48, 64, CV_8UC1, cv::Scalar(100));
  EXPECT_THROW(d.ChangedFraction(grey), std::invalid_argument);  // no reference yet
  EXPECT_THROW(d.SetReference(cv::Mat()), std::invalid_argument);
  d.SetReference(grey);
  EXPECT_THROW(d.Update(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(d.Update(cv::Mat(40, 64, CV_8UC1, cv::Scalar(100))), std::invalid_argument);
  EXPECT_THROW(d.Update(cv::Mat(48, 64, CV_32FC1, cv::Scalar(100))), std::invalid_argument);
  EXPECT_THROW(d.Update(cv::Mat(48, 64, CV_8UC2, cv::Scalar(100))), std::invalid_argument);
  EXPECT_NO_THROW(d.Update(grey));
}

TEST(CupDetectorOptions, LoadsAndValidates) {
  auto r = OptionReader::FromString("pixel_threshold: 40\nconsecutive_frames: 2\n", "c.yaml");
  const auto o = CupDetectorOptions::Load(r);
  EXPECT_EQ(o.pixel_threshold, 40);
  EXPECT_EQ(o.consecutive_frames, 2);
  auto even = OptionReader::FromString("blur_kernel_px: 4\n", "c.yaml");
  EXPECT_THROW(CupDetectorOptions::Load(even), OptionError);
  auto unknown = OptionReader::FromString("treshold: 4\n", "c.yaml");
  EXPECT_THROW(CupDetectorOptions::Load(unknown), OptionError);
}

}  // namespace
}  // namespace stand_in_line::behavior
