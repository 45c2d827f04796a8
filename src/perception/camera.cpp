#include "stand_in_line/perception/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "stand_in_line/common/image_file.h"

namespace stand_in_line::perception {
namespace {

std::vector<double> ReadMatrix(const YAML::Node& root, const std::string& key, int rows, int cols,
                               const std::string& path, bool required) {
  const YAML::Node node = root[key];
  if (!node) {
    if (required) throw std::runtime_error(path + ": missing field '" + key + "'");
    return {};
  }
  try {
    const YAML::Node data = node["data"];
    if (!data || !data.IsSequence()) {
      throw std::runtime_error(path + ": field '" + key + "' has no 'data' list");
    }
    auto values = data.as<std::vector<double>>();
    if (rows > 0 && static_cast<int>(values.size()) != rows * cols) {
      throw std::runtime_error(path + ": field '" + key + "' needs " + std::to_string(rows * cols) +
                               " values, has " + std::to_string(values.size()));
    }
    for (double v : values) {
      if (!std::isfinite(v)) throw std::runtime_error(path + ": field '" + key + "' not finite");
    }
    return values;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": field '" + key + "': " + e.msg);
  }
}

void WriteMatrix(YAML::Emitter& out, const std::string& key, const std::vector<double>& values,
                 int rows, int cols) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "rows" << YAML::Value << rows;
  out << YAML::Key << "cols" << YAML::Value << cols;
  out << YAML::Key << "data" << YAML::Value << YAML::Flow << values;
  out << YAML::EndMap;
}

}  // namespace

CameraInfo LoadCameraInfo(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open camera_info file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML (" + e.msg + ")");
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": not a camera_info mapping");
  CameraInfo info;
  try {
    if (!root["image_width"] || !root["image_height"]) {
      throw std::runtime_error(path + ": missing field 'image_width' or 'image_height'");
    }
    info.width = root["image_width"].as<int>();
    info.height = root["image_height"].as<int>();
    if (root["camera_name"]) info.camera_name = root["camera_name"].as<std::string>();
    if (root["distortion_model"]) {
      info.distortion_model = root["distortion_model"].as<std::string>();
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.msg);
  }
  if (info.width <= 0 || info.height <= 0) {
    throw std::runtime_error(path + ": image size must be positive");
  }
  if (static_cast<std::int64_t>(info.width) * info.height > kMaxImagePixels) {
    throw std::runtime_error(path + ": image size " + std::to_string(info.width) + " x " +
                             std::to_string(info.height) + " is more than the limit of " +
                             std::to_string(kMaxImagePixels) + " pixels");
  }
  info.K = ReadMatrix(root, "camera_matrix", 3, 3, path, true);
  info.D = ReadMatrix(root, "distortion_coefficients", 0, 0, path, false);
  auto rect = ReadMatrix(root, "rectification_matrix", 3, 3, path, false);
  if (!rect.empty()) info.R = rect;
  info.P = ReadMatrix(root, "projection_matrix", 3, 4, path, true);
  return info;
}

void SaveCameraInfo(const std::string& path, const CameraInfo& info) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << info.width;
  out << YAML::Key << "image_height" << YAML::Value << info.height;
  out << YAML::Key << "camera_name" << YAML::Value << info.camera_name;
  WriteMatrix(out, "camera_matrix", info.K, 3, 3);
  out << YAML::Key << "distortion_model" << YAML::Value << info.distortion_model;
  WriteMatrix(out, "distortion_coefficients", info.D, 1, static_cast<int>(info.D.size()));
  WriteMatrix(out, "rectification_matrix", info.R, 3, 3);
  WriteMatrix(out, "projection_matrix", info.P, 3, 4);
  out << YAML::EndMap;
  std::ofstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot write camera_info file");
  file << out.c_str() << "\n";
  if (!file) throw std::runtime_error(path + ": write failed");
}

PinholeCamera PinholeCamera::FromCameraInfo(const CameraInfo& info) {
  PinholeCamera c;
  c.width = info.width;
  c.height = info.height;
  const bool has_p = info.P.size() == 12 &&
                     std::any_of(info.P.begin(), info.P.end(), [](double v) { return v != 0.0; });
  if (has_p) {
    c.fx = info.P[0];
    c.fy = info.P[5];
    c.cx = info.P[2];
    c.cy = info.P[6];
  } else if (info.K.size() == 9) {
    c.fx = info.K[0];
    c.fy = info.K[4];
    c.cx = info.K[2];
    c.cy = info.K[5];
  }
  if (c.width <= 0 || c.height <= 0) throw std::runtime_error("camera_info: image size not > 0");
  if (!(c.fx > 0.0 && c.fy > 0.0)) {
    throw std::runtime_error("camera_info: focal lengths (P, or K when P is zero) are not > 0");
  }
  return c;
}

PinholeCamera PinholeCamera::Load(const std::string& path) {
  try {
    return FromCameraInfo(LoadCameraInfo(path));
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw std::runtime_error(path + ": " + what);
  }
}

StereoCalibration StereoCalibration::FromCameraInfo(const CameraInfo& left,
                                                    const CameraInfo& right) {
  const auto fail = [](const std::string& why) {
    throw std::runtime_error("calibration is not a rectified stereo pair: " + why);
  };
  if (left.width != right.width || left.height != right.height) {
    fail("left and right image sizes differ");
  }
  const auto& pl = left.P;
  const auto& pr = right.P;
  // Rectified pair: same fx, fy and cy; the left camera at the origin; the right one shifted
  // along x only (P_right[0,3] = -fx * baseline, P_right[1,3] = 0).
  const double tol = 1e-6 * std::max(1.0, std::abs(pl[0]));
  if (pl[0] <= 0.0 || pl[5] <= 0.0) fail("focal length in the left projection matrix is not > 0");
  if (std::abs(pl[0] - pr[0]) > tol || std::abs(pl[5] - pr[5]) > tol) {
    fail("left and right projection matrices have different focal lengths");
  }
  if (std::abs(pl[6] - pr[6]) > 1e-3) fail("left and right principal rows (cy) differ");
  if (std::abs(pl[3]) > tol || std::abs(pl[7]) > tol) {
    fail("left projection matrix has a translation");
  }
  if (std::abs(pr[7]) > tol) fail("right projection matrix has a vertical translation");
  if (std::abs(pl[1]) > tol || std::abs(pl[4]) > tol || std::abs(pr[1]) > tol) {
    fail("projection matrices are skewed");
  }
  StereoCalibration c;
  c.width = left.width;
  c.height = left.height;
  c.fx = pl[0];
  c.fy = pl[5];
  c.cx = pl[2];
  c.cy = pl[6];
  c.cx_offset = pl[2] - pr[2];
  c.baseline = -pr[3] / pr[0];
  if (!(c.baseline > 0.0)) {
    fail("right projection matrix gives no positive baseline (P[0,3] must be -fx*baseline < 0)");
  }
  return c;
}

StereoCalibration StereoCalibration::Load(const std::string& dir) {
  const CameraInfo left = LoadCameraInfo(dir + "/left.yaml");  // left first: errors in order
  const CameraInfo right = LoadCameraInfo(dir + "/right.yaml");
  return FromCameraInfo(left, right);
}

CameraInfo StereoCalibration::LeftInfo() const {
  CameraInfo info;
  info.camera_name = "left";
  info.width = width;
  info.height = height;
  info.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  info.D = {0, 0, 0, 0, 0};
  info.P = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
  return info;
}

CameraInfo StereoCalibration::RightInfo() const {
  CameraInfo info = LeftInfo();
  info.camera_name = "right";
  const double cxr = cx - cx_offset;
  info.K[2] = cxr;
  info.P = {fx, 0, cxr, -fx * baseline, 0, fy, cy, 0, 0, 0, 1, 0};
  return info;
}

void CheckMount(const CameraMount& mount) {
  const auto refuse = [](const char* field, double value, const char* range) {
    std::ostringstream text;
    text << "camera mount " << field << " = " << value << " is not " << range;
    throw std::invalid_argument(text.str());
  };
  if (!(std::isfinite(mount.height_m) && mount.height_m > 0.0 && mount.height_m <= 10.0)) {
    refuse("height_m", mount.height_m, "a height in (0, 10] m");
  }
  if (!(std::isfinite(mount.pan_rad) && std::abs(mount.pan_rad) <= 2.0 * M_PI)) {
    refuse("pan_rad", mount.pan_rad, "a finite angle within +-2 pi rad");
  }
  if (!(std::isfinite(mount.tilt_rad) && std::abs(mount.tilt_rad) < M_PI / 2.0)) {
    refuse("tilt_rad", mount.tilt_rad, "a finite angle strictly within +-pi/2 rad");
  }
  if (!(std::isfinite(mount.roll_rad) && std::abs(mount.roll_rad) < M_PI / 2.0)) {
    refuse("roll_rad", mount.roll_rad, "a finite angle strictly within +-pi/2 rad");
  }
}

CameraMount MountFromOpticalPose(const Eigen::Isometry3d& optical_in_base) {
  const Eigen::Matrix3d r = optical_in_base.linear();
  if (!r.allFinite() || !optical_in_base.translation().allFinite()) {
    throw std::invalid_argument("camera pose: not finite");
  }
  if (!(r.transpose() * r).isIdentity(1e-3) || r.determinant() < 0.0) {
    throw std::invalid_argument(
        "camera pose: the rotation is not orthonormal (or is a reflection)");
  }
  // The world's down seen in the optical frame is (sin roll cos tilt, cos roll cos tilt,
  // sin tilt) (camera.h); the optical axis lies in the vertical plane of the view's forward
  // direction, so its heading is the pan.
  const Eigen::Vector3d down = r.transpose() * Eigen::Vector3d(0.0, 0.0, -1.0);
  const Eigen::Vector3d axis = r.col(2);
  CameraMount mount;
  mount.height_m = optical_in_base.translation().z();
  mount.tilt_rad = std::asin(std::clamp(down.z(), -1.0, 1.0));
  mount.roll_rad = std::atan2(down.x(), down.y());
  mount.pan_rad = std::atan2(axis.y(), axis.x());
  if (std::hypot(axis.x(), axis.y()) < 1e-6) {
    throw std::invalid_argument("camera pose: the optical axis is vertical (no forward direction)");
  }
  CheckMount(mount);
  return mount;
}

}  // namespace stand_in_line::perception
