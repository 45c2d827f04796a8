// rviz on the simulator with people (test/ros/rviz_screenshot.test): once stereo_vision has
// published people markers and rviz has had time to draw them, a screenshot of the X display
// :99 (ImageMagick's import) must show the robot model (teal, urdf/xavier.urdf's material) and
// the people markers of Figure 8 (the head circle yellow, the chest ellipse blue:
// stereo_vision_node.cpp's PeopleMarkers). The screenshot is kept as $ROS_HOME/rviz.png (the
// README's doc/rviz.png is one of them).

#include <algorithm>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>
#include <opencv2/imgcodecs.hpp>

#include "rostest_util.h"

namespace {

using stand_in_line_ros::testing::SpinUntil;

// Pixels of `image` (BGR) within `tolerance` of (r, g, b) in every channel.
int CountColour(const cv::Mat& image, int r, int g, int b, int tolerance) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - r) <= tolerance && std::abs(p[1] - g) <= tolerance &&
          std::abs(p[0] - b) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

TEST(RvizScreenshot, ShowsTheRobotAndThePeopleMarkers) {
  ros::NodeHandle nh;
  int heads = 0;
  ros::Subscriber sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "people_markers", 5, [&heads](const visualization_msgs::MarkerArrayConstPtr& m) {
        int n = 0;
        for (const auto& marker : m->markers) n += marker.ns == "head" ? 1 : 0;
        heads = std::max(heads, n);
      });
  ASSERT_TRUE(SpinUntil([&] { return heads > 0; }, 120.0)) << "no people markers";
  // rviz draws at 10 Hz under Xvfb's software GL; give it the next detections too.
  ros::WallDuration(8.0).sleep();
  const char* home = std::getenv("ROS_HOME");
  const std::string shot = std::string(home != nullptr ? home : "/tmp") + "/rviz.png";
  ASSERT_EQ(std::system(("DISPLAY=:99 import -window root " + shot).c_str()), 0);
  const cv::Mat image = cv::imread(shot, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << shot;
  // The robot's top, lit face on: (0, 128, 128); the markers are unlit lines.
  const int robot = CountColour(image, 0, 128, 128, 30);
  const int head = CountColour(image, 255, 217, 0, 45);
  const int chest = CountColour(image, 0, 77, 255, 45);
  std::printf("%s: robot %d, head %d, chest %d pixels; %d heads published\n", shot.c_str(), robot,
              head, chest, heads);
  EXPECT_GT(robot, 500);  // a 0.3 m disc at the view's scale is ~3000 px
  EXPECT_GT(head, 20);
  EXPECT_GT(chest, 20);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "rviz_screenshot_rostest");
  return RUN_ALL_TESTS();
}
