#include "stand_in_line/ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <opencv2/imgproc.hpp>

namespace stand_in_line_ros {

namespace enc = sensor_msgs::image_encodings;
using stand_in_line::perception::DetectedPerson;

namespace {

// Bearing [rad] from the robot-frame origin (under the left camera) to the person.
double Bearing(const DetectedPerson& p) { return std::atan2(p.y, p.x); }

}  // namespace

double DetectionConfidence(const DetectedPerson& person, const PersonErrorModel& model) {
  if (!(model.slice_column_m > 0.0) || person.score <= 0.0) return 0.0;
  // Half-width of the chest ellipse across the line of sight: its support in the direction
  // perpendicular to the bearing, sqrt(a^2 cos^2(u) + b^2 sin^2(u)) with u the angle between the
  // major axis and that direction.
  const double across = Bearing(person) + M_PI_2;
  const double u = person.ellipse_theta - across;
  const double half_width = std::sqrt(std::pow(model.ellipse_a_m * std::cos(u), 2) +
                                      std::pow(model.ellipse_b_m * std::sin(u), 2));
  const double expected_columns = 2.0 * half_width / model.slice_column_m;
  return std::clamp(person.score / expected_columns, 0.0, 1.0);
}

std::vector<double> DetectionCovariance(const DetectedPerson& person,
                                        const PersonErrorModel& model) {
  const double range = std::hypot(person.x, person.y);
  double along = model.min_position_sigma_m;
  if (model.fx > 0.0 && model.baseline > 0.0) {
    along = std::max(along, range * range * model.disparity_sigma_px / (model.fx * model.baseline));
  }
  const double across = model.min_position_sigma_m;
  // R diag(along^2, across^2) R^T with R the rotation by the bearing.
  const double c = std::cos(Bearing(person));
  const double s = std::sin(Bearing(person));
  const double a2 = along * along;
  const double c2 = across * across;
  std::vector<double> cov(9, 0.0);
  cov[0] = c * c * a2 + s * s * c2;
  cov[1] = cov[3] = c * s * (a2 - c2);
  cov[4] = s * s * a2 + c * c * c2;
  cov[8] = model.facing_sigma_rad * model.facing_sigma_rad;
  return cov;
}

stand_in_line::Person ToRos(const DetectedPerson& person, const PersonErrorModel& model) {
  stand_in_line::Person msg;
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
  msg.confidence = DetectionConfidence(person, model);
  const auto cov = DetectionCovariance(person, model);
  std::copy(cov.begin(), cov.end(), msg.covariance.begin());
  return msg;
}

stand_in_line::PersonArray ToRos(const std::vector<DetectedPerson>& people,
                                 const std_msgs::Header& header, const PersonErrorModel& model) {
  stand_in_line::PersonArray msg;
  msg.header = header;
  msg.people.reserve(people.size());
  for (const auto& p : people) msg.people.push_back(ToRos(p, model));
  return msg;
}

DetectedPerson FromRos(const stand_in_line::Person& person) {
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

std::vector<DetectedPerson> FromRos(const stand_in_line::PersonArray& people) {
  std::vector<DetectedPerson> out;
  out.reserve(people.people.size());
  for (const auto& p : people.people) out.push_back(FromRos(p));
  return out;
}

stand_in_line::LineState ToRos(const std::vector<DetectedPerson>& people,
                               const stand_in_line::social::LineQuery& query,
                               const stand_in_line::social::LineResult& result,
                               const std_msgs::Header& header, int robot_place,
                               const std::string& robot_state, const PersonErrorModel& model) {
  stand_in_line::LineState msg;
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

std::vector<bool> ServersFreeFor(const stand_in_line::ServersFree& msg,
                                 const stand_in_line::behavior::ServicePoint& service,
                                 double tolerance_m) {
  std::vector<bool> result(service.servers.size(), false);
  const stand_in_line::LineServers* line = nullptr;
  double best = tolerance_m;
  for (const stand_in_line::LineServers& l : msg.lines) {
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
      ToRos(stand_in_line::navigation::Pose2{map.Origin().x(), map.Origin().y(), map.Origin().z()});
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

geometry_msgs::Pose ToRos(const stand_in_line::navigation::Pose2& pose) {
  geometry_msgs::Pose p;
  p.position.x = pose.x;
  p.position.y = pose.y;
  tf2::Quaternion q;
  q.setRPY(0, 0, pose.yaw);
  p.orientation.x = q.x();
  p.orientation.y = q.y();
  p.orientation.z = q.z();
  p.orientation.w = q.w();
  return p;
}

stand_in_line::navigation::Pose2 FromRos(const geometry_msgs::Pose& pose) {
  return {pose.position.x, pose.position.y, tf2::getYaw(pose.orientation)};
}

geometry_msgs::Pose2D ToPose2D(const stand_in_line::navigation::Pose2& pose) {
  geometry_msgs::Pose2D p;
  p.x = pose.x;
  p.y = pose.y;
  p.theta = pose.yaw;
  return p;
}

stand_in_line::navigation::Pose2 FromRos(const geometry_msgs::Pose2D& pose) {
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
    p.pose = ToRos(
        stand_in_line::navigation::Pose2{points[k].x(), points[k].y(), std::atan2(d.y(), d.x())});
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
