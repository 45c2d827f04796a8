#pragma once

// stereo_vision: the paper's Table 1 on the image topics.
//
// Subscribes (time-synchronised by message_filters, approximate policy; the images through
// image_transport):
//   left/image_rect, right/image_rect   sensor_msgs/Image, rectified (mono8, mono16, rgb8, bgr8,
//                                       rgba8 or bgra8)
//   left/camera_info, right/camera_info sensor_msgs/CameraInfo of the rectified pair
//   stereo/enable                       std_msgs/Bool: false while the behaviour does not look
//                                       (the camera's diagnostic then says "off", not ERROR)
//   joint_states                        sensor_msgs/JointState: the head's pan and tilt (optional,
//                                       not with ~pose_from_tf;
//                                       a message whose names and positions differ in number, or
//                                       whose pan or tilt is not finite or outside the URDF's
//                                       limits (robot_description; without it +-2 pi, +-1.5 rad)
//                                       is dropped with a throttled warning)
//   or, with ~input "depth", instead of the pair (an RGB-D camera):
//   depth/image_rect, depth/camera_info sensor_msgs/Image in REP-118's 16UC1 (mm) or 32FC1 (m),
//                                       its CameraInfo (P, or K when P is zero); the depth becomes
//                                       the distance map directly
//   or, with ~input "disparity", instead of the pair (stereo_image_proc computed the disparity):
//   disparity, left/camera_info         stereo_msgs/DisparityImage (32FC1 px; pixels below its
//                                       min_disparity are invalid) and the left CameraInfo of
//                                       the rectified pair (its intrinsics; the baseline is the
//                                       disparity's T): no second stereo matching
// Publishes:
//   people          stand_in_line_msgs/PersonArray, stamped with the left image's time
//   people_poses    geometry_msgs/PoseArray: the same people as poses (body centre, facing as yaw),
//                   for consumers that know no stand_in_line message
//   people_markers  visualization_msgs/MarkerArray: the paper's Figure 8 per person (chest
//                   ellipse, head circle, facing arrow)
//   /diagnostics    diagnostic_msgs/DiagnosticArray: per frame, the stages' times [ms] and the
//                   counts ("<node>: detection"); and the camera's health ("<node>: camera":
//                   ros/diagnostics.h)
// Parameters (private; an unknown one is an error):
//   ~stereo, ~distance_map, ~clustering, ... the options (config/perception.yaml's sections,
//                     loaded with <rosparam command="load">), read key by key; or
//   ~config           that YAML's path instead; neither: built-in defaults
//   ~input            "stereo" (default: the rectified pair), "depth" (depth/image_rect) or
//                     "disparity" (stereo_msgs/DisparityImage on disparity)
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
//   ~pose_from_tf     (default false) true: the camera's whole pose comes from tf, as on a real
//                     robot: the pose of each image's header.frame_id (an optical frame, REP-103's
//                     camera convention: z along the axis, x right, y down; stereo_image_proc keeps
//                     the driver's) in ~frame_id at the image's stamp gives the camera's height,
//                     pan, tilt and roll (perception::MountFromOpticalPose) and its place on the
//                     floor, so a fixed camera tilted on a mast and a pan-tilt head
//                     (robot_state_publisher on joint_states) both work; joint_states is not read,
//                     and ~camera_frame and ~camera_height must be unset. An image with no frame,
//                     without that transform within 0.2 s, or whose frame looks straight up or
//                     down is dropped with an error naming it.
//   ~camera_height    [m] optical centre above the floor, in [0.05, 5] (default 1.4; unused with
//                     ~camera_frame)
//   ~pan_joint, ~tilt_joint  joint names in joint_states (default "pan_joint", "tilt_joint")
//   ~image_transport  how the images come (image_transport: "raw", the default, or any installed
//                     plugin, e.g. "compressed" for a robot over Wi-Fi; list_transports names
//                     them); a transport that is not installed is refused at start-up
//   ~min_rate_hz      [Hz] in [0.01, 1000] the camera's rate below which its diagnostic warns
//                     (default 0.5: the simulator's pair comes at 1.25 Hz; a real camera is faster)
//   ~sync_queue_size  message_filters queue, in [1, 100] (default 5)
//   ~disparity_sigma_px, ~min_position_sigma_m, ~facing_sigma_rad  the error model of
//                     stand_in_line_msgs/Person's covariance (perception/person_error.h)
//                     (in [0, 100] px, [0, 10] m, [0, pi] rad); ~depth_baseline in [0.001, 2] m
// A parameter out of its range is refused (one FATAL line naming it, exit 1).
// dynamic_reconfigure (cfg/StereoVision.cfg): the detection thresholds, starting from the options'.
// A bad message (encoding, size, calibration) is logged with ROS_ERROR and dropped.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <stereo_msgs/DisparityImage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "stand_in_line/StereoVisionConfig.h"
#include "stand_in_line/control/pan_tilt.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/ros/diagnostics.h"
#include "stand_in_line/ros/reconfigure.h"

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
  using DisparityPolicy =
      message_filters::sync_policies::ApproximateTime<stereo_msgs::DisparityImage,
                                                      sensor_msgs::CameraInfo>;
  void OnDisparity(const stereo_msgs::DisparityImageConstPtr& disparity,
                   const sensor_msgs::CameraInfoConstPtr& left_info);
  // One frame of any input: `prepare` converts the messages (throwing on a bad one), sets the
  // error model's fx and baseline, and returns the detection to run with the mount; a bad frame
  // is logged, counted for the diagnostics and dropped; a good one is published.
  using Detect = std::function<stand_in_line::perception::DetectionResult(
      const stand_in_line::perception::PeopleDetector&,
      const stand_in_line::perception::CameraMount&)>;
  using Prepare = std::function<Detect(stand_in_line::perception::PersonErrorModel*)>;
  void DetectFrame(const std_msgs::Header& header, const char* what, const Prepare& prepare);
  // The people, their markers and the diagnostics of one frame; `camera_x`, `camera_y` [m]: the
  // floor under the camera in frame_id_.
  void Publish(stand_in_line::perception::DetectionResult* result, const std_msgs::Header& stamp,
               const stand_in_line::perception::PersonErrorModel& model, double camera_x,
               double camera_y, double start);
  // The mount of the image of `header` (tf with ~camera_frame or ~pose_from_tf), and the camera's
  // place on the floor.
  stand_in_line::perception::CameraMount MountAt(const std_msgs::Header& header, double* camera_x,
                                                 double* camera_y);
  // The head's limits joint_states are checked against (the URDF's, else the widest the
  // distance map takes).
  void HeadLimitsFromUrdf();
  void OnJoints(const sensor_msgs::JointState& joints);
  // Puts the thresholds of `config` in use (a new detector); throws OptionError, changing nothing,
  // when they fail validation.
  void OnReconfigure(stand_in_line::StereoVisionConfig config);
  // A frame arrived (counted for the camera's diagnostic, good or bad).
  void Arrived() { frames_rate_->tick(); }
  void Dropped(const std::string& why);
  void CameraStatus(diagnostic_updater::DiagnosticStatusWrapper& status);
  void PublishDiagnostics(const stand_in_line::perception::DetectionResult& result,
                          const ros::Time& stamp, double total_ms);

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  std::string frame_id_;
  std::string camera_frame_;
  bool pose_from_tf_ = false;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;  // with ~camera_frame or ~pose_from_tf only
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
  ros::Publisher poses_pub_;
  ros::Publisher diagnostics_pub_;
  double min_rate_hz_ = 0.5;
  double max_rate_hz_ = 1e9;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> frames_rate_;
  std::unique_ptr<TopicRate> people_rate_;  // people messages published
  std::atomic<bool> camera_enabled_{true};
  std::mutex drops_mutex_;
  int drops_ = 0;
  std::string last_drop_;
  ros::Subscriber enable_sub_;
  std::unique_ptr<NodeDiagnostics> health_;
  ros::Subscriber joints_sub_;
  std::unique_ptr<image_transport::ImageTransport> image_transport_;
  image_transport::SubscriberFilter left_sub_;
  image_transport::SubscriberFilter right_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> left_info_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> right_info_sub_;
  std::unique_ptr<message_filters::Synchronizer<Policy>> sync_;
  double depth_baseline_ = 0.075;  // [m]
  image_transport::SubscriberFilter depth_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> depth_info_sub_;
  std::unique_ptr<message_filters::Synchronizer<DepthPolicy>> depth_sync_;
  message_filters::Subscriber<stereo_msgs::DisparityImage> disparity_sub_;
  std::unique_ptr<message_filters::Synchronizer<DisparityPolicy>> disparity_sync_;
  std::unique_ptr<Reconfigure<stand_in_line::StereoVisionConfig>> reconfigure_;
};

}  // namespace stand_in_line_ros
