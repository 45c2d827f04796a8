// Node-interface test of stereo_vision: a published image pair gives people; a bad
// image (encoding, size) is a logged error and the node stays up; the thresholds change at run
// time through dynamic_reconfigure; timings go to /diagnostics. Run by test/ros/stereo_vision.test.

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>
#include <visualization_msgs/MarkerArray.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rostest_util.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/perception/person.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line_msgs/PersonArray.h"

namespace stand_in_line_ros {
namespace {

using stand_in_line::perception::DetectedPerson;
using testing::LogRecorder;
using testing::SpinUntil;

const std::string kSample = std::string(SIL_SOURCE_DIR) + "/data/samples/two_people";
const std::string kNode = "/stereo_vision";

class StereoVisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    left_pub_ = nh_.advertise<sensor_msgs::Image>("left/image_rect", 2);
    right_pub_ = nh_.advertise<sensor_msgs::Image>("right/image_rect", 2);
    left_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("left/camera_info", 2);
    right_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("right/camera_info", 2);
    people_sub_ = nh_.subscribe("people", 10, &StereoVisionTest::OnPeople, this);
    markers_sub_ = nh_.subscribe("people_markers", 10, &StereoVisionTest::OnMarkers, this);
    diagnostics_sub_ = nh_.subscribe("/diagnostics", 10, &StereoVisionTest::OnDiagnostics, this);
    left_ = cv::imread(kSample + "/left.png", cv::IMREAD_GRAYSCALE);
    right_ = cv::imread(kSample + "/right.png", cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(left_.empty());
    ASSERT_FALSE(right_.empty());
    std_msgs::Header h;
    h.frame_id = "camera_left";
    left_info_ = ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/left.yaml"), h);
    h.frame_id = "camera_right";
    right_info_ = ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/right.yaml"), h);
    ASSERT_TRUE(SpinUntil(
        [this] {
          return left_pub_.getNumSubscribers() > 0 && right_pub_.getNumSubscribers() > 0 &&
                 left_info_pub_.getNumSubscribers() > 0 &&
                 right_info_pub_.getNumSubscribers() > 0 && people_sub_.getNumPublishers() > 0 &&
                 markers_sub_.getNumPublishers() > 0;
        },
        30.0))
        << "stereo_vision did not connect";
    ASSERT_TRUE(log_.WaitConnected(10.0));
  }

  // Publishes a pair with the sample's camera_info, stamped `stamp`.
  void Publish(const sensor_msgs::Image& left, const sensor_msgs::Image& right, ros::Time stamp) {
    sensor_msgs::Image l = left;
    sensor_msgs::Image r = right;
    sensor_msgs::CameraInfo li = left_info_;
    sensor_msgs::CameraInfo ri = right_info_;
    l.header.stamp = r.header.stamp = li.header.stamp = ri.header.stamp = stamp;
    left_info_pub_.publish(li);
    right_info_pub_.publish(ri);
    left_pub_.publish(l);
    right_pub_.publish(r);
  }

  sensor_msgs::Image Image(const cv::Mat& m, const std::string& frame) {
    std_msgs::Header h;
    h.frame_id = frame;
    return ToRos(m, h);
  }

  // Publishes the sample pair and returns the people detected in it (nullopt on a time-out).
  std::optional<stand_in_line_msgs::PersonArray> DetectSample(ros::Time stamp) {
    Publish(Image(left_, "camera_left"), Image(right_, "camera_right"), stamp);
    const bool got = SpinUntil([&] { return Latest(stamp).has_value(); }, 30.0);
    return got ? Latest(stamp) : std::nullopt;
  }

  std::optional<stand_in_line_msgs::PersonArray> Latest(ros::Time stamp) const {
    for (const auto& p : people_) {
      if (p.header.stamp == stamp) return p;
    }
    return std::nullopt;
  }

  bool SetParameter(const std::string& name, int value) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::IntParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.ints.push_back(p);
    return ros::service::waitForService(kNode + "/set_parameters", ros::Duration(10.0)) &&
           ros::service::call(kNode + "/set_parameters", srv);
  }

  void OnPeople(const stand_in_line_msgs::PersonArray& msg) { people_.push_back(msg); }
  void OnMarkers(const visualization_msgs::MarkerArray& msg) { markers_.push_back(msg); }
  void OnDiagnostics(const diagnostic_msgs::DiagnosticArray& msg) { diagnostics_.push_back(msg); }

  ros::NodeHandle nh_;
  LogRecorder log_{nh_};
  ros::Publisher left_pub_, right_pub_, left_info_pub_, right_info_pub_;
  ros::Subscriber people_sub_, markers_sub_, diagnostics_sub_;
  cv::Mat left_, right_;
  sensor_msgs::CameraInfo left_info_, right_info_;
  std::vector<stand_in_line_msgs::PersonArray> people_;
  std::vector<visualization_msgs::MarkerArray> markers_;
  std::vector<diagnostic_msgs::DiagnosticArray> diagnostics_;
};

// The sample's two people (truth.json) come out of the node within the accuracy the detector
// has on rendered scenes (README: within 5 cm and 20 deg), with the Figure 8 markers and the
// stage timings.
TEST_F(StereoVisionTest, PublishedPairGivesThePeople) {
  const ros::Time stamp(100.0);
  const auto people = DetectSample(stamp);
  ASSERT_TRUE(people.has_value()) << "no PersonArray for the sample pair";
  EXPECT_EQ(people->header.frame_id, "base_link");

  std::ifstream file(kSample + "/truth.json");
  const auto truth =
      stand_in_line::perception::PeopleFromJson(nlohmann::json::parse(file)["people"]);
  ASSERT_EQ(people->people.size(), truth.size());
  for (const DetectedPerson& t : truth) {
    const stand_in_line_msgs::Person* match = nullptr;
    for (const auto& p : people->people) {
      if (std::hypot(p.position.x - t.x, p.position.y - t.y) < 0.05) match = &p;
    }
    ASSERT_NE(match, nullptr) << "nobody within 5 cm of (" << t.x << ", " << t.y << ")";
    EXPECT_LT(std::abs(stand_in_line::WrapAngle(match->facing - t.facing)), 20.0 * M_PI / 180.0);
    EXPECT_NEAR(match->head_height, t.head_height, 0.05);
    EXPECT_GT(match->confidence, 0.0);
    EXPECT_LE(match->confidence, 1.0);
    EXPECT_GT(match->covariance[0], 0.0);
    EXPECT_GT(match->covariance[4], 0.0);
    EXPECT_GT(match->covariance[8], 0.0);
    EXPECT_GT(match->points, 0u);
  }

  // Markers: a DELETEALL, then a chest ellipse, a head circle and a facing arrow per person.
  ASSERT_TRUE(SpinUntil([this] { return !markers_.empty(); }, 5.0));
  const auto& markers = markers_.back().markers;
  ASSERT_EQ(markers.size(), 1 + 3 * truth.size());
  EXPECT_EQ(markers[0].action, visualization_msgs::Marker::DELETEALL);
  int chest = 0, head = 0, arrow = 0;
  for (const auto& m : markers) {
    if (m.ns == "chest" && m.type == visualization_msgs::Marker::LINE_STRIP) ++chest;
    if (m.ns == "head" && m.type == visualization_msgs::Marker::LINE_STRIP) ++head;
    if (m.ns == "facing" && m.type == visualization_msgs::Marker::ARROW) ++arrow;
  }
  EXPECT_EQ(chest, 2);
  EXPECT_EQ(head, 2);
  EXPECT_EQ(arrow, 2);

  // Diagnostics: the stage timings and the count.
  // (The per-frame "detection" status, not the updater's periodic "camera" one.)
  const auto detection = [this]() -> const diagnostic_msgs::DiagnosticStatus* {
    for (auto it = diagnostics_.rbegin(); it != diagnostics_.rend(); ++it) {
      for (const auto& s : it->status) {
        if (s.name.size() >= 11 && s.name.compare(s.name.size() - 11, 11, ": detection") == 0) {
          return &s;
        }
      }
    }
    return nullptr;
  };
  ASSERT_TRUE(SpinUntil([&] { return detection() != nullptr; }, 5.0));
  const auto& status = *detection();
  std::map<std::string, std::string> values;
  for (const auto& kv : status.values) values[kv.key] = kv.value;
  EXPECT_EQ(values["people"], "2");
  EXPECT_GT(std::stod(values.at("total_ms")), 0.0);
  EXPECT_TRUE(values.count("stereo_ms"));
  EXPECT_TRUE(values.count("hough_ms"));
}

TEST_F(StereoVisionTest, WrongEncodingIsLoggedAndTheNodeStaysUp) {
  cv::Mat as_float;
  left_.convertTo(as_float, CV_32F);
  const ros::Time bad(200.0);
  Publish(Image(as_float, "camera_left"), Image(right_, "camera_right"), bad);
  EXPECT_TRUE(
      SpinUntil([this] { return log_.Count(kNode, rosgraph_msgs::Log::ERROR, "32FC1"); }, 20.0))
      << "no error naming the encoding";
  EXPECT_FALSE(Latest(bad).has_value()) << "people published for a bad pair";
  EXPECT_TRUE(testing::NodeAlive(kNode));
  const auto people = DetectSample(ros::Time(201.0));
  ASSERT_TRUE(people.has_value()) << "no detection after the bad pair";
  EXPECT_EQ(people->people.size(), 2u);
}

TEST_F(StereoVisionTest, WrongSizeIsLoggedAndTheNodeStaysUp) {
  cv::Mat half;
  cv::resize(right_, half, cv::Size(right_.cols / 2, right_.rows / 2));
  const ros::Time bad(300.0);
  Publish(Image(left_, "camera_left"), Image(half, "camera_right"), bad);
  EXPECT_TRUE(SpinUntil(
      [this] { return log_.Count(kNode, rosgraph_msgs::Log::ERROR, "do not match"); }, 20.0))
      << "no error naming the sizes";
  EXPECT_FALSE(Latest(bad).has_value());
  EXPECT_TRUE(testing::NodeAlive(kNode));
  const auto people = DetectSample(ros::Time(301.0));
  ASSERT_TRUE(people.has_value());
  EXPECT_EQ(people->people.size(), 2u);
}

// dynamic_reconfigure: a cluster minimum above every person's size leaves nobody; the default
// brings them back.
TEST_F(StereoVisionTest, ThresholdsChangeAtRunTime) {
  ASSERT_TRUE(SetParameter("min_points", 1000000));
  auto people = DetectSample(ros::Time(400.0));
  ASSERT_TRUE(people.has_value());
  EXPECT_TRUE(people->people.empty());
  ASSERT_TRUE(SetParameter("min_points", 500));
  people = DetectSample(ros::Time(401.0));
  ASSERT_TRUE(people.has_value());
  EXPECT_EQ(people->people.size(), 2u);
}

// A node given a perception file with a misspelled key does not run (RunNode exits 1); the one
// given the shipped file does.
// With ~input depth the node takes a depth camera's REP-118 image: the five people of PCL's real
// Kinect frame (test/data/real/pcl_five_people), in millimetres and in metres.
TEST_F(StereoVisionTest, DepthImageGivesThePeople) {
  const std::string dir = std::string(SIL_SOURCE_DIR) + "/test/data/real/pcl_five_people";
  const cv::Mat mm = cv::imread(dir + "/five_people_depth_mm.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  ros::Publisher depth_pub = nh_.advertise<sensor_msgs::Image>("depth/image_rect", 2);
  ros::Publisher info_pub = nh_.advertise<sensor_msgs::CameraInfo>("depth/camera_info", 2);
  std::vector<stand_in_line_msgs::PersonArray> got;
  ros::Subscriber sub = nh_.subscribe<stand_in_line_msgs::PersonArray>(
      "depth_test/people", 5,
      [&got](const stand_in_line_msgs::PersonArrayConstPtr& m) { got.push_back(*m); });
  ASSERT_TRUE(SpinUntil(
      [&] {
        return depth_pub.getNumSubscribers() > 0 && info_pub.getNumSubscribers() > 0 &&
               sub.getNumPublishers() > 0;
      },
      30.0));
  std_msgs::Header h;
  h.frame_id = "camera_depth_optical";
  const sensor_msgs::CameraInfo info =
      ToRos(stand_in_line::perception::LoadCameraInfo(dir + "/camera_info.yaml"), h);
  cv::Mat m;
  mm.convertTo(m, CV_32F, 1e-3);
  m.setTo(std::numeric_limits<float>::quiet_NaN(), mm == 0);
  const std::pair<cv::Mat, const char*> images[] = {{mm, "16UC1"}, {m, "32FC1"}};
  for (int k = 0; k < 2; ++k) {
    sensor_msgs::Image image =
        *cv_bridge::CvImage(h, images[k].second, images[k].first).toImageMsg();
    sensor_msgs::CameraInfo i = info;
    image.header.stamp = i.header.stamp = ros::Time(300.0 + k);
    info_pub.publish(i);
    depth_pub.publish(image);
    ASSERT_TRUE(SpinUntil([&] { return got.size() > static_cast<size_t>(k); }, 30.0))
        << images[k].second;
    EXPECT_EQ(got.back().header.stamp, image.header.stamp);
    EXPECT_EQ(got.back().people.size(), 5U) << images[k].second;
  }
  // A colour image on the depth topic is logged and dropped; the node stays up.
  sensor_msgs::Image colour = Image(left_, "camera_depth_optical");
  sensor_msgs::CameraInfo i = info;
  colour.header.stamp = i.header.stamp = ros::Time(310.0);
  info_pub.publish(i);
  depth_pub.publish(colour);
  EXPECT_TRUE(SpinUntil(
      [this] {
        return log_.Count("/stereo_vision_depth", rosgraph_msgs::Log::ERROR, "REP-118") > 0;
      },
      20.0))
      << "no error naming the encoding";
  EXPECT_EQ(got.size(), 2U);
  EXPECT_TRUE(testing::NodeAlive("/stereo_vision_depth"));
}

TEST_F(StereoVisionTest, BadConfigStopsTheNode) {
  EXPECT_TRUE(testing::NodeAlive(kNode));
  // The bad node has had the whole set-up time to start; give it a little more.
  ros::WallDuration(2.0).sleep();
  EXPECT_FALSE(testing::NodeAlive("/stereo_vision_bad_config"));
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "stereo_vision_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
