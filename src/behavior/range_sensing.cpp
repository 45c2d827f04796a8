#include "stand_in_line/behavior/range_sensing.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>

namespace stand_in_line::behavior {
namespace {
constexpr const char* kSection = "stand_in_line.front";

struct LineFit {
  double residual = 0;
  double extent = 0;
  Eigen::Vector2d foot = Eigen::Vector2d::Zero();  // the line's point nearest the origin
};

// Total least squares: the fitted line runs along the principal axis of the points.
LineFit FitLine(const std::vector<Eigen::Vector2d>& points) {
  if (points.size() < 2) return {};
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);  // largest eigenvalue
  double lo = 0;
  double hi = 0;
  for (const auto& p : points) {
    const double t = (p - mean).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return {std::sqrt(std::max(0.0, eig.eigenvalues()(0))), hi - lo, mean - mean.dot(axis) * axis};
}
}  // namespace

FrontOptions FrontOptions::Load(OptionReader& reader) {
  FrontOptions o;
  reader.Get("cone_rad", &o.cone_rad);
  reader.Get("max_range_m", &o.max_range_m);
  reader.Get("cluster_gap_m", &o.cluster_gap_m);
  reader.Get("counter_max_residual_m", &o.counter_max_residual_m);
  reader.Get("counter_min_extent_m", &o.counter_min_extent_m);
  reader.Finish();
  o.Validate();
  return o;
}

void FrontOptions::Validate() const {
  RequireInRange(cone_rad, 0.01, M_PI / 2, kSection, "cone_rad");
  RequireInRange(max_range_m, 0.1, 20.0, kSection, "max_range_m");
  RequireInRange(cluster_gap_m, 0.001, 1.0, kSection, "cluster_gap_m");
  RequireInRange(counter_max_residual_m, 0.0, 0.5, kSection, "counter_max_residual_m");
  RequireInRange(counter_min_extent_m, 0.0, 5.0, kSection, "counter_min_extent_m");
}

const char* ToString(FrontKind kind) {
  switch (kind) {
    case FrontKind::kNothing:
      return "nothing";
    case FrontKind::kPerson:
      return "person";
    case FrontKind::kCounter:
      return "counter";
  }
  return "?";
}

FrontObservation ObserveFront(const RangeReadings& readings, const FrontOptions& options) {
  FrontObservation out;
  // Laser returns in the cone, ordered by bearing, so neighbours along the scan are adjacent.
  std::vector<std::pair<double, Eigen::Vector2d>> scan;
  for (const auto& p : readings.laser) {
    if (!p.allFinite()) continue;
    const double bearing = std::atan2(p.y(), p.x());
    if (std::abs(bearing) > options.cone_rad || p.norm() > options.max_range_m) continue;
    scan.emplace_back(bearing, p);
  }
  std::sort(scan.begin(), scan.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::vector<Eigen::Vector2d>> objects;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (i == 0 || (scan[i].second - scan[i - 1].second).norm() > options.cluster_gap_m) {
      objects.emplace_back();
    }
    objects.back().push_back(scan[i].second);
  }
  out.objects = static_cast<int>(objects.size());

  const std::vector<Eigen::Vector2d>* nearest = nullptr;
  Eigen::Vector2d nearest_point = Eigen::Vector2d::Zero();
  for (const auto& object : objects) {
    for (const auto& p : object) {
      if (p.norm() < out.range) {
        out.range = p.norm();
        nearest = &object;
        nearest_point = p;
      }
    }
  }
  if (nearest != nullptr) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();  // includes the nearest return itself
    for (const auto& [bearing, p] : scan) {
      if ((p - nearest_point).norm() <= kBodyWidthM) sum += p;
    }
    out.bearing = std::atan2(sum.y(), sum.x());
  }
  for (const auto& s : readings.sonar) {
    if (!std::isfinite(s.range) || !std::isfinite(s.bearing)) continue;
    if (std::abs(std::remainder(s.bearing, 2 * M_PI)) > options.cone_rad) continue;
    if (s.range > options.max_range_m || s.range <= 0) continue;
    out.range = std::min(out.range, s.range);
  }
  if (!std::isfinite(out.range)) return out;

  out.kind = FrontKind::kPerson;
  if (nearest != nullptr) {
    const LineFit fit = FitLine(*nearest);
    out.residual = fit.residual;
    out.extent = fit.extent;
    if (fit.residual <= options.counter_max_residual_m &&
        fit.extent >= options.counter_min_extent_m) {
      out.kind = FrontKind::kCounter;
      // Facing a flat counter squarely: along its normal, wherever on it the robot looks.
      if (fit.foot.norm() > 1e-6) out.bearing = std::atan2(fit.foot.y(), fit.foot.x());
    }
  }
  return out;
}

}  // namespace stand_in_line::behavior
