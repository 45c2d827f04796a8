#pragma once

// stereo_vision: the paper's Table 1 on the image topics.
//
// Subscribes (time-synchronised by message_filters, approximate policy):
//   left/image_rect, right/image_rect   sensor_msgs/Image, rectified (mono8, mono16, rgb8, bgr8,
//                                       rgba8 or bgra8)
//   left/camera_info, right/camera_info sensor_msgs/CameraInfo of the rectified pair
//   joint_states                        sensor_msgs/JointState: the head's pan and tilt (optional;
//                                       a message whose names and positions differ in number, or
//                                       whose pan or tilt is not finite or outside the URDF's
//                                       limits (robot_description; without it +-2 pi, +-1.5 rad)
//                                       is dropped with a throttled warning)
//   or, with ~input "depth", instead of the pair (an RGB-D camera):
//   depth/image_rect, depth/camera_info sensor_msgs/Image in REP-118's 16UC1 (mm) or 32FC1 (m),
//                                       its CameraInfo (P, or K when P is zero); the depth becomes
//                                       the distance map directly
// Publishes:
//   people          stand_in_line/PersonArray, stamped with the left image's time
//   people_markers  visualization_msgs/MarkerArray: the paper's Figure 8 per person (chest
//                   ellipse, head circle, facing arrow)
//   /diagnostics    diagnostic_msgs/DiagnosticArray: the stages' times [ms] and the counts
// Parameters (private; an unknown one is an error):
//   ~config           perception YAML (config/perception.yaml's keys); default: built-in defaults
//   ~input            "stereo" (default: the rectified pair) or "depth" (depth/image_rect)
//   ~depth_baseline   [m] a depth camera's projector-to-camera baseline, for the error model's
//                     range noise only (default 0.075: a Kinect v1)
//   ~frame_id         frame of the people (default "base_link"; the detector's frame is the floor
//                     under the left camera, x forward: see perception/camera.h)
//   ~camera_frame     the left camera's tf frame (default "": none). When set, the camera's pose
//                     in ~frame_id at the image's stamp (tf, e.g. robot_state_publisher's
//                     base_link -> camera_left) gives the camera height, and the people are moved
//                     from the floor under the camera into ~frame_id by its x, y (as the trials
//                     do, sim/trial.cpp); a pair without that transform is dropped with an error.
//                     When unset, ~frame_id is taken to be that floor frame itself.
//   ~camera_height    [m] optical centre above the floor, in [0.05, 5] (default 1.4; unused with
//                     ~camera_frame)
//   ~pan_joint, ~tilt_joint  joint names in joint_states (default "pan_joint", "tilt_joint")
//   ~sync_queue_size  message_filters queue, in [1, 100] (default 5)
//   ~disparity_sigma_px, ~min_position_sigma_m, ~facing_sigma_rad  the error model of
//                     stand_in_line/Person's covariance (perception/person_error.h)
//                     (in [0, 100] px, [0, 10] m, [0, pi] rad); ~depth_baseline in [0.001, 2] m
// A parameter out of its range is refused (one FATAL line naming it, exit 1).
// dynamic_reconfigure (cfg/StereoVision.cfg): the detection thresholds, starting from ~config's.
// A bad message (encoding, size, calibration) is logged with ROS_ERROR and dropped.

#include <memory>
#include <mutex>
#include <optional>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/server.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <boost/thread/recursive_mutex.hpp>

#include "stand_in_line/StereoVisionConfig.h"
#include "stand_in_line/control/pan_tilt.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/ros/conversions.h"

namespace stand_in_line_ros {

// The Figure 8 drawing of each person, in `header`'s frame: a DELETEALL, then per person i the
// chest ellipse (ns "chest", LINE_STRIP at chest height), the head circle (ns "head", LINE_STRIP
// at head height) and the facing arrow (ns "facing", ARROW from the body centre), all id i.
visualization_msgs::MarkerArray PeopleMarkers(
    const std::vector<stand_in_line::perception::DetectedPerson>& people,
    const stand_in_line::perception::HoughOptions& model, const std_msgs::Header& header);

class StereoVisionNode {
 public:
  // Throws OptionError on a bad parameter or option (RunNode reports it and exits 1).
  StereoVisionNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  using Policy = message_filters::sync_policies::ApproximateTime<
      sensor_msgs::Image, sensor_msgs::Image, sensor_msgs::CameraInfo, sensor_msgs::CameraInfo>;

  void OnPair(const sensor_msgs::ImageConstPtr& left, const sensor_msgs::ImageConstPtr& right,
              const sensor_msgs::CameraInfoConstPtr& left_info,
              const sensor_msgs::CameraInfoConstPtr& right_info);
  using DepthPolicy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::CameraInfo>;
  void OnDepth(const sensor_msgs::ImageConstPtr& depth,
               const sensor_msgs::CameraInfoConstPtr& info);
  // The people, their markers and the diagnostics of one frame; `camera_x`, `camera_y` [m]: the
  // floor under the camera in frame_id_.
  void Publish(stand_in_line::perception::DetectionResult* result, const std_msgs::Header& stamp,
               const stand_in_line::perception::PersonErrorModel& model, double camera_x,
               double camera_y, double start);
  // The mount at `stamp` (tf with ~camera_frame), and the camera's place on the floor.
  stand_in_line::perception::CameraMount MountAt(const ros::Time& stamp, double* camera_x,
                                                 double* camera_y);
  // The head's limits joint_states are checked against (the URDF's, else the widest the
  // distance map takes).
  void HeadLimitsFromUrdf();
  void OnJoints(const sensor_msgs::JointState& joints);
  void OnReconfigure(const stand_in_line::StereoVisionConfig& config);
  void PublishDiagnostics(const stand_in_line::perception::DetectionResult& result,
                          const ros::Time& stamp, double total_ms);

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  std::string frame_id_;
  std::string camera_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;  // with ~camera_frame only
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::string pan_joint_;
  std::string tilt_joint_;
  stand_in_line::perception::CameraMount mount_;
  stand_in_line::control::JointRange pan_range_, tilt_range_;
  stand_in_line::perception::PersonErrorModel error_model_;

  std::mutex mutex_;  // guards options_ and detector_ (reconfigure vs. images)
  stand_in_line::perception::PerceptionOptions options_;
  std::unique_ptr<stand_in_line::perception::PeopleDetector> detector_;

  ros::Publisher people_pub_;
  ros::Publisher markers_pub_;
  ros::Publisher diagnostics_pub_;
  ros::Subscriber joints_sub_;
  message_filters::Subscriber<sensor_msgs::Image> left_sub_;
  message_filters::Subscriber<sensor_msgs::Image> right_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> left_info_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> right_info_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  double depth_baseline_ = 0.075;  // [m]
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> depth_info_sub_;
  std::unique_ptr<message_filters::Synchronizer<DepthPolicy>> depth_sync_;
  std::unique_ptr<dynamic_reconfigure::Server<stand_in_line::StereoVisionConfig>> reconfigure_;
  boost::recursive_mutex reconfigure_mutex_;  // dynamic_reconfigure::Server wants this type
};

}  // namespace stand_in_line_ros
