#include "stand_in_line/perception/hough.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace stand_in_line::perception {
namespace {
constexpr const char* kSection = "hough";

// Rim template of an ellipse with semi-axes a, b [m] inclined by theta, on a grid of `cell`.
HoughFitter::Stamp MakeStamp(double a, double b, double theta, double half_width, double cell,
                             double edge_weight) {
  HoughFitter::Stamp stamp;
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const int reach = static_cast<int>(std::ceil((std::max(a, b) + half_width) / cell)) + 1;
  for (int iy = -reach; iy <= reach; ++iy) {
    for (int ix = -reach; ix <= reach; ++ix) {
      const double qx = ix * cell;
      const double qy = iy * cell;
      // Into the ellipse's own frame.
      const double u = ct * qx + st * qy;
      const double v = -st * qx + ct * qy;
      // First-order distance to the ellipse F(u, v) = (u/a)^2 + (v/b)^2 = 1.
      const double f = u * u / (a * a) + v * v / (b * b);
      const double gu = 2.0 * u / (a * a);
      const double gv = 2.0 * v / (b * b);
      const double g = std::hypot(gu, gv);
      if (g <= 0.0) continue;
      const double dist = (f - 1.0) / g;
      if (std::abs(dist) > half_width + 0.5 * cell) continue;
      const double t = std::min(1.0, std::abs(dist) / std::max(half_width, 0.5 * cell));
      const double weight = 1.0 - (1.0 - edge_weight) * t;
      // Outward normal back in the robot frame.
      const double nx = ct * gu - st * gv;
      const double ny = st * gu + ct * gv;
      stamp.push_back({ix, iy, static_cast<float>(weight), static_cast<float>(std::atan2(ny, nx))});
    }
  }
  std::sort(stamp.begin(), stamp.end(),
            [](const auto& l, const auto& r) { return l.normal_angle < r.normal_angle; });
  return stamp;
}

}  // namespace

HoughOptions HoughOptions::Load(OptionReader& reader) {
  HoughOptions o;
  reader.Get("ellipse_a_m", &o.ellipse_a_m);
  reader.Get("ellipse_b_m", &o.ellipse_b_m);
  reader.Get("head_radius_m", &o.head_radius_m);
  reader.Get("planes", &o.planes);
  reader.Get("grid_cell_m", &o.grid_cell_m);
  reader.Get("rim_half_width_m", &o.rim_half_width_m);
  reader.Get("head_rim_half_width_m", &o.head_rim_half_width_m);
  reader.Get("rim_edge_weight", &o.rim_edge_weight);
  reader.Get("interpolate_planes", &o.interpolate_planes);
  reader.Get("visible_arc_only", &o.visible_arc_only);
  reader.Finish();
  o.Validate();
  return o;
}

void HoughOptions::Validate() const {
  RequireInRange(ellipse_a_m, 0.05, 1.0, kSection, "ellipse_a_m");
  RequireOption(ellipse_b_m > 0.02 && ellipse_b_m <= ellipse_a_m, kSection, "ellipse_b_m",
                "must be in (0.02, ellipse_a_m]", ellipse_b_m);
  RequireInRange(head_radius_m, 0.03, 0.3, kSection, "head_radius_m");
  RequireOption(planes >= 1 && planes <= 180, kSection, "planes", "must be in [1, 180]", planes);
  RequireInRange(grid_cell_m, 0.002, 0.05, kSection, "grid_cell_m");
  RequireInRange(rim_half_width_m, 0.0, 0.2, kSection, "rim_half_width_m");
  RequireInRange(head_rim_half_width_m, 0.0, 0.2, kSection, "head_rim_half_width_m");
  RequireInRange(rim_edge_weight, 0.0, 1.0, kSection, "rim_edge_weight");
}

HoughFitter::HoughFitter(HoughOptions options) : options_(std::move(options)) {
  options_.Validate();
  const auto& o = options_;
  for (int k = 0; k < o.planes; ++k) {
    ellipse_stamps_.push_back(MakeStamp(o.ellipse_a_m, o.ellipse_b_m, k * M_PI / o.planes,
                                        o.rim_half_width_m, o.grid_cell_m, o.rim_edge_weight));
  }
  circle_stamp_ = MakeStamp(o.head_radius_m, o.head_radius_m, 0.0, o.head_rim_half_width_m,
                            o.grid_cell_m, o.rim_edge_weight);
}

HoughPlane HoughFitter::MakePlane(const std::vector<Eigen::Vector2d>& points, double reach) const {
  Eigen::Vector2d lo = points.front();
  Eigen::Vector2d hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  HoughPlane plane;
  plane.cell = options_.grid_cell_m;
  const int margin = static_cast<int>(std::ceil(reach / plane.cell)) + 2;
  const int ix0 = static_cast<int>(std::floor(lo.x() / plane.cell)) - margin;
  const int iy0 = static_cast<int>(std::floor(lo.y() / plane.cell)) - margin;
  const int ix1 = static_cast<int>(std::ceil(hi.x() / plane.cell)) + margin;
  const int iy1 = static_cast<int>(std::ceil(hi.y() / plane.cell)) + margin;
  plane.origin = Eigen::Vector2d(ix0 * plane.cell, iy0 * plane.cell);
  plane.width = ix1 - ix0 + 1;
  plane.height = iy1 - iy0 + 1;
  plane.votes.assign(static_cast<size_t>(plane.width) * plane.height, 0.0F);
  return plane;
}

void HoughFitter::Vote(const Stamp& stamp, const std::vector<Eigen::Vector2d>& points,
                       const Eigen::Vector2d& camera, HoughPlane* plane) const {
  const auto by_angle = [](const StampEntry& e, float a) { return e.normal_angle < a; };
  const auto first = [&](float a) {
    return static_cast<size_t>(std::lower_bound(stamp.begin(), stamp.end(), a, by_angle) -
                               stamp.begin());
  };
  // The plane's margin (MakePlane) exceeds the stamp's reach, so every vote lands inside it and
  // an entry's vote is a fixed linear offset from the point's cell.
  const int w = plane->width;
  std::vector<ptrdiff_t> linear(stamp.size());
  for (size_t k = 0; k < stamp.size(); ++k) {
    linear[k] = static_cast<ptrdiff_t>(stamp[k].dy) * w + stamp[k].dx;
  }
  float* votes = plane->votes.data();
  const auto vote_range = [&](size_t begin, size_t end, int px, int py) {
    // The centre that would put this point on the rim: point - offset.
    float* at = votes + static_cast<ptrdiff_t>(py) * w + px;
    for (size_t k = begin; k < end; ++k) at[-linear[k]] += stamp[k].weight;
  };
  for (const auto& p : points) {
    const int px = static_cast<int>(std::lround((p.x() - plane->origin.x()) / plane->cell));
    const int py = static_cast<int>(std::lround((p.y() - plane->origin.y()) / plane->cell));
    if (!options_.visible_arc_only) {
      vote_range(0, stamp.size(), px, py);
      continue;
    }
    // Visible part: outward normal within 90 deg of the direction from the point to the camera.
    const Eigen::Vector2d to_cam = camera - p;
    const auto alpha = static_cast<float>(std::atan2(to_cam.y(), to_cam.x()));
    float lo = alpha - static_cast<float>(M_PI_2);
    float hi = alpha + static_cast<float>(M_PI_2);
    constexpr auto kPi = static_cast<float>(M_PI);
    if (lo < -kPi) {
      vote_range(0, first(hi), px, py);
      vote_range(first(lo + 2.0F * kPi), stamp.size(), px, py);
    } else if (hi >= kPi) {
      vote_range(first(lo), stamp.size(), px, py);
      vote_range(0, first(hi - 2.0F * kPi), px, py);
    } else {
      vote_range(first(lo), first(hi), px, py);
    }
  }
}

std::vector<HoughPlane> HoughFitter::EllipsePlanes(const std::vector<Eigen::Vector2d>& points,
                                                   const Eigen::Vector2d& camera) const {
  std::vector<HoughPlane> planes;
  if (points.empty()) return planes;
  const HoughPlane blank = MakePlane(points, options_.ellipse_a_m + options_.rim_half_width_m);
  for (const auto& stamp : ellipse_stamps_) {
    planes.push_back(blank);
    Vote(stamp, points, camera, &planes.back());
  }
  return planes;
}

namespace {
struct Peak {
  int ix = 0, iy = 0;
  float value = -1.0F;
};

Peak FindPeak(const HoughPlane& plane) {
  // Two passes: the maximum alone (a branch-free loop the compiler turns into SIMD max), then its
  // first cell; tracking the index in one loop would keep it scalar, and this scan is most of
  // the fit's time otherwise.
  const float* v = plane.votes.data();
  const size_t n = plane.votes.size();
  constexpr size_t kLanes = 8;  // independent maxima: no loop-carried dependency
  float lane[kLanes];
  std::fill(lane, lane + kLanes, -1.0F);
  size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (size_t j = 0; j < kLanes; ++j) lane[j] = v[i + j] > lane[j] ? v[i + j] : lane[j];
  }
  float value = -1.0F;
  for (; i < n; ++i) value = v[i] > value ? v[i] : value;
  for (const float l : lane) value = l > value ? l : value;
  size_t best = 0;
  while (best < n && v[best] != value) ++best;
  if (best == n) return {};
  return {static_cast<int>(best % plane.width), static_cast<int>(best / plane.width), value};
}

// Centre of the peak refined by the centroid of its 3x3 neighbourhood [m].
Eigen::Vector2d PeakCentre(const HoughPlane& plane, const Peak& peak) {
  double sx = 0.0;
  double sy = 0.0;
  double sw = 0.0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = peak.ix + dx;
      const int y = peak.iy + dy;
      if (x < 0 || y < 0 || x >= plane.width || y >= plane.height) continue;
      const double v = plane.at(x, y);
      sx += v * x;
      sy += v * y;
      sw += v;
    }
  }
  const double fx = sw > 0.0 ? sx / sw : peak.ix;
  const double fy = sw > 0.0 ? sy / sw : peak.iy;
  return plane.origin + plane.cell * Eigen::Vector2d(fx, fy);
}
}  // namespace

std::optional<EllipseFit> HoughFitter::FitEllipse(const std::vector<Eigen::Vector2d>& points,
                                                  const Eigen::Vector2d& camera) const {
  if (points.size() < 3) return std::nullopt;
  // One plane at a time in one buffer: only the planes' peaks are kept.
  HoughPlane plane = MakePlane(points, options_.ellipse_a_m + options_.rim_half_width_m);
  const int n = static_cast<int>(ellipse_stamps_.size());
  std::vector<Peak> peaks;
  peaks.reserve(n);
  int best = 0;
  EllipseFit fit;
  for (int k = 0; k < n; ++k) {
    if (k > 0) std::fill(plane.votes.begin(), plane.votes.end(), 0.0F);
    Vote(ellipse_stamps_[k], points, camera, &plane);
    peaks.push_back(FindPeak(plane));
    if (k == 0 || peaks[k].value > peaks[best].value) {
      best = k;
      fit.centre = PeakCentre(plane, peaks[k]);
    }
  }
  if (peaks[best].value <= 0.0F) return std::nullopt;
  fit.plane = best;
  fit.score = peaks[best].value;
  const double step = M_PI / n;
  double theta = best * step;
  if (options_.interpolate_planes && n >= 3) {
    // Planes are cyclic: theta and theta + pi are the same ellipse.
    const double sm = peaks[(best + n - 1) % n].value;
    const double s0 = peaks[best].value;
    const double sp = peaks[(best + 1) % n].value;
    const double denom = sm - 2.0 * s0 + sp;
    if (denom < 0.0) theta += std::clamp(0.5 * (sm - sp) / denom, -0.5, 0.5) * step;
  }
  theta = std::fmod(theta, M_PI);
  if (theta < 0.0) theta += M_PI;
  fit.theta = theta;
  return fit;
}

std::optional<CircleFit> HoughFitter::FitCircle(const std::vector<Eigen::Vector2d>& points,
                                                const Eigen::Vector2d& camera) const {
  if (points.size() < 3) return std::nullopt;
  HoughPlane plane = MakePlane(points, options_.head_radius_m + options_.head_rim_half_width_m);
  Vote(circle_stamp_, points, camera, &plane);
  const Peak peak = FindPeak(plane);
  if (peak.value <= 0.0F) return std::nullopt;
  return CircleFit{PeakCentre(plane, peak), peak.value};
}

}  // namespace stand_in_line::perception
