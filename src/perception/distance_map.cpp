#include "stand_in_line/perception/distance_map.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace stand_in_line::perception {
namespace {
constexpr const char* kSection = "distance_map";
}

DistanceMapOptions DistanceMapOptions::Load(OptionReader& reader) {
  DistanceMapOptions o;
  reader.Get("cell_size_m", &o.cell_size_m);
  reader.Get("lateral_half_width_m", &o.lateral_half_width_m);
  reader.Get("min_height_m", &o.min_height_m);
  reader.Get("max_height_m", &o.max_height_m);
  reader.Get("min_depth_m", &o.min_depth_m);
  reader.Get("max_depth_m", &o.max_depth_m);
  reader.Get("merge_depth_m", &o.merge_depth_m);
  reader.Finish();
  o.Validate();
  return o;
}

void DistanceMapOptions::Validate() const {
  RequireInRange(cell_size_m, 0.002, 0.10, kSection, "cell_size_m");
  RequireInRange(lateral_half_width_m, 0.1, 20.0, kSection, "lateral_half_width_m");
  RequireInRange(min_height_m, -1.0, 3.0, kSection, "min_height_m");
  RequireOption(max_height_m > min_height_m && max_height_m <= 5.0, kSection, "max_height_m",
                "must be above min_height_m and at most 5", max_height_m);
  RequirePositive(min_depth_m, kSection, "min_depth_m");
  RequireOption(max_depth_m > min_depth_m && max_depth_m <= 50.0, kSection, "max_depth_m",
                "must be above min_depth_m and at most 50", max_depth_m);
  RequireNonNegative(merge_depth_m, kSection, "merge_depth_m");
  RequireOption(
      (max_height_m - min_height_m) / cell_size_m * 2.0 * lateral_half_width_m / cell_size_m < 5e7,
      kSection, "cell_size_m", "gives a grid of more than 5e7 cells", cell_size_m);
}

Eigen::Vector3d DistanceMap::Point(int r, int c, double d) const {
  const Eigen::Vector2d xy = ToRobot(d, Lateral(c));
  return {xy.x(), xy.y(), Height(r)};
}

Eigen::Vector2d DistanceMap::ToRobot(double forward, double lateral) const {
  const double cp = std::cos(pan);
  const double sp = std::sin(pan);
  return {forward * cp - lateral * sp, forward * sp + lateral * cp};
}

size_t DistanceMap::Occupied() const {
  size_t n = 0;
  for (float d : depth) n += d > 0.0F ? 1 : 0;
  return n;
}

DistanceMapBuilder::DistanceMapBuilder(DistanceMapOptions options) : options_(std::move(options)) {
  options_.Validate();
}

namespace {

// Eq. 1 for every pixel with a depth: `depth_of(v, u)` gives the pixel's Z [m] in the camera's
// optical frame (X right, Y down, Z forward), 0 when it has none.
template <class DepthOf>
DistanceMap Fill(const DistanceMapOptions& o, const PinholeCamera& camera, const CameraMount& mount,
                 const DepthOf& depth_of) {
  DistanceMap map;
  map.cell = o.cell_size_m;
  map.min_height = o.min_height_m;
  map.min_lateral = -o.lateral_half_width_m;
  map.pan = mount.pan_rad;
  map.rows = static_cast<int>(std::ceil((o.max_height_m - o.min_height_m) / o.cell_size_m));
  map.cols = static_cast<int>(std::ceil(2.0 * o.lateral_half_width_m / o.cell_size_m));
  map.depth.assign(static_cast<size_t>(map.rows) * map.cols, 0.0F);
  std::vector<uint8_t> count(map.depth.size(), 0);  // pixels averaged per cell, saturating

  // Camera optical frame: X right, Y down, Z forward; X = (u - cx) Z / fx, Y = (v - cy) Z / fy.
  // Undoing the roll r gives X' = X cos r - Y sin r, Y' = X sin r + Y cos r; a camera tilted down
  // by t then sees, in the level view frame (forward, left, up):
  //   forward = Z cos t - Y' sin t,  left = -X',  up = h - Z sin t - Y' cos t.
  const double ct = std::cos(mount.tilt_rad);
  const double st = std::sin(mount.tilt_rad);
  const double cr = std::cos(mount.roll_rad);
  const double sr = std::sin(mount.roll_rad);
  const double inv_cell = 1.0 / o.cell_size_m;
  const auto merge = static_cast<float>(o.merge_depth_m);
  // X'/Z and Y'/Z are sums of a column part and a row part, so each pixel costs a depth and a
  // few multiplications.
  std::vector<double> left_cells_of_u(camera.width);  // column part of -X'/Z [cells / m]
  std::vector<double> y_of_u(camera.width);           // column part of Y'/Z
  for (int u = 0; u < camera.width; ++u) {
    const double xn = (u - camera.cx) / camera.fx;
    left_cells_of_u[u] = -(xn * cr) * inv_cell;
    y_of_u[u] = xn * sr;
  }
  const double row0 = (mount.height_m - o.min_height_m) * inv_cell;      // row coordinate at up = h
  const double pixel_cells = inv_cell / std::min(camera.fx, camera.fy);  // per m of z
  const double col0 = -map.min_lateral * inv_cell;
  const auto add = [&](size_t i, float f) {
    float& cell = map.depth[i];
    if (count[i] == 0 || f < cell - merge) {
      cell = f;  // first or nearer surface
      count[i] = 1;
    } else if (f <= cell + merge) {
      if (count[i] < 255) ++count[i];
      cell += (f - cell) / static_cast<float>(count[i]);  // same surface: running mean
    }
  };
  for (int v = 0; v < camera.height; ++v) {
    const double yn = (v - camera.cy) / camera.fy;     // Y / Z
    const double left_cells_row = yn * sr * inv_cell;  // row part of -X'/Z [cells / m]
    const double y_row = yn * cr;                      // row part of Y'/Z
    for (int u = 0; u < camera.width; ++u) {
      const double z = depth_of(v, u);
      if (!(z > 0.0)) continue;
      const double yp = y_row + y_of_u[u];  // Y'/Z
      const double forward = z * (ct - yp * st);
      if (forward < o.min_depth_m || forward > o.max_depth_m) continue;
      const double rf = row0 - z * ((st + yp * ct) * inv_cell);
      const double cf = col0 + z * (left_cells_of_u[u] + left_cells_row);
      // A pixel covers z/f metres; farther than f * cell it spans more than one cell, and is
      // written to every cell under it so that distant surfaces stay gap-free (else a wall at
      // 4.5 m turns into a lattice of isolated cells).
      const double half_foot = 0.5 * z * pixel_cells;  // [cells]
      const auto f = static_cast<float>(forward);
      // Outside the grid (or not a number): no cell; checked before any cast to int.
      if (!(rf + half_foot >= 0.0 && cf + half_foot >= 0.0 && rf - half_foot < map.rows &&
            cf - half_foot < map.cols && half_foot < map.rows + map.cols)) {
        continue;
      }
      if (half_foot <= 0.5) {  // within one cell: the cell of its centre
        if (rf < 0.0 || cf < 0.0) continue;
        const int r = static_cast<int>(rf);
        const int c = static_cast<int>(cf);
        if (r < map.rows && c < map.cols) add(static_cast<size_t>(r) * map.cols + c, f);
        continue;
      }
      const int r_lo = static_cast<int>(std::floor(rf - half_foot));
      const int r_hi = static_cast<int>(std::floor(rf + half_foot));
      const int c_lo = static_cast<int>(std::floor(cf - half_foot));
      const int c_hi = static_cast<int>(std::floor(cf + half_foot));
      for (int r = std::max(0, r_lo); r <= std::min(map.rows - 1, r_hi); ++r) {
        for (int c = std::max(0, c_lo); c <= std::min(map.cols - 1, c_hi); ++c) {
          add(static_cast<size_t>(r) * map.cols + c, f);
        }
      }
    }
  }
  return map;
}

std::string SizeText(int cols, int rows) {
  return std::to_string(cols) + "x" + std::to_string(rows);
}

}  // namespace

DistanceMap DistanceMapBuilder::Build(const cv::Mat& disparity,
                                      const StereoCalibration& calibration,
                                      const CameraMount& mount) const {
  CheckMount(mount);
  if (disparity.empty()) throw std::invalid_argument("disparity image is empty");
  if (disparity.type() != CV_16SC1 && disparity.type() != CV_32FC1 &&
      disparity.type() != CV_16UC1) {
    throw std::invalid_argument("disparity must be 16-bit (1/16 px) or 32-bit float (px)");
  }
  if (disparity.cols != calibration.width || disparity.rows != calibration.height) {
    throw std::invalid_argument("disparity size " + SizeText(disparity.cols, disparity.rows) +
                                " differs from the calibration's " +
                                SizeText(calibration.width, calibration.height));
  }
  // Eq. 1 with the paper's (y_i + f) written as the pinhole's y_i: the paper measures depth from
  // the image plane, f metres behind the lens, which is below a millimetre and meaningless when
  // f is in pixels: Z = f * b / d. One pixel format for the loop: OpenCV's fixed point, 1/16 px
  // (float input loses nothing that matters at 1/16 px; NaN becomes 0 = invalid); depths come
  // from a table indexed by the fixed-point disparity.
  cv::Mat fixed;
  if (disparity.type() == CV_16SC1) {
    fixed = disparity;
  } else {
    disparity.convertTo(fixed, CV_16S, disparity.type() == CV_32FC1 ? 16.0 : 1.0);
  }
  double max_fixed = 0.0;
  cv::minMaxLoc(fixed, nullptr, &max_fixed);
  const double fb = calibration.fx * calibration.baseline;
  std::vector<double> z_of_fixed(static_cast<size_t>(std::max(0.0, max_fixed)) + 1, 0.0);
  for (size_t k = 1; k < z_of_fixed.size(); ++k) {
    const double d = k / 16.0 + calibration.cx_offset;
    z_of_fixed[k] = d > 0.0 ? fb / d : 0.0;
  }
  return Fill(options_, calibration.Left(), mount, [&](int v, int u) {
    const int16_t d = fixed.ptr<int16_t>(v)[u];
    return d > 0 ? z_of_fixed[d] : 0.0;
  });
}

DistanceMap DistanceMapBuilder::BuildFromDepth(const cv::Mat& depth, const PinholeCamera& camera,
                                               const CameraMount& mount) const {
  CheckMount(mount);
  if (depth.empty()) throw std::invalid_argument("depth image is empty");
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1) {
    throw std::invalid_argument(
        "depth must be single-channel 16-bit (millimetres) or 32-bit float (metres), REP-118");
  }
  if (depth.cols != camera.width || depth.rows != camera.height) {
    throw std::invalid_argument("depth size " + SizeText(depth.cols, depth.rows) +
                                " differs from the camera_info's " +
                                SizeText(camera.width, camera.height));
  }
  if (depth.type() == CV_16UC1) {
    return Fill(options_, camera, mount,
                [&](int v, int u) { return 1e-3 * depth.ptr<uint16_t>(v)[u]; });
  }
  // NaN and +-inf (REP-118: no return, too near, too far) are no depth.
  return Fill(options_, camera, mount, [&](int v, int u) {
    const float z = depth.ptr<float>(v)[u];
    return std::isfinite(z) ? static_cast<double>(z) : 0.0;
  });
}

}  // namespace stand_in_line::perception
