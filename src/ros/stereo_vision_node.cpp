#include "stand_in_line/ros/stereo_vision_node.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/Point.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/Bool.h>

#include "stand_in_line/ros/input_checks.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"
#include "stand_in_line/ros/pan_tilt_node.h"

namespace stand_in_line_ros {

using stand_in_line::perception::CameraMount;
using stand_in_line::perception::DetectedPerson;
using stand_in_line::perception::DetectionResult;
using stand_in_line::perception::PeopleDetector;
using stand_in_line::perception::PerceptionOptions;
using stand_in_line::perception::PersonErrorModel;
using visualization_msgs::Marker;

namespace {

// A depth image (REP-118: 16UC1 in mm, 32FC1 in m) as a cv::Mat that owns its data.
cv::Mat DepthFromRos(const sensor_msgs::Image& image) {
  namespace enc = sensor_msgs::image_encodings;
  if (image.encoding != enc::TYPE_16UC1 && image.encoding != enc::TYPE_32FC1 &&
      image.encoding != enc::MONO16) {
    throw std::invalid_argument("depth encoding '" + image.encoding +
                                "' is not REP-118's 16UC1 (mm) or 32FC1 (m)");
  }
  const size_t bytes = image.encoding == enc::TYPE_32FC1 ? 4 : 2;
  if (image.width == 0 || image.height == 0 || image.step < image.width * bytes ||
      image.data.size() < static_cast<size_t>(image.step) * image.height) {
    throw std::invalid_argument("depth image of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " has too little data");
  }
  cv_bridge::CvImageConstPtr view = cv_bridge::toCvCopy(image);
  cv::Mat depth = view->image;
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1) depth.convertTo(depth, CV_16UC1);
  return depth;
}

double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The fields cfg/StereoVision.cfg tunes, both ways (BindField).
void BindReconfigure(stand_in_line::StereoVisionConfig& c, PerceptionOptions& o, bool to_options) {
  BindField(c.uniqueness_ratio, o.stereo.uniqueness_ratio, to_options);
  BindField(c.texture_threshold, o.stereo.texture_threshold, to_options);
  BindField(c.min_correlation, o.stereo.min_correlation, to_options);
  BindField(c.max_depth_m, o.distance_map.max_depth_m, to_options);
  BindField(c.max_gap_m, o.smoothing.max_gap_m, to_options);
  BindField(c.tolerance_m, o.clustering.tolerance_m, to_options);
  BindField(c.min_points, o.clustering.min_points, to_options);
  BindField(c.min_top_height_m, o.landmarks.min_top_height_m, to_options);
  BindField(c.max_top_height_m, o.landmarks.max_top_height_m, to_options);
  BindField(c.min_slice_points, o.landmarks.min_slice_points, to_options);
}

}  // namespace

visualization_msgs::MarkerArray PeopleMarkers(const std::vector<DetectedPerson>& people,
                                              const stand_in_line::perception::HoughOptions& model,
                                              const std_msgs::Header& header) {
  constexpr int kRimPoints = 48;
  visualization_msgs::MarkerArray array;
  Marker clear;
  clear.header = header;
  clear.action = Marker::DELETEALL;
  array.markers.push_back(clear);
  for (size_t i = 0; i < people.size(); ++i) {
    const DetectedPerson& p = people[i];
    const int id = static_cast<int>(i);
    // Chest ellipse: semi-axes of the Hough model, major axis along ellipse_theta (blue).
    Marker chest = NewMarker(header, "chest", id, Marker::LINE_STRIP);
    chest.scale.x = 0.02;
    chest.color.b = 1.0;
    chest.color.g = 0.3;
    const double c = std::cos(p.ellipse_theta);
    const double s = std::sin(p.ellipse_theta);
    for (int k = 0; k <= kRimPoints; ++k) {
      const double t = 2.0 * M_PI * k / kRimPoints;
      const double u = model.ellipse_a_m * std::cos(t);
      const double v = model.ellipse_b_m * std::sin(t);
      chest.points.push_back(ToPoint(p.x + c * u - s * v, p.y + s * u + c * v, p.chest_height));
    }
    array.markers.push_back(chest);
    // Head circle (yellow).
    Marker head = NewMarker(header, "head", id, Marker::LINE_STRIP);
    head.scale.x = 0.015;
    head.color.r = 1.0;
    head.color.g = 0.85;
    for (int k = 0; k <= kRimPoints; ++k) {
      const double t = 2.0 * M_PI * k / kRimPoints;
      head.points.push_back(ToPoint(p.head_x + model.head_radius_m * std::cos(t),
                                    p.head_y + model.head_radius_m * std::sin(t), p.head_height));
    }
    array.markers.push_back(head);
    // Facing arrow from the body centre, 0.5 m long (red).
    Marker facing = NewMarker(header, "facing", id, Marker::ARROW);
    facing.scale.x = 0.03;  // shaft diameter
    facing.scale.y = 0.07;  // head diameter
    facing.scale.z = 0.1;   // head length
    facing.color.r = 1.0;
    facing.points.push_back(ToPoint(p.x, p.y, p.chest_height));
    facing.points.push_back(
        ToPoint(p.x + 0.5 * std::cos(p.facing), p.y + 0.5 * std::sin(p.facing), p.chest_height));
    array.markers.push_back(facing);
  }
  return array;
}

StereoVisionNode::StereoVisionNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh), private_nh_(private_nh) {
  NodeParams params(private_nh_);
  options_ = LoadOptions<PerceptionOptions>(params.Options(kPerceptionSections));
  frame_id_ = params.Get<std::string>("frame_id", "base_link");
  camera_frame_ = params.Get<std::string>("camera_frame", "");
  pose_from_tf_ = params.Get<bool>("pose_from_tf", false);
  if (pose_from_tf_ && (!camera_frame_.empty() || private_nh_.hasParam("camera_height"))) {
    throw stand_in_line::OptionError(
        private_nh_.resolveName("pose_from_tf") +
        ": the pose comes from the images' frames in tf; unset ~camera_frame and ~camera_height");
  }
  if (!camera_frame_.empty() || pose_from_tf_) {
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
  }
  mount_.height_m = params.GetInRange("camera_height", mount_.height_m, 0.05, 5.0);
  pan_joint_ = params.Get<std::string>("pan_joint", "pan_joint");
  tilt_joint_ = params.Get<std::string>("tilt_joint", "tilt_joint");
  const int queue = params.GetInRange("sync_queue_size", 5, 1, 100);
  error_model_.disparity_sigma_px =
      params.GetInRange("disparity_sigma_px", error_model_.disparity_sigma_px, 0.0, 100.0);
  error_model_.min_position_sigma_m =
      params.GetInRange("min_position_sigma_m", error_model_.min_position_sigma_m, 0.0, 10.0);
  error_model_.facing_sigma_rad =
      params.GetInRange("facing_sigma_rad", error_model_.facing_sigma_rad, 0.0, M_PI);
  const auto input = params.Get<std::string>("input", "stereo");
  if (input != "stereo" && input != "depth" && input != "disparity") {
    throw stand_in_line::OptionError(private_nh_.resolveName("input") +
                                     ": must be 'stereo', 'depth' or 'disparity', got '" + input +
                                     "'");
  }
  depth_baseline_ = params.GetInRange("depth_baseline", depth_baseline_, 0.001, 2.0);
  const auto transport = params.Get<std::string>("image_transport", "raw");
  min_rate_hz_ = params.GetInRange("min_rate_hz", min_rate_hz_, 0.01, 1000.0);
  params.Finish(ReconfigureNames<stand_in_line::StereoVisionConfig>());
  HeadLimitsFromUrdf();
  detector_ = std::make_unique<PeopleDetector>(options_, MonotonicSeconds);

  people_pub_ = nh_.advertise<stand_in_line_msgs::PersonArray>("people", 5);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("people_markers", 5);
  poses_pub_ = nh_.advertise<geometry_msgs::PoseArray>("people_poses", 5);
  diagnostics_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
  if (!pose_from_tf_) {
    joints_sub_ = nh_.subscribe("joint_states", 10, &StereoVisionNode::OnJoints, this);
  }
  enable_sub_ = nh_.subscribe<std_msgs::Bool>(
      "stereo/enable", 1,
      [this](const std_msgs::Bool::ConstPtr& on) { camera_enabled_ = on->data; });
  // The camera's rate over the last 5 updates (diagnostic_updater's FrequencyStatus: ERROR with no
  // frame, WARN below ~min_rate_hz less 10 %).
  frames_rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_hz_, &max_rate_hz_, 0.1, 5), "camera");
  health_ = std::make_unique<NodeDiagnostics>(nh_, private_nh_, "stereo camera");
  health_->Add("camera", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    CameraStatus(status);
  });
  people_rate_ = std::make_unique<TopicRate>(
      "people messages", min_rate_hz_,
      "no frame detected (a silent camera, or each frame dropped: see the 'camera' status)");
  health_->Add("people", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    people_rate_->Run(status);  // advances its window on every update, on or off
    if (!camera_enabled_) {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                     "off: stereo/enable is false (the behaviour does not look)");
    }
  });

  // The server starts from the options' values, so that what it shows is what is in use.
  stand_in_line::StereoVisionConfig shown;
  BindReconfigure(shown, options_, false);
  reconfigure_ = std::make_unique<Reconfigure<stand_in_line::StereoVisionConfig>>(
      private_nh_, shown, [this](const stand_in_line::StereoVisionConfig& c) { OnReconfigure(c); },
      "stereo_vision: detection thresholds");

  image_transport_ = std::make_unique<image_transport::ImageTransport>(nh_);
  const image_transport::TransportHints hints(transport);
  // image_transport loads the transport's plugin when subscribing: one that is not installed
  // is a bad parameter, said once at start-up.
  const auto subscribe = [&](image_transport::SubscriberFilter* sub, const std::string& topic) {
    try {
      sub->subscribe(*image_transport_, topic, 2, hints);
    } catch (const std::exception& e) {
      throw stand_in_line::OptionError(private_nh_.resolveName("image_transport") + ": '" +
                                       transport + "' cannot be used (" + e.what() +
                                       "); list_transports names the installed ones");
    }
  };
  if (input == "depth") {
    subscribe(&depth_sub_, "depth/image_rect");
    depth_info_sub_.subscribe(nh_, "depth/camera_info", 2);
    depth_sync_ = std::make_unique<message_filters::Synchronizer<DepthPolicy>>(
        DepthPolicy(static_cast<uint32_t>(queue)), depth_sub_, depth_info_sub_);
    depth_sync_->registerCallback(&StereoVisionNode::OnDepth, this);
    ROS_INFO("stereo_vision: waiting for %s (+ camera_info), people on %s",
             depth_sub_.getTopic().c_str(), people_pub_.getTopic().c_str());
    return;
  }
  if (input == "disparity") {
    disparity_sub_.subscribe(nh_, "disparity", 2);
    left_info_sub_.subscribe(nh_, "left/camera_info", 2);
    disparity_sync_ = std::make_unique<message_filters::Synchronizer<DisparityPolicy>>(
        DisparityPolicy(static_cast<uint32_t>(queue)), disparity_sub_, left_info_sub_);
    disparity_sync_->registerCallback(&StereoVisionNode::OnDisparity, this);
    ROS_INFO("stereo_vision: waiting for %s (+ %s), people on %s",
             disparity_sub_.getTopic().c_str(), left_info_sub_.getTopic().c_str(),
             people_pub_.getTopic().c_str());
    return;
  }
  subscribe(&left_sub_, "left/image_rect");
  subscribe(&right_sub_, "right/image_rect");
  left_info_sub_.subscribe(nh_, "left/camera_info", 2);
  right_info_sub_.subscribe(nh_, "right/camera_info", 2);
  sync_ = std::make_unique<message_filters::Synchronizer<Policy>>(
      Policy(static_cast<uint32_t>(queue)), left_sub_, right_sub_, left_info_sub_, right_info_sub_);
  sync_->registerCallback(&StereoVisionNode::OnPair, this);
  ROS_INFO("stereo_vision: waiting for %s and %s (+ camera_info), people on %s",
           left_sub_.getTopic().c_str(), right_sub_.getTopic().c_str(),
           people_pub_.getTopic().c_str());
}

void StereoVisionNode::HeadLimitsFromUrdf() {
  // Without a URDF, what the distance map can be built for (perception::CheckMount, rounded in).
  pan_range_ = {-2.0 * M_PI, 2.0 * M_PI, 0.0};
  tilt_range_ = {-1.5, 1.5, 0.0};
  std::string key;
  std::string urdf_xml;
  if (!nh_.searchParam("robot_description", key) || !nh_.getParam(key, urdf_xml)) {
    ROS_INFO(
        "stereo_vision: no robot_description; joint_states are checked against "
        "pan +-2 pi and tilt +-1.5 rad");
    return;
  }
  // The URDF's limits when it has the joints; otherwise (another robot's URDF) the wide ones.
  try {
    pan_range_ = JointRangeFromUrdf(urdf_xml, pan_joint_);
    tilt_range_ = JointRangeFromUrdf(urdf_xml, tilt_joint_);
  } catch (const std::exception& e) {
    ROS_WARN(
        "stereo_vision: robot_description: %s; joint_states are checked against pan +-2 pi "
        "and tilt +-1.5 rad",
        e.what());
    pan_range_ = {-2.0 * M_PI, 2.0 * M_PI, 0.0};
    tilt_range_ = {-1.5, 1.5, 0.0};
  }
}

void StereoVisionNode::OnJoints(const sensor_msgs::JointState& joints) {
  std::string why;
  if (!HeadFromJointState(joints, pan_joint_, pan_range_, tilt_joint_, tilt_range_, &mount_,
                          &why)) {
    ROS_WARN_THROTTLE(5.0, "stereo_vision: %s dropped: %s", joints_sub_.getTopic().c_str(),
                      why.c_str());
  }
}

void StereoVisionNode::OnReconfigure(stand_in_line::StereoVisionConfig config) {
  PerceptionOptions next = options_;
  BindReconfigure(config, next, true);
  next.Validate();  // throws: Reconfigure refuses the change
  auto detector = std::make_unique<PeopleDetector>(next, MonotonicSeconds);
  const std::lock_guard<std::mutex> lock(mutex_);
  options_ = next;
  detector_ = std::move(detector);
}

void StereoVisionNode::OnPair(const sensor_msgs::ImageConstPtr& left,
                              const sensor_msgs::ImageConstPtr& right,
                              const sensor_msgs::CameraInfoConstPtr& left_info,
                              const sensor_msgs::CameraInfoConstPtr& right_info) {
  DetectFrame(left->header, "stereo pair", [&](PersonErrorModel* model) {
    const auto calibration = CalibrationFromRos(*left_info, *right_info);
    const cv::Mat l = GreyFromRos(*left);
    const cv::Mat r = GreyFromRos(*right);
    if (l.cols != calibration.width || l.rows != calibration.height || r.size() != l.size()) {
      throw std::invalid_argument(
          "image sizes " + std::to_string(l.cols) + "x" + std::to_string(l.rows) + " (left) and " +
          std::to_string(r.cols) + "x" + std::to_string(r.rows) +
          " (right) do not match the camera_info's " + std::to_string(calibration.width) + "x" +
          std::to_string(calibration.height));
    }
    model->fx = calibration.fx;
    model->baseline = calibration.baseline;
    return [=](const PeopleDetector& detector, const CameraMount& mount) {
      return detector.Detect(l, r, calibration, mount);
    };
  });
}

void StereoVisionNode::DetectFrame(const std_msgs::Header& header, const char* what,
                                   const Prepare& prepare) {
  Arrived();
  const double start = MonotonicSeconds();
  DetectionResult result;
  PersonErrorModel model = error_model_;
  double camera_x = 0.0, camera_y = 0.0;  // [m] the floor under the camera, in frame_id_
  try {
    const auto detect = prepare(&model);
    const CameraMount mount = MountAt(header, &camera_x, &camera_y);
    const std::lock_guard<std::mutex> lock(mutex_);
    model.ellipse_a_m = options_.hough.ellipse_a_m;
    model.ellipse_b_m = options_.hough.ellipse_b_m;
    model.slice_column_m = options_.landmarks.slice_column_m;
    result = detect(*detector_, mount);
  } catch (const std::exception& e) {
    ROS_ERROR("stereo_vision: dropped the %s of %.3f: %s", what, header.stamp.toSec(), e.what());
    Dropped(e.what());
    return;
  }
  Publish(&result, header, model, camera_x, camera_y, start);
}

stand_in_line::perception::CameraMount StereoVisionNode::MountAt(const std_msgs::Header& header,
                                                                 double* camera_x,
                                                                 double* camera_y) {
  stand_in_line::perception::CameraMount mount = mount_;
  *camera_x = 0.0;
  *camera_y = 0.0;
  if (pose_from_tf_) {
    if (header.frame_id.empty()) {
      throw std::invalid_argument("the image has no header.frame_id to look its pose up in tf");
    }
    const geometry_msgs::TransformStamped t =
        tf_buffer_->lookupTransform(frame_id_, header.frame_id, header.stamp, ros::Duration(0.2));
    try {
      mount = stand_in_line::perception::MountFromOpticalPose(IsometryFromRos(t.transform));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("tf " + frame_id_ + " -> " + header.frame_id + ": " + e.what());
    }
    *camera_x = t.transform.translation.x;
    *camera_y = t.transform.translation.y;
  } else if (tf_buffer_) {
    const geometry_msgs::TransformStamped t =
        tf_buffer_->lookupTransform(frame_id_, camera_frame_, header.stamp, ros::Duration(0.2));
    *camera_x = t.transform.translation.x;
    *camera_y = t.transform.translation.y;
    mount.height_m = t.transform.translation.z;
  }
  return mount;
}

void StereoVisionNode::OnDisparity(const stereo_msgs::DisparityImageConstPtr& disparity,
                                   const sensor_msgs::CameraInfoConstPtr& left_info) {
  DetectFrame(disparity->header, "disparity image", [&](PersonErrorModel* model) {
    const DisparityInput input = DisparityFromRos(*disparity, *left_info);
    model->fx = input.calibration.fx;
    model->baseline = input.calibration.baseline;
    return [input](const PeopleDetector& detector, const CameraMount& mount) {
      return detector.DetectFromDisparity(input.disparity, input.calibration, mount);
    };
  });
}

void StereoVisionNode::OnDepth(const sensor_msgs::ImageConstPtr& depth,
                               const sensor_msgs::CameraInfoConstPtr& info) {
  DetectFrame(depth->header, "depth image", [&](PersonErrorModel* model) {
    stand_in_line::perception::CameraInfo core;
    core.width = static_cast<int>(info->width);
    core.height = static_cast<int>(info->height);
    core.K.assign(info->K.begin(), info->K.end());
    core.P.assign(info->P.begin(), info->P.end());
    const auto camera = stand_in_line::perception::PinholeCamera::FromCameraInfo(core);
    const cv::Mat d = DepthFromRos(*depth);
    // A depth camera's range noise follows the stereo law with its projector's baseline.
    model->fx = camera.fx;
    model->baseline = depth_baseline_;
    return [=](const PeopleDetector& detector, const CameraMount& mount) {
      return detector.DetectFromDepth(d, camera, mount);
    };
  });
}

void StereoVisionNode::Publish(stand_in_line::perception::DetectionResult* result,
                               const std_msgs::Header& stamp,
                               const stand_in_line::perception::PersonErrorModel& model,
                               double camera_x, double camera_y, double start) {
  std_msgs::Header header = stamp;
  header.frame_id = frame_id_;
  // The error model's bearings are the camera's: convert first, then move into frame_id_.
  stand_in_line_msgs::PersonArray people = ToRos(result->people, header, model);
  for (stand_in_line_msgs::Person& p : people.people) {
    p.position.x += camera_x;
    p.position.y += camera_y;
    p.head.x += camera_x;
    p.head.y += camera_y;
  }
  people_pub_.publish(people);
  people_rate_->Tick();
  poses_pub_.publish(PosesToRos(people));
  for (DetectedPerson& p : result->people) {
    p = stand_in_line::perception::Transformed(p, camera_x, camera_y, 0.0);
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    markers_pub_.publish(PeopleMarkers(result->people, options_.hough, header));
  }
  PublishDiagnostics(*result, header.stamp, 1000.0 * (MonotonicSeconds() - start));
}

void StereoVisionNode::Dropped(const std::string& why) {
  const std::lock_guard<std::mutex> lock(drops_mutex_);
  ++drops_;
  last_drop_ = why;
}

void StereoVisionNode::CameraStatus(diagnostic_updater::DiagnosticStatusWrapper& status) {
  frames_rate_->run(status);  // advances its window on every update, on or off
  if (!camera_enabled_) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                   "off: stereo/enable is false (the behaviour does not look)");
  } else if (status.level == diagnostic_msgs::DiagnosticStatus::ERROR) {
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                   "no images for 5 updates: is the camera running? (" +
                       (depth_sync_       ? depth_sub_.getTopic()
                        : disparity_sync_ ? disparity_sub_.getTopic()
                                          : left_sub_.getTopic() + ", " + right_sub_.getTopic()) +
                       ")");
  } else if (status.level == diagnostic_msgs::DiagnosticStatus::WARN) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "images below " + std::to_string(min_rate_hz_) + " Hz");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "images coming");
  }
  const std::lock_guard<std::mutex> lock(drops_mutex_);
  status.add("frames dropped as bad", drops_);
  status.add("last drop", last_drop_.empty() ? std::string("none") : last_drop_);
}

void StereoVisionNode::PublishDiagnostics(const stand_in_line::perception::DetectionResult& result,
                                          const ros::Time& stamp, double total_ms) {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = stamp;
  diagnostic_msgs::DiagnosticStatus status;
  status.level = diagnostic_msgs::DiagnosticStatus::OK;
  status.name = ros::this_node::getName() + ": detection";
  status.hardware_id = "stereo";
  status.message = std::to_string(result.people.size()) + " people";
  auto add = [&status](const std::string& key, const std::string& value) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key;
    kv.value = value;
    status.values.push_back(kv);
  };
  for (const auto& [stage, ms] : result.timing) add(stage + "_ms", std::to_string(ms));
  add("total_ms", std::to_string(total_ms));
  add("people", std::to_string(result.people.size()));
  add("clusters", std::to_string(result.clusters));
  add("num_disparities", std::to_string(result.num_disparities));
  array.status.push_back(status);
  diagnostics_pub_.publish(array);
}

}  // namespace stand_in_line_ros
