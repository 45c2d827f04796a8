// The nodes' health on /diagnostics (include/stand_in_line/ros/diagnostics.h), as a robot owner
// watches it in rqt_robot_monitor: the camera's status goes OK while pairs come, ERROR when the
// camera stops, and "off" (OK) while stereo/enable is false; base_control says its readings are
// missing (the base is held) and navigation that it has no odometry, then is localized once
// odometry comes. Run by test/ros/diagnostics.test (wall time).

#include <functional>
#include <map>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <opencv2/imgcodecs.hpp>

#include "rostest_util.h"
#include "stand_in_line/perception/camera.h"
#include "stand_in_line/ros/conversions.h"

namespace stand_in_line_ros {
namespace {

using diagnostic_msgs::DiagnosticStatus;
using testing::SpinUntil;

const std::string kSample = std::string(SIL_SOURCE_DIR) + "/data/samples/two_people";

class Diagnostics : public ::testing::Test {
 protected:
  void SetUp() override {
    sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
          for (const auto& s : array->status) latest_[s.name] = s;
        });
    left_pub_ = nh_.advertise<sensor_msgs::Image>("left/image_rect", 2);
    right_pub_ = nh_.advertise<sensor_msgs::Image>("right/image_rect", 2);
    left_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("left/camera_info", 2);
    right_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("right/camera_info", 2);
    enable_pub_ = nh_.advertise<std_msgs::Bool>("stereo/enable", 1, true);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
    std_msgs::Header h;
    h.frame_id = "camera_left_optical";
    left_ = ToRos(cv::imread(kSample + "/left.png", cv::IMREAD_GRAYSCALE), h);
    left_info_ = ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/left.yaml"), h);
    h.frame_id = "camera_right_optical";
    right_ = ToRos(cv::imread(kSample + "/right.png", cv::IMREAD_GRAYSCALE), h);
    right_info_ = ToRos(stand_in_line::perception::LoadCameraInfo(kSample + "/right.yaml"), h);
    ASSERT_TRUE(SpinUntil(
        [this] {
          return left_pub_.getNumSubscribers() > 0 && right_pub_.getNumSubscribers() > 0 &&
                 left_info_pub_.getNumSubscribers() > 0 &&
                 right_info_pub_.getNumSubscribers() > 0 && odom_pub_.getNumSubscribers() > 0 &&
                 enable_pub_.getNumSubscribers() > 0;
        },
        30.0))
        << "the nodes did not connect";
  }

  // The latest status named "<node>: <task>", or nullptr.
  const DiagnosticStatus* Status(const std::string& name) const {
    const auto it = latest_.find(name);
    return it == latest_.end() ? nullptr : &it->second;
  }
  // Spins until `name`'s latest status has `level` (and, if given, a message containing `text`).
  bool WaitFor(const std::string& name, int level, double timeout, const std::string& text = "") {
    return SpinUntil(
        [&] {
          const DiagnosticStatus* s = Status(name);
          return s != nullptr && s->level == level && s->message.find(text) != std::string::npos;
        },
        timeout);
  }
  std::string Describe(const std::string& name) const {
    const DiagnosticStatus* s = Status(name);
    return s == nullptr ? name + ": never reported"
                        : name + ": level " + std::to_string(s->level) + " '" + s->message + "'";
  }
  // Calls `publish` every `period` s of wall time, spinning meanwhile, until `done()` or `timeout`
  // [s]; returns done().
  bool PublishUntil(const std::function<void()>& publish, const std::function<bool()>& done,
                    double period, double timeout) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    bool ok = false;
    while (ros::ok() && !ok && ros::WallTime::now() < end) {
      publish();
      ok = SpinUntil(done, period);
    }
    return ok;
  }
  // Whether `name`'s latest status has `level` and the message `message` exactly.
  bool StatusIs(const std::string& name, int level, const std::string& message) const {
    const DiagnosticStatus* s = Status(name);
    return s != nullptr && s->level == level && s->message == message;
  }
  // Publishes the sample pair now, as a camera would.
  void PublishPair() {
    const ros::Time stamp = ros::Time::now();
    sensor_msgs::Image l = left_, r = right_;
    sensor_msgs::CameraInfo li = left_info_, ri = right_info_;
    l.header.stamp = r.header.stamp = li.header.stamp = ri.header.stamp = stamp;
    left_info_pub_.publish(li);
    right_info_pub_.publish(ri);
    left_pub_.publish(l);
    right_pub_.publish(r);
  }

  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  ros::Publisher left_pub_, right_pub_, left_info_pub_, right_info_pub_, enable_pub_, odom_pub_,
      scan_pub_;
  sensor_msgs::Image left_, right_;
  sensor_msgs::CameraInfo left_info_, right_info_;
  std::map<std::string, DiagnosticStatus> latest_;
};

TEST_F(Diagnostics, TheCameraGoesOkThenErrorWhenItStopsAndOffWhenNotLooking) {
  const std::string camera = "stereo_vision: camera";
  // Pairs at 2 Hz: OK once the rate window has them.
  ASSERT_TRUE(PublishUntil([&] { PublishPair(); },
                           [&] { return StatusIs(camera, DiagnosticStatus::OK, "images coming"); },
                           0.5, 30.0))
      << Describe(camera);
  // Each frame gave a people message: their rate is OK too.
  const std::string people = "stereo_vision: people";
  EXPECT_TRUE(StatusIs(people, DiagnosticStatus::OK, "people messages coming")) << Describe(people);
  // The camera stops: ERROR within the 5-update window (0.5 s each) and a little more.
  EXPECT_TRUE(WaitFor(camera, DiagnosticStatus::ERROR, 10.0, "is the camera running?"))
      << Describe(camera);
  EXPECT_TRUE(WaitFor(people, DiagnosticStatus::ERROR, 10.0, "no people messages"))
      << Describe(people);
  // Not looking: off, OK.
  std_msgs::Bool off;
  off.data = false;
  enable_pub_.publish(off);
  EXPECT_TRUE(WaitFor(camera, DiagnosticStatus::OK, 5.0, "off")) << Describe(camera);
  EXPECT_TRUE(WaitFor(people, DiagnosticStatus::OK, 5.0, "off")) << Describe(people);
}

TEST_F(Diagnostics, MissingRangeReadingsAndOdometryAreErrorsUntilOdometryComes) {
  EXPECT_TRUE(WaitFor("base_control: guard", DiagnosticStatus::ERROR, 10.0, "range readings"))
      << Describe("base_control: guard");
  const std::string localization = "navigation: localization";
  EXPECT_TRUE(WaitFor(localization, DiagnosticStatus::ERROR, 10.0, "no odometry"))
      << Describe(localization);
  // Odometry at 10 Hz (the foyer's start: free floor): localized.
  const auto publish = [&] {
    nav_msgs::Odometry odom;
    odom.header.stamp = ros::Time::now();
    odom.header.frame_id = "odom";
    odom.child_frame_id = "base_link";
    odom.pose.pose.position.x = 30.0;
    odom.pose.pose.position.y = 4.5;
    odom.pose.pose.orientation.w = 1.0;
    odom_pub_.publish(odom);
  };
  const auto localized = [&] {
    return Status(localization) && Status(localization)->level != DiagnosticStatus::ERROR;
  };
  EXPECT_TRUE(PublishUntil(publish, localized, 0.1, 20.0)) << Describe(localization);
}

TEST_F(Diagnostics, TheLaserAndSonarRatesAreReportedAndASilentOneIsAnError) {
  const std::string laser = "base_control: laser";
  const std::string sonar = "base_control: sonar";
  // No sonar at all (base_control's default ring of 24): ERROR naming the topics.
  EXPECT_TRUE(WaitFor(sonar, DiagnosticStatus::ERROR, 10.0, "sonar/0 ... sonar/23"))
      << Describe(sonar);
  // Scans at 10 Hz (their frame is not in tf here: they count as received all the same).
  const auto publish = [&] {
    sensor_msgs::LaserScan scan;
    scan.header.stamp = ros::Time::now();
    scan.header.frame_id = "laser";
    scan.angle_min = -0.5F;
    scan.angle_max = 0.5F;
    scan.angle_increment = 0.1F;
    scan.range_max = 4.0F;
    scan.ranges.assign(11, 2.0F);
    scan_pub_.publish(scan);
  };
  EXPECT_TRUE(PublishUntil(
      publish, [&] { return StatusIs(laser, DiagnosticStatus::OK, "laser scans coming"); }, 0.1,
      20.0))
      << Describe(laser);
  // The laser stops: ERROR.
  EXPECT_TRUE(WaitFor(laser, DiagnosticStatus::ERROR, 10.0, "is the laser driver publishing"))
      << Describe(laser);
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "diagnostics_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
