#include "stand_in_line/navigation/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <sstream>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace stand_in_line::navigation {
namespace {

constexpr const char* kSection = "planner";

std::string At(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

}  // namespace

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalBlocked:
      return "goal_blocked";
    case PlanStatus::kNoPath:
      return "no_path";
  }
  return "?";
}

GridPlannerOptions GridPlannerOptions::Load(OptionReader& reader) {
  GridPlannerOptions o;
  reader.Get("robot_radius_m", &o.robot_radius_m);
  reader.Get("inflation_margin_m", &o.inflation_margin_m);
  reader.Get("unknown_is_obstacle", &o.unknown_is_obstacle);
  reader.Get("clearance_band_m", &o.clearance_band_m);
  reader.Get("clearance_weight", &o.clearance_weight);
  reader.Get("endpoint_search_radius_m", &o.endpoint_search_radius_m);
  reader.Get("simplify", &o.simplify);
  reader.Get("obstacle_mark_radius_m", &o.obstacle_mark_radius_m);
  reader.Finish();
  o.Validate();
  return o;
}

void GridPlannerOptions::Validate() const {
  RequireInRange(robot_radius_m, 0.0, 10.0, kSection, "robot_radius_m");
  RequireInRange(inflation_margin_m, 0.0, 10.0, kSection, "inflation_margin_m");
  RequireInRange(clearance_band_m, 0.0, 10.0, kSection, "clearance_band_m");
  RequireInRange(clearance_weight, 0.0, 1000.0, kSection, "clearance_weight");
  RequireInRange(endpoint_search_radius_m, 0.0, 10.0, kSection, "endpoint_search_radius_m");
  RequireInRange(obstacle_mark_radius_m, 0.0, 10.0, kSection, "obstacle_mark_radius_m");
}

GridPlanner::GridPlanner(const OccupancyMap& map, GridPlannerOptions options)
    : options_(options),
      width_(map.Width()),
      height_(map.Height()),
      resolution_(map.Resolution()),
      origin_(map.Origin()) {
  options_.Validate();
  static_blocked_ = cv::Mat::zeros(height_, width_, CV_8U);
  for (int j = 0; j < height_; ++j) {
    for (int i = 0; i < width_; ++i) {
      const CellState s = map.State(i, j);
      const bool blocked =
          s == CellState::kOccupied || (s == CellState::kUnknown && options_.unknown_is_obstacle);
      static_blocked_.at<std::uint8_t>(j, i) = blocked ? 1 : 0;
    }
  }
  obstacles_ = cv::Mat::zeros(height_, width_, CV_8U);
  cv::Mat open(height_ + 2, width_ + 2, CV_8U, cv::Scalar(0));
  cv::Mat inner = open(cv::Rect(1, 1, width_, height_));
  inner.setTo(255);
  inner.setTo(0, static_blocked_);
  cv::Mat distance;
  cv::distanceTransform(open, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  static_distance_ = distance(cv::Rect(1, 1, width_, height_)).clone();
}

double GridPlanner::MapClearance(const Eigen::Vector2d& world) const {
  int i = 0, j = 0;
  if (!CellOf(world, &i, &j)) return 0.0;
  return std::max(0.0, (static_distance_.at<float>(j, i) - 0.5) * resolution_);
}

bool GridPlanner::CellOf(const Eigen::Vector2d& world, int* i, int* j) const {
  const double c = std::cos(origin_.z()), s = std::sin(origin_.z());
  const Eigen::Vector2d d = world - origin_.head<2>();
  *i = static_cast<int>(std::floor((c * d.x() + s * d.y()) / resolution_));
  *j = static_cast<int>(std::floor((-s * d.x() + c * d.y()) / resolution_));
  return *i >= 0 && *j >= 0 && *i < width_ && *j < height_;
}

Eigen::Vector2d GridPlanner::Center(int i, int j) const {
  const double c = std::cos(origin_.z()), s = std::sin(origin_.z());
  const double mx = (i + 0.5) * resolution_, my = (j + 0.5) * resolution_;
  return {origin_.x() + c * mx - s * my, origin_.y() + s * mx + c * my};
}

void GridPlanner::AddObstacles(const std::vector<Eigen::Vector2d>& points) {
  const int r = static_cast<int>(std::ceil(options_.obstacle_mark_radius_m / resolution_));
  const double r2 = std::pow(options_.obstacle_mark_radius_m / resolution_ + 0.5, 2);
  for (const Eigen::Vector2d& p : points) {
    int ci = 0, cj = 0;
    if (!p.allFinite() || !CellOf(p, &ci, &cj)) continue;
    for (int dj = -r; dj <= r; ++dj) {
      for (int di = -r; di <= r; ++di) {
        const int i = ci + di, j = cj + dj;
        if (i < 0 || j < 0 || i >= width_ || j >= height_ || di * di + dj * dj > r2) continue;
        auto& cell = obstacles_.at<std::uint8_t>(j, i);
        if (cell == 0) {
          cell = 1;
          ++obstacle_cells_;
          dirty_ = true;
        }
      }
    }
  }
}

void GridPlanner::ClearObstacles() {
  if (obstacle_cells_ == 0) return;
  obstacles_.setTo(0);
  obstacle_cells_ = 0;
  dirty_ = true;
}

void GridPlanner::Refresh() {
  if (!dirty_) return;
  // Distance to the nearest zero pixel: blocked cells are 0, and so is a one-cell border around
  // the map (outside the map is blocked).
  cv::Mat open(height_ + 2, width_ + 2, CV_8U, cv::Scalar(0));
  cv::Mat inner = open(cv::Rect(1, 1, width_, height_));
  inner.setTo(255);
  inner.setTo(0, static_blocked_);
  inner.setTo(0, obstacles_);
  cv::Mat distance;
  cv::distanceTransform(open, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  distance_ = distance(cv::Rect(1, 1, width_, height_)).clone();

  const double inflation = options_.robot_radius_m + options_.inflation_margin_m;
  cost_.create(height_, width_, CV_32F);
  for (int j = 0; j < height_; ++j) {
    const float* d = distance_.ptr<float>(j);
    auto* c = cost_.ptr<float>(j);
    for (int i = 0; i < width_; ++i) {
      const double clearance = (d[i] - 0.5) * resolution_;  // to the blocked cell's edge
      if (clearance < inflation) {
        c[i] = -1.0f;
      } else if (options_.clearance_band_m > 0 &&
                 clearance < inflation + options_.clearance_band_m) {
        const double t = 1.0 - (clearance - inflation) / options_.clearance_band_m;
        c[i] = static_cast<float>(1.0 + options_.clearance_weight * t);
      } else {
        c[i] = 1.0f;
      }
    }
  }
  dirty_ = false;
}

double GridPlanner::CellClearance(int i, int j) const {
  return std::max(0.0, (distance_.at<float>(j, i) - 0.5) * resolution_);
}

bool GridPlanner::Traversable(const Eigen::Vector2d& world) {
  Refresh();
  int i = 0, j = 0;
  return CellOf(world, &i, &j) && Free(i, j);
}

double GridPlanner::Clearance(const Eigen::Vector2d& world) {
  Refresh();
  int i = 0, j = 0;
  if (!CellOf(world, &i, &j)) return 0.0;
  return CellClearance(i, j);
}

bool GridPlanner::PathClear(const std::vector<Eigen::Vector2d>& path, std::size_t from_segment) {
  Refresh();
  for (std::size_t k = from_segment; k + 1 < path.size(); ++k) {
    const Eigen::Vector2d d = path[k + 1] - path[k];
    const int steps = std::max(1, static_cast<int>(std::ceil(d.norm() / (0.5 * resolution_))));
    for (int s = 0; s <= steps; ++s) {
      int i = 0, j = 0;
      if (!CellOf(path[k] + d * (static_cast<double>(s) / steps), &i, &j) || !Free(i, j)) {
        return false;
      }
    }
  }
  return true;
}

bool GridPlanner::NearestFree(int ci, int cj, int* fi, int* fj) const {
  const double max_cells = options_.endpoint_search_radius_m / resolution_;
  const int r = static_cast<int>(std::ceil(max_cells));
  double best = std::numeric_limits<double>::infinity();
  for (int dj = -r; dj <= r; ++dj) {
    for (int di = -r; di <= r; ++di) {
      const int i = ci + di, j = cj + dj;
      if (i < 0 || j < 0 || i >= width_ || j >= height_ || !Free(i, j)) continue;
      const double d = std::hypot(di, dj);
      if (d <= max_cells && d < best) {
        best = d;
        *fi = i;
        *fj = j;
      }
    }
  }
  return std::isfinite(best);
}

bool GridPlanner::SegmentKeeps(int i0, int j0, int i1, int j1, double min_clearance) const {
  const int steps = 2 * std::max(std::abs(i1 - i0), std::abs(j1 - j0));
  for (int s = 0; s <= steps; ++s) {
    const double t = steps == 0 ? 0.0 : static_cast<double>(s) / steps;
    const int i = static_cast<int>(std::lround(i0 + t * (i1 - i0)));
    const int j = static_cast<int>(std::lround(j0 + t * (j1 - j0)));
    if (!Free(i, j) || CellClearance(i, j) < min_clearance) return false;
  }
  return true;
}

Plan GridPlanner::MakePlan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  Refresh();
  Plan plan;
  int si = 0, sj = 0, gi = 0, gj = 0;
  const bool start_in = start.allFinite() && CellOf(start, &si, &sj);
  const bool goal_in = goal.allFinite() && CellOf(goal, &gi, &gj);
  if (!start_in || (!Free(si, sj) && !NearestFree(si, sj, &si, &sj))) {
    plan.status = PlanStatus::kStartBlocked;
    plan.message = "start " + At(start) + " is " + (start_in ? "blocked" : "outside the map") +
                   " and no traversable cell is within the search radius";
    return plan;
  }
  int csi = 0, csj = 0;
  CellOf(start, &csi, &csj);
  plan.start_moved = csi != si || csj != sj;
  if (!goal_in || (!Free(gi, gj) && !NearestFree(gi, gj, &gi, &gj))) {
    plan.status = PlanStatus::kGoalBlocked;
    plan.message = "goal " + At(goal) + " is " + (goal_in ? "blocked" : "outside the map") +
                   " and no traversable cell is within the search radius";
    return plan;
  }
  int cgi = 0, cgj = 0;
  CellOf(goal, &cgi, &cgj);
  plan.goal_moved = cgi != gi || cgj != gj;

  // A* over cells: g in metres times the cost factor; octile-distance heuristic (admissible: every
  // factor is >= 1). Diagonal steps may not cut a blocked corner.
  const int n = width_ * height_;
  std::vector<float> g(n, std::numeric_limits<float>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const auto heuristic = [&](int i, int j) {
    const int dx = std::abs(i - gi), dy = std::abs(j - gj);
    return static_cast<float>(resolution_ *
                              (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy)));
  };
  const int start_index = sj * width_ + si, goal_index = gj * width_ + gi;
  g[start_index] = 0;
  open.emplace(heuristic(si, sj), start_index);
  static constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const int k = open.top().second;
    open.pop();
    if (closed[k]) continue;
    closed[k] = 1;
    ++plan.expanded;
    if (k == goal_index) {
      found = true;
      break;
    }
    const int i = k % width_, j = k / width_;
    for (int d = 0; d < 8; ++d) {
      const int ni = i + kDi[d], nj = j + kDj[d];
      if (ni < 0 || nj < 0 || ni >= width_ || nj >= height_ || !Free(ni, nj)) continue;
      const bool diagonal = d >= 4;
      if (diagonal && (!Free(ni, j) || !Free(i, nj))) continue;
      const int nk = nj * width_ + ni;
      if (closed[nk]) continue;
      const float step = static_cast<float>((diagonal ? M_SQRT2 : 1.0) * resolution_) * 0.5f *
                         (cost_.at<float>(j, i) + cost_.at<float>(nj, ni));
      const float ng = g[k] + step;
      if (ng < g[nk]) {
        g[nk] = ng;
        parent[nk] = k;
        open.emplace(ng + heuristic(ni, nj), nk);
      }
    }
  }
  if (!found) {
    plan.status = PlanStatus::kNoPath;
    plan.message = "no path from " + At(start) + " to " + At(goal) + " on the grid inflated by " +
                   std::to_string(options_.robot_radius_m + options_.inflation_margin_m) + " m";
    return plan;
  }

  std::vector<int> cells;
  for (int k = goal_index; k != -1; k = parent[k]) cells.push_back(k);
  std::reverse(cells.begin(), cells.end());

  std::vector<int> kept;
  if (options_.simplify && cells.size() > 2) {
    // Greedy shortcuts from each kept cell to the farthest cell reachable by a straight segment
    // that is traversable and no closer to a wall than the cell path it replaces.
    std::size_t a = 0;
    kept.push_back(cells[0]);
    while (a + 1 < cells.size()) {
      std::size_t best = a + 1;
      double min_clear = std::min(CellClearance(cells[a] % width_, cells[a] / width_),
                                  CellClearance(cells[a + 1] % width_, cells[a + 1] / width_));
      for (std::size_t b = a + 2; b < cells.size(); ++b) {
        min_clear = std::min(min_clear, CellClearance(cells[b] % width_, cells[b] / width_));
        if (!SegmentKeeps(cells[a] % width_, cells[a] / width_, cells[b] % width_,
                          cells[b] / width_, min_clear - 0.5 * resolution_)) {
          break;
        }
        best = b;
      }
      kept.push_back(cells[best]);
      a = best;
    }
  } else {
    kept = cells;
  }

  plan.path.push_back(start);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const bool first = k == 0, last = k + 1 == kept.size();
    if (first && !plan.start_moved) continue;  // the start itself stands for its cell
    if (last && !plan.goal_moved) continue;    // the goal itself is appended below
    plan.path.push_back(Center(kept[k] % width_, kept[k] / width_));
  }
  if (!plan.goal_moved) plan.path.push_back(goal);
  if (plan.path.size() == 1) plan.path.push_back(plan.path.front());
  for (std::size_t k = 1; k < plan.path.size(); ++k) {
    plan.length_m += (plan.path[k] - plan.path[k - 1]).norm();
  }
  plan.status = PlanStatus::kOk;
  return plan;
}

}  // namespace stand_in_line::navigation
