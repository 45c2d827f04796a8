// A recorded regression for stereo_vision (robot_localization's third test tier):
// record a run's stereo topics and the node's detections into a bag with the rosbag C++ API,
// then replay the bag's stereo topics into the node and compare what it detects with what it
// detected live: the same people (count) at the same places (1 mm, 0.001 rad) per frame.
// Run by test/ros/stereo_replay.test. The "run" is the two-people sample pair shifted sideways by
// 0, +12 and -12 px (both images alike, so the disparities stay), so that the frames differ.

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rostest_util.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line_msgs/PersonArray.h"

namespace stand_in_line_ros {
namespace {

using testing::SpinUntil;

const std::string kSample = std::string(SIL_SOURCE_DIR) + "/data/samples/two_people";

class StereoReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    left_pub_ = nh_.advertise<sensor_msgs::Image>("left/image_rect", 5);
    right_pub_ = nh_.advertise<sensor_msgs::Image>("right/image_rect", 5);
    left_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("left/camera_info", 5);
    right_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("right/camera_info", 5);
    people_sub_ = nh_.subscribe<stand_in_line_msgs::PersonArray>(
        "people", 20, [this](const stand_in_line_msgs::PersonArray::ConstPtr& p) {
          people_[p->header.stamp.toNSec()] = *p;
        });
    ASSERT_TRUE(SpinUntil(
        [this] {
          return left_pub_.getNumSubscribers() > 0 && right_pub_.getNumSubscribers() > 0 &&
                 left_info_pub_.getNumSubscribers() > 0 &&
                 right_info_pub_.getNumSubscribers() > 0 && people_sub_.getNumPublishers() > 0;
        },
        30.0));
  }

  // Publishes one pair (and its camera_info) stamped `stamp`; waits for its detection.
  bool PublishAndWait(const sensor_msgs::Image& l, const sensor_msgs::Image& r,
                      const sensor_msgs::CameraInfo& li, const sensor_msgs::CameraInfo& ri) {
    left_info_pub_.publish(li);
    right_info_pub_.publish(ri);
    left_pub_.publish(l);
    right_pub_.publish(r);
    const uint64_t key = l.header.stamp.toNSec();
    return SpinUntil([&] { return people_.count(key) > 0; }, 20.0);
  }

  ros::NodeHandle nh_;
  ros::Publisher left_pub_, right_pub_, left_info_pub_, right_info_pub_;
  ros::Subscriber people_sub_;
  std::map<uint64_t, stand_in_line_msgs::PersonArray> people_;  // by stamp [ns]
};

TEST_F(StereoReplay, ReplayedStereoTopicsReproduceTheRecordedDetections) {
  const cv::Mat left = cv::imread(kSample + "/left.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread(kSample + "/right.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(left.empty());
  std_msgs::Header h;
  h.frame_id = "camera_left";
  const sensor_msgs::CameraInfo li =
      ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/left.yaml"), h);
  h.frame_id = "camera_right";
  const sensor_msgs::CameraInfo ri =
      ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/right.yaml"), h);

  // Record: three frames (the pair shifted by 0, 12 and -12 px, edges replicated), each with
  // the live detection, into a bag.
  const std::string bag_path =
      std::string(std::getenv("ROS_HOME") ? std::getenv("ROS_HOME") : "/tmp") +
      "/stereo_replay_test.bag";
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    int k = 0;
    for (int shift : {0, 12, -12}) {
      const cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, shift, 0, 1, 0);
      cv::Mat l, r;
      cv::warpAffine(left, l, m, left.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
      cv::warpAffine(right, r, m, right.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
      std_msgs::Header header;
      header.stamp = ros::Time(100.0 + 0.8 * k++);
      header.frame_id = "camera_left";
      sensor_msgs::Image lm = ToRos(l, header);
      header.frame_id = "camera_right";
      sensor_msgs::Image rm = ToRos(r, header);
      sensor_msgs::CameraInfo lim = li, rim = ri;
      lim.header.stamp = rim.header.stamp = header.stamp;
      ASSERT_TRUE(PublishAndWait(lm, rm, lim, rim)) << "no live detection for shift " << shift;
      bag.write("left/image_rect", header.stamp, lm);
      bag.write("right/image_rect", header.stamp, rm);
      bag.write("left/camera_info", header.stamp, lim);
      bag.write("right/camera_info", header.stamp, rim);
      bag.write("people", header.stamp, people_.at(header.stamp.toNSec()));
    }
    bag.close();
  }
  people_.clear();

  // Replay the stereo topics, frame by frame, and compare with the recorded people.
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::map<uint64_t, sensor_msgs::Image> lefts, rights;
  std::map<uint64_t, sensor_msgs::CameraInfo> left_infos, right_infos;
  std::map<uint64_t, stand_in_line_msgs::PersonArray> recorded;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    const uint64_t t = m.getTime().toNSec();
    if (m.getTopic() == "left/image_rect") lefts[t] = *m.instantiate<sensor_msgs::Image>();
    if (m.getTopic() == "right/image_rect") rights[t] = *m.instantiate<sensor_msgs::Image>();
    if (m.getTopic() == "left/camera_info") {
      left_infos[t] = *m.instantiate<sensor_msgs::CameraInfo>();
    }
    if (m.getTopic() == "right/camera_info") {
      right_infos[t] = *m.instantiate<sensor_msgs::CameraInfo>();
    }
    if (m.getTopic() == "people") recorded[t] = *m.instantiate<stand_in_line_msgs::PersonArray>();
  }
  ASSERT_EQ(recorded.size(), 3u);
  int people_total = 0;
  for (const auto& [t, want] : recorded) {
    ASSERT_TRUE(PublishAndWait(lefts.at(t), rights.at(t), left_infos.at(t), right_infos.at(t)));
    const stand_in_line_msgs::PersonArray& got = people_.at(t);
    ASSERT_EQ(got.people.size(), want.people.size()) << "frame " << t;
    for (size_t i = 0; i < want.people.size(); ++i) {
      EXPECT_NEAR(got.people[i].position.x, want.people[i].position.x, 1e-3);
      EXPECT_NEAR(got.people[i].position.y, want.people[i].position.y, 1e-3);
      EXPECT_NEAR(got.people[i].facing, want.people[i].facing, 1e-3);
    }
    people_total += static_cast<int>(want.people.size());
  }
  // The sample has two people; each frame must have found someone for the comparison to mean
  // anything.
  EXPECT_GE(people_total, 3 * 1);
  EXPECT_EQ(recorded.begin()->second.people.size(), 2u);
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "stereo_replay_rostest");
  return RUN_ALL_TESTS();
}
