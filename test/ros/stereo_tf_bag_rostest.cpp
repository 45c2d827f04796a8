// A recorded stereo stream played with `rosbag play` through launch/stereo_vision.launch, as a
// robot owner runs it behind a driver and stereo_image_proc: a fixed camera on a mast, 0.25 m in
// front of base_link and 1.25 m up, panned 15 degrees left and tilted 12 degrees down, known only
// by tf (a static transform base_link -> mast_optical this test broadcasts, the images' frame).
// The pairs are rendered by the simulator with that mount; the people stereo_vision publishes in
// base_link must be where the scene put them. The bag also holds the pairs' disparity as
// stereo_image_proc publishes it (stereo_msgs/DisparityImage, matched here by OpenCV's SGBM), which
// a second stereo_vision.launch (input:=disparity) turns into people on /people_from_disparity:
// those must be there too. Run by test/ros/stereo_tf_bag.test.

#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include <stereo_msgs/DisparityImage.h>
#include "rostest_util.h"

#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/sim/scene.h"
#include "stand_in_line/sim/stereo_renderer.h"
#include "stand_in_line/sim/world.h"
#include "stand_in_line_msgs/PersonArray.h"

extern char** environ;

namespace stand_in_line_ros {
namespace {

using testing::SpinUntil;

constexpr double kPanDeg = 15.0;
constexpr double kTiltDeg = 12.0;
constexpr double kCameraX = 0.25, kCameraY = 0.05, kCameraZ = 1.25;  // [m] in base_link
constexpr double kDegToRad = M_PI / 180.0;

// Frame k's scene: three people ahead of the mast, walking 0.15 m a frame.
std::string SceneText(int k) {
  const double dx = 0.15 * k;
  return "camera: {width: 320, height: 240, fx: 200, baseline_m: 0.20, height_m: " +
         std::to_string(kCameraZ) + ", pan_deg: " + std::to_string(kPanDeg) +
         ", tilt_deg: " + std::to_string(kTiltDeg) +
         "}\n"
         "people:\n"
         "  - {x: " +
         std::to_string(2.3 + dx) +
         ", y: 0.9, facing_deg: 180, height_m: 1.78}\n"
         "  - {x: " +
         std::to_string(3.4 - dx) +
         ", y: 0.0, facing_deg: 135, height_m: 1.66}\n"
         "  - {x: 2.2, y: " +
         std::to_string(-0.7 + dx) +
         ", facing_deg: -160, height_m: 1.72}\n"
         "seed: " +
         std::to_string(7 + k) + "\n";
}

TEST(StereoTfBag, AFixedTiltedCameraKnownByTfPutsThePeopleWhereTheyAre) {
  ros::NodeHandle nh;
  // The mast camera's optical frame (z forward, x right, y down) in base_link.
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(kPanDeg * kDegToRad, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(kTiltDeg * kDegToRad, Eigen::Vector3d::UnitY()) *
                             Eigen::Quaterniond(level));
  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped mast;
  mast.header.stamp = ros::Time::now();
  mast.header.frame_id = "base_link";
  mast.child_frame_id = "mast_optical";
  mast.transform.translation.x = kCameraX;
  mast.transform.translation.y = kCameraY;
  mast.transform.translation.z = kCameraZ;
  mast.transform.rotation.x = q.x();
  mast.transform.rotation.y = q.y();
  mast.transform.rotation.z = q.z();
  mast.transform.rotation.w = q.w();
  broadcaster.sendTransform(mast);

  std::map<uint64_t, stand_in_line_msgs::PersonArray> got, got_disparity;  // by stamp [ns]
  ros::Subscriber sub = nh.subscribe<stand_in_line_msgs::PersonArray>(
      "/people", 10, [&got](const stand_in_line_msgs::PersonArray::ConstPtr& p) {
        got[p->header.stamp.toNSec()] = *p;
      });
  ros::Subscriber sub_disparity = nh.subscribe<stand_in_line_msgs::PersonArray>(
      "/people_from_disparity", 10,
      [&got_disparity](const stand_in_line_msgs::PersonArray::ConstPtr& p) {
        got_disparity[p->header.stamp.toNSec()] = *p;
      });
  ASSERT_TRUE(SpinUntil(
      [&] { return sub.getNumPublishers() > 0 && sub_disparity.getNumPublishers() > 0; }, 30.0))
      << "stereo_vision.launch's nodes do not publish /people and /people_from_disparity";

  // Record the stream: the rendered pairs and their camera_info, as stereo_image_proc names them.
  const std::string bag_path =
      std::string(std::getenv("ROS_HOME") ? std::getenv("ROS_HOME") : "/tmp") +
      "/stereo_tf_bag_test.bag";
  std::map<uint64_t, std::vector<stand_in_line::perception::DetectedPerson>> truth;
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    for (int k = 0; k < 3; ++k) {
      const auto scene = stand_in_line::sim::Scene::FromString(SceneText(k), "frame");
      stand_in_line::sim::World world;
      scene.Populate(&world);
      stand_in_line::sim::RenderOptions options;
      options.seed = scene.seed;
      const stand_in_line::sim::StereoRenderer renderer(scene.Calibration(), scene.Mount(),
                                                        options);
      const auto images = renderer.Render(world);
      const auto calibration = scene.Calibration();
      std_msgs::Header header;
      header.stamp = ros::Time(1000.0 + 0.8 * k);
      header.frame_id = "mast_optical";
      const sensor_msgs::Image l = ToRos(images.left, header);
      const sensor_msgs::CameraInfo li = ToRos(calibration.LeftInfo(), header);
      header.frame_id = "mast_right_optical";
      const sensor_msgs::Image r = ToRos(images.right, header);
      const sensor_msgs::CameraInfo ri = ToRos(calibration.RightInfo(), header);
      bag.write("/mast/left/image_rect", header.stamp, l);
      bag.write("/mast/right/image_rect", header.stamp, r);
      bag.write("/mast/left/camera_info", header.stamp, li);
      bag.write("/mast/right/camera_info", header.stamp, ri);
      // stereo_image_proc's disparity of the pair with its default settings (block matching,
      // a 15 px window, uniqueness 15, texture threshold 10, speckles of 100 px within 4):
      // float px, invalid pixels below min_disparity.
      const auto bm = cv::StereoBM::create(64, 15);
      bm->setUniquenessRatio(15);
      bm->setTextureThreshold(10);
      bm->setSpeckleWindowSize(100);
      bm->setSpeckleRange(4);
      bm->setPreFilterCap(31);
      cv::Mat fixed, px;
      bm->compute(images.left, images.right, fixed);
      fixed.convertTo(px, CV_32F, 1.0 / 16.0);
      px.setTo(-1.0F, fixed < 0);
      stereo_msgs::DisparityImage d;
      d.header = l.header;
      d.image = ToRos(px, l.header);
      d.f = static_cast<float>(calibration.fx);
      d.T = static_cast<float>(calibration.baseline);
      d.min_disparity = 0.0F;
      d.max_disparity = 64.0F;
      d.delta_d = 1.0F / 16.0F;
      bag.write("/mast/disparity", header.stamp, d);
      truth[header.stamp.toNSec()] = world.Truth();
    }
    bag.close();
  }

  // Play it as a user would.
  std::vector<std::string> argv_s = {"rosbag", "play", "-q", "-d", "1", "-r", "0.5", bag_path};
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawnp(&pid, "rosbag", nullptr, nullptr, argv.data(), environ), 0);
  const bool all = SpinUntil(
      [&] { return got.size() >= truth.size() && got_disparity.size() >= truth.size(); }, 60.0);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "rosbag play failed";
  ASSERT_TRUE(all) << "people for " << got.size() << " (pairs) and " << got_disparity.size()
                   << " (disparity) of " << truth.size() << " frames";

  for (const auto* source : {&got, &got_disparity}) {
    const std::string input = source == &got ? "the pair" : "the disparity";
    for (const auto& [stamp, want] : truth) {
      ASSERT_EQ(source->count(stamp), 1u) << input;
      const stand_in_line_msgs::PersonArray& people = source->at(stamp);
      EXPECT_EQ(people.header.frame_id, "base_link");
      std::string all;
      for (const auto& p : people.people) {
        all += " (" + std::to_string(p.position.x) + ", " + std::to_string(p.position.y) + ")";
      }
      ASSERT_EQ(people.people.size(), want.size()) << input << ", frame " << stamp << ":" << all;
      for (const auto& person : want) {
        // The scene's frame is the floor under the camera, aligned with the base.
        const double x = person.x + kCameraX, y = person.y + kCameraY;
        double best = 1e9;
        for (const auto& p : people.people) {
          best = std::min(best, std::hypot(p.position.x - x, p.position.y - y));
        }
        EXPECT_LT(best, 0.15) << "from " << input << ", nobody detected near (" << x << ", " << y
                              << ") in frame " << stamp << "; detected:" << all;
      }
    }
  }
}

}  // namespace
}  // namespace stand_in_line_ros

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "stereo_tf_bag_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
