#include "stand_in_line/ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <opencv2/imgproc.hpp>

namespace stand_in_line_ros {

namespace enc = sensor_msgs::image_encodings;
using stand_in_line::perception::DetectedPerson;

stand_in_line_msgs::Person ToRos(const DetectedPerson& person,
                                 const stand_in_line::perception::PersonErrorModel& model) {
  stand_in_line_msgs::Person msg;
  msg.position.x = person.x;
  msg.position.y = person.y;
  msg.position.z = 0.0;
  msg.facing = person.facing;
  msg.chest_height = person.chest_height;
  msg.head_height = person.head_height;
  msg.head.x = person.head_x;
  msg.head.y = person.head_y;
  msg.head.z = person.head_height;
  msg.chest_axis = person.ellipse_theta;
  msg.points = static_cast<uint32_t>(std::max(0, person.points));
  msg.confidence = stand_in_line::perception::DetectionConfidence(person, model);
  const auto cov = stand_in_line::perception::DetectionCovariance(person, model);
  std::copy(cov.begin(), cov.end(), msg.covariance.begin());
  msg.pose.pose.position = msg.position;
  msg.pose.pose.orientation = YawToRos(person.facing);
  if (std::any_of(cov.begin(), cov.end(), [](double c) { return c != 0.0; })) {
    constexpr double kUnmeasured = 99999.0;  // spencer_tracking_msgs' variance of an unused axis
    msg.pose.covariance = PoseCovarianceToRos(
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(cov.data()), kUnmeasured);
  }
  return msg;
}

stand_in_line_msgs::PersonArray ToRos(const std::vector<DetectedPerson>& people,
                                      const std_msgs::Header& header,
                                      const stand_in_line::perception::PersonErrorModel& model) {
  stand_in_line_msgs::PersonArray msg;
  msg.header = header;
  msg.people.reserve(people.size());
  for (const auto& p : people) msg.people.push_back(ToRos(p, model));
  return msg;
}

geometry_msgs::PoseArray PosesToRos(const stand_in_line_msgs::PersonArray& people) {
  geometry_msgs::PoseArray poses;
  poses.header = people.header;
  poses.poses.reserve(people.people.size());
  for (const stand_in_line_msgs::Person& p : people.people) {
    geometry_msgs::Pose pose;
    pose.position.x = p.position.x;
    pose.position.y = p.position.y;
    pose.position.z = 0.0;
    pose.orientation = YawToRos(p.facing);
    poses.poses.push_back(pose);
  }
  return poses;
}

DetectedPerson FromRos(const stand_in_line_msgs::Person& person) {
  DetectedPerson p;
  p.x = person.position.x;
  p.y = person.position.y;
  p.facing = person.facing;
  p.chest_height = person.chest_height;
  p.head_height = person.head_height;
  p.head_x = person.head.x;
  p.head_y = person.head.y;
  p.ellipse_theta = person.chest_axis;
  p.points = static_cast<int>(person.points);
  return p;
}

std::vector<DetectedPerson> FromRos(const stand_in_line_msgs::PersonArray& people) {
  std::vector<DetectedPerson> out;
  out.reserve(people.people.size());
  for (const auto& p : people.people) out.push_back(FromRos(p));
  return out;
}

stand_in_line_msgs::LineState ToRos(const std::vector<DetectedPerson>& people,
                                    const stand_in_line::social::LineQuery& query,
                                    const stand_in_line::social::LineResult& result,
                                    const std_msgs::Header& header, int robot_place,
                                    const std::string& robot_state,
                                    const stand_in_line::perception::PersonErrorModel& model) {
  stand_in_line_msgs::LineState msg;
  msg.header = header;
  msg.service.x = query.service.x();
  msg.service.y = query.service.y();
  msg.direction = result.direction;
  for (const int i : result.line) {
    if (i < 0 || static_cast<size_t>(i) >= people.size()) {
      throw std::out_of_range("line result names person " + std::to_string(i) + " of " +
                              std::to_string(people.size()));
    }
    msg.people.push_back(ToRos(people[static_cast<size_t>(i)], model));
  }
  msg.end = result.line.empty() ? -1 : static_cast<int32_t>(result.line.size()) - 1;
  msg.join.x = result.join.x;
  msg.join.y = result.join.y;
  msg.join.theta = result.join.yaw;
  msg.robot_place = robot_place;
  msg.robot_state = robot_state;
  msg.robot_server = -1;  // none (0 would name the first server); PublishLine sets it
  return msg;
}

std::vector<bool> ServersFreeFor(const stand_in_line_msgs::ServersFree& msg,
                                 const stand_in_line::behavior::ServicePoint& service,
                                 double tolerance_m) {
  std::vector<bool> result(service.servers.size(), false);
  const stand_in_line_msgs::LineServers* line = nullptr;
  double best = tolerance_m;
  for (const stand_in_line_msgs::LineServers& l : msg.lines) {
    const double d = std::hypot(l.service.x - service.point.x(), l.service.y - service.point.y());
    if (d <= best) {
      best = d;
      line = &l;
    }
  }
  if (line == nullptr) return result;
  for (size_t i = 0; i < service.servers.size(); ++i) {
    double nearest = tolerance_m;
    for (size_t j = 0; j < line->servers.size() && j < line->free.size(); ++j) {
      const double d = std::hypot(line->servers[j].x - service.servers[i].x,
                                  line->servers[j].y - service.servers[i].y);
      if (d <= nearest) {
        nearest = d;
        result[i] = line->free[j];
      }
    }
  }
  return result;
}

cv::Mat GreyFromRos(const sensor_msgs::Image& image) {
  const std::string& e = image.encoding;
  const bool known = e == enc::MONO8 || e == enc::MONO16 || e == enc::RGB8 || e == enc::BGR8 ||
                     e == enc::RGBA8 || e == enc::BGRA8;
  if (!known) {
    throw std::invalid_argument("image encoding '" + e +
                                "' is not supported (mono8, mono16, rgb8, bgr8, rgba8, bgra8)");
  }
  const size_t row_bytes = static_cast<size_t>(image.width) *
                           static_cast<size_t>(enc::numChannels(e)) *
                           static_cast<size_t>(enc::bitDepth(e) / 8);
  if (image.width == 0 || image.height == 0 || image.step < row_bytes ||
      image.data.size() < static_cast<size_t>(image.step) * image.height) {
    throw std::invalid_argument(
        "image of " + std::to_string(image.width) + "x" + std::to_string(image.height) + " " + e +
        " has step " + std::to_string(image.step) + " and " + std::to_string(image.data.size()) +
        " bytes of data (needs step >= " + std::to_string(row_bytes) + " and step * height)");
  }
  // cv_bridge shares the message's buffer; the conversion below makes the result own its data.
  const cv::Mat view = cv_bridge::toCvCopy(image)->image;
  cv::Mat grey;
  if (e == enc::MONO8) {
    grey = view;
  } else if (e == enc::MONO16) {
    view.convertTo(grey, CV_8U, 1.0 / 256.0);
  } else if (e == enc::RGB8) {
    cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
  } else if (e == enc::BGR8) {
    cv::cvtColor(view, grey, cv::COLOR_BGR2GRAY);
  } else if (e == enc::RGBA8) {
    cv::cvtColor(view, grey, cv::COLOR_RGBA2GRAY);
  } else {
    cv::cvtColor(view, grey, cv::COLOR_BGRA2GRAY);
  }
  return grey;
}

sensor_msgs::Image ToRos(const cv::Mat& image, const std_msgs::Header& header) {
  std::string encoding;
  switch (image.type()) {
    case CV_8UC1:
      encoding = enc::MONO8;
      break;
    case CV_8UC3:
      encoding = enc::BGR8;
      break;
    case CV_16UC1:
      encoding = enc::MONO16;
      break;
    case CV_32FC1:
      encoding = enc::TYPE_32FC1;
      break;
    default:
      throw std::invalid_argument("cv::Mat of type " + std::to_string(image.type()) +
                                  " has no image encoding here (8UC1, 8UC3, 16UC1, 32FC1)");
  }
  sensor_msgs::Image msg;
  cv_bridge::CvImage(header, encoding, image).toImageMsg(msg);
  return msg;
}

stand_in_line::perception::CameraInfo FromRos(const sensor_msgs::CameraInfo& info) {
  stand_in_line::perception::CameraInfo out;
  out.width = static_cast<int>(info.width);
  out.height = static_cast<int>(info.height);
  out.distortion_model = info.distortion_model;
  out.K.assign(info.K.begin(), info.K.end());
  out.D.assign(info.D.begin(), info.D.end());
  out.R.assign(info.R.begin(), info.R.end());
  out.P.assign(info.P.begin(), info.P.end());
  return out;
}

sensor_msgs::CameraInfo ToRos(const stand_in_line::perception::CameraInfo& info,
                              const std_msgs::Header& header) {
  auto copy = [&](const std::vector<double>& from, auto* to, const char* field) {
    if (from.size() != to->size()) {
      throw std::invalid_argument(std::string("camera_info ") + field + " has " +
                                  std::to_string(from.size()) + " values, needs " +
                                  std::to_string(to->size()));
    }
    std::copy(from.begin(), from.end(), to->begin());
  };
  sensor_msgs::CameraInfo msg;
  msg.header = header;
  msg.width = static_cast<uint32_t>(info.width);
  msg.height = static_cast<uint32_t>(info.height);
  msg.distortion_model = info.distortion_model;
  copy(info.K, &msg.K, "K");
  copy(info.R, &msg.R, "R");
  copy(info.P, &msg.P, "P");
  msg.D = info.D;
  return msg;
}

stand_in_line::perception::StereoCalibration CalibrationFromRos(
    const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right) {
  return stand_in_line::perception::StereoCalibration::FromCameraInfo(FromRos(left),
                                                                      FromRos(right));
}

DisparityInput DisparityFromRos(const stereo_msgs::DisparityImage& disparity,
                                const sensor_msgs::CameraInfo& left) {
  namespace enc = sensor_msgs::image_encodings;
  const sensor_msgs::Image& image = disparity.image;
  if (image.encoding != enc::TYPE_32FC1) {
    throw std::invalid_argument("disparity encoding '" + image.encoding +
                                "' is not 32FC1 (stereo_msgs/DisparityImage)");
  }
  if (image.width == 0 || image.height == 0 || image.step < image.width * 4 ||
      image.data.size() < static_cast<size_t>(image.step) * image.height) {
    throw std::invalid_argument("disparity image of " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " has too little data");
  }
  if (!(std::isfinite(disparity.f) && disparity.f > 0.0F)) {
    throw std::invalid_argument("disparity f = " + std::to_string(disparity.f) +
                                " is not a focal length > 0");
  }
  if (!(std::isfinite(disparity.T) && disparity.T > 0.0F)) {
    throw std::invalid_argument("disparity T = " + std::to_string(disparity.T) +
                                " is not a baseline > 0");
  }
  const auto camera = stand_in_line::perception::PinholeCamera::FromCameraInfo(FromRos(left));
  if (camera.width != static_cast<int>(image.width) ||
      camera.height != static_cast<int>(image.height)) {
    throw std::invalid_argument("disparity size " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " differs from camera_info's " +
                                std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
  if (std::abs(disparity.f - camera.fx) > 0.01 * camera.fx) {
    throw std::invalid_argument("disparity f = " + std::to_string(disparity.f) +
                                " differs from camera_info's fx = " + std::to_string(camera.fx));
  }
  DisparityInput out;
  out.disparity.create(static_cast<int>(image.height), static_cast<int>(image.width), CV_32FC1);
  const float lowest = std::isfinite(disparity.min_disparity) ? disparity.min_disparity : 0.0F;
  for (int v = 0; v < out.disparity.rows; ++v) {
    const auto* row =
        reinterpret_cast<const uint8_t*>(image.data.data()) + static_cast<size_t>(v) * image.step;
    auto* dst = out.disparity.ptr<float>(v);
    for (int u = 0; u < out.disparity.cols; ++u) {
      float d = 0.0F;
      std::memcpy(&d, row + static_cast<size_t>(u) * 4, 4);  // step need not align floats
      if (image.is_bigendian) {
        uint32_t bits = 0;
        std::memcpy(&bits, &d, 4);
        bits = __builtin_bswap32(bits);
        std::memcpy(&d, &bits, 4);
      }
      dst[u] = std::isfinite(d) && d >= lowest && d > 0.0F ? d : 0.0F;
    }
  }
  auto& c = out.calibration;
  c.width = camera.width;
  c.height = camera.height;
  c.fx = camera.fx;
  c.fy = camera.fy;
  c.cx = camera.cx;
  c.cy = camera.cy;
  c.cx_offset = 0.0;
  c.baseline = disparity.T;
  return out;
}

nav_msgs::OccupancyGrid ToRos(const stand_in_line::navigation::OccupancyMap& map,
                              const std_msgs::Header& header) {
  using stand_in_line::navigation::CellState;
  nav_msgs::OccupancyGrid grid;
  grid.header = header;
  grid.info.map_load_time = header.stamp;
  grid.info.resolution = static_cast<float>(map.Resolution());
  grid.info.width = static_cast<uint32_t>(map.Width());
  grid.info.height = static_cast<uint32_t>(map.Height());
  grid.info.origin =
      ToRos(stand_in_line::Pose2{map.Origin().x(), map.Origin().y(), map.Origin().z()});
  grid.data.resize(static_cast<size_t>(map.Width()) * static_cast<size_t>(map.Height()));
  for (int j = 0; j < map.Height(); ++j) {
    for (int i = 0; i < map.Width(); ++i) {
      const CellState s = map.State(i, j);
      grid.data[static_cast<size_t>(j) * map.Width() + i] =
          s == CellState::kFree ? 0 : (s == CellState::kOccupied ? 100 : -1);
    }
  }
  return grid;
}

stand_in_line::navigation::OccupancyMap MapFromRos(const nav_msgs::OccupancyGrid& grid) {
  using stand_in_line::navigation::CellState;
  const std::size_t w = grid.info.width, h = grid.info.height;
  if (grid.data.size() != w * h || w == 0 || h == 0) {
    throw std::invalid_argument("map: " + std::to_string(grid.data.size()) + " cells for " +
                                std::to_string(w) + " x " + std::to_string(h));
  }
  if (!(grid.info.resolution > 0) || !std::isfinite(grid.info.resolution)) {
    throw std::invalid_argument("map: resolution " + std::to_string(grid.info.resolution));
  }
  const stand_in_line::Pose2 origin = FromRos(grid.info.origin);
  stand_in_line::navigation::OccupancyMap map(
      static_cast<int>(w), static_cast<int>(h), grid.info.resolution,
      {origin.x, origin.y, origin.yaw}, CellState::kUnknown);
  for (std::size_t j = 0; j < h; ++j) {
    for (std::size_t i = 0; i < w; ++i) {
      const std::int8_t v = grid.data[j * w + i];  // -1 unknown, else a probability in percent
      const CellState s = v >= 65 && v <= 100 ? CellState::kOccupied
                          : v >= 0 && v < 20  ? CellState::kFree
                                              : CellState::kUnknown;
      map.Set(static_cast<int>(i), static_cast<int>(j), s);
    }
  }
  return map;
}

geometry_msgs::Pose ToRos(const stand_in_line::Pose2& pose) {
  geometry_msgs::Pose p;
  p.position.x = pose.x;
  p.position.y = pose.y;
  p.orientation = YawToRos(pose.yaw);
  return p;
}

stand_in_line::Pose2 FromRos(const geometry_msgs::Pose& pose) {
  return {pose.position.x, pose.position.y, tf2::getYaw(pose.orientation)};
}

std_msgs::Header MakeHeader(const ros::Time& stamp, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = stamp;
  h.frame_id = frame;
  return h;
}

geometry_msgs::Quaternion YawToRos(double yaw) {
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, yaw);
  geometry_msgs::Quaternion out;
  out.x = q.x();
  out.y = q.y();
  out.z = q.z();
  out.w = q.w();
  return out;
}

Eigen::Isometry3d IsometryFromRos(const geometry_msgs::Transform& transform) {
  const auto& t = transform.translation;
  const auto& r = transform.rotation;
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  if (!(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z)) ||
      !q.coeffs().allFinite() || !(std::abs(q.norm() - 1.0) <= 0.1)) {
    throw std::invalid_argument("transform is not a finite translation and unit quaternion");
  }
  q.normalize();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = q.toRotationMatrix();
  out.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  return out;
}

boost::array<double, 36> PoseCovarianceToRos(const Eigen::Matrix3d& planar, double fixed_variance) {
  boost::array<double, 36> out{};
  constexpr int kIndex[3] = {0, 1, 5};  // x, y, yaw in (x, y, z, roll, pitch, yaw)
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[6 * kIndex[r] + kIndex[c]] = planar(r, c);
  }
  for (const int k : {2, 3, 4}) out[6 * k + k] = fixed_variance;
  return out;
}

Eigen::Matrix3d PlanarCovarianceFromRos(const boost::array<double, 36>& covariance) {
  Eigen::Matrix3d out;
  constexpr int kIndex[3] = {0, 1, 5};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = covariance[6 * kIndex[r] + kIndex[c]];
  }
  return out;
}

geometry_msgs::TransformStamped TransformToRos(const stand_in_line::Pose2& pose,
                                               const std_msgs::Header& header,
                                               const std::string& child) {
  geometry_msgs::TransformStamped t;
  t.header = header;
  t.child_frame_id = child;
  t.transform.translation.x = pose.x;
  t.transform.translation.y = pose.y;
  t.transform.rotation = YawToRos(pose.yaw);
  return t;
}

nav_msgs::Odometry OdometryToRos(const stand_in_line::Pose2& pose,
                                 const Eigen::Matrix3d& covariance,
                                 const stand_in_line::Velocity& velocity,
                                 const std_msgs::Header& header, const std::string& child) {
  nav_msgs::Odometry odom;
  odom.header = header;
  odom.child_frame_id = child;
  odom.pose.pose = ToRos(pose);
  odom.pose.covariance = PoseCovarianceToRos(covariance, 1e-9);
  odom.twist.twist.linear.x = velocity.v;
  odom.twist.twist.angular.z = velocity.w;
  return odom;
}

sensor_msgs::LaserScan LaserScanToRos(double angle_min, double angle_increment,
                                      const std::vector<double>& ranges,
                                      const std::vector<bool>& hit, double max_range_m,
                                      double scan_time_s, const std_msgs::Header& header) {
  sensor_msgs::LaserScan scan;
  scan.header = header;
  scan.angle_min = static_cast<float>(angle_min);
  scan.angle_increment = static_cast<float>(angle_increment);
  scan.angle_max = static_cast<float>(angle_min + angle_increment *
                                                      (ranges.empty() ? 0.0 : ranges.size() - 1.0));
  scan.scan_time = static_cast<float>(scan_time_s);
  scan.range_min = 0.0F;
  scan.range_max = static_cast<float>(max_range_m);
  scan.ranges.reserve(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    scan.ranges.push_back(i < hit.size() && hit[i] ? static_cast<float>(ranges[i])
                                                   : std::numeric_limits<float>::infinity());
  }
  return scan;
}

sensor_msgs::Range SonarToRos(double range_m, double field_of_view_rad, double max_range_m,
                              const std_msgs::Header& header) {
  sensor_msgs::Range range;
  range.header = header;
  range.radiation_type = sensor_msgs::Range::ULTRASOUND;
  range.field_of_view = static_cast<float>(field_of_view_rad);
  range.min_range = 0.0F;
  range.max_range = static_cast<float>(max_range_m);
  range.range = static_cast<float>(range_m);
  return range;
}

stand_in_line::Pose2 FromRos(const geometry_msgs::TransformStamped& t) {
  return {t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
}

geometry_msgs::Pose2D ToPose2D(const stand_in_line::Pose2& pose) {
  geometry_msgs::Pose2D p;
  p.x = pose.x;
  p.y = pose.y;
  p.theta = pose.yaw;
  return p;
}

stand_in_line::Pose2 FromRos(const geometry_msgs::Pose2D& pose) {
  return {pose.x, pose.y, pose.theta};
}

nav_msgs::Path PathToRos(const std::vector<Eigen::Vector2d>& points,
                         const std_msgs::Header& header) {
  nav_msgs::Path path;
  path.header = header;
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d d = k + 1 < points.size()
                                  ? points[k + 1] - points[k]
                                  : (k > 0 ? points[k] - points[k - 1] : Eigen::Vector2d(1, 0));
    geometry_msgs::PoseStamped p;
    p.header = header;
    p.pose = ToRos(stand_in_line::Pose2{points[k].x(), points[k].y(), std::atan2(d.y(), d.x())});
    path.poses.push_back(p);
  }
  return path;
}

visualization_msgs::Marker NewMarker(const std_msgs::Header& header, const std::string& ns, int id,
                                     int type) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.a = 1.0;
  return m;
}

geometry_msgs::Point ToPoint(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

}  // namespace stand_in_line_ros
