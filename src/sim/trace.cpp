#include "stand_in_line/sim/trace.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace stand_in_line::sim {
namespace {

using Role = TraceFrame::Person::Role;

constexpr double kJoinedWithin = 0.3;  // [m] from their place: standing in line, else walking
constexpr double kBodyRadius = 0.22;   // [m] drawn torso radius
constexpr double kMargin = 0.5;        // [m] around the view
constexpr int kTop = 28;               // [px] the title bar
constexpr int kLegendWidth = 250;      // [px]
constexpr int kMinHeight = 420;        // [px] the legend's height: the view is at least this
constexpr int kMinWidth = 560;         // [px] the view is at least this wide (the title fits)
constexpr int kGap = 26;               // [px] between the site's view and the detail's
constexpr double kDetailMargin = 1.5;  // [m] around what happened, in the detail view
// A detail view when what happened (with its margin) covers less than this part of the site.
constexpr double kDetailBelow = 0.3;

// Colours (BGR).
const cv::Scalar kWall(70, 70, 70);
const cv::Scalar kUnknown(215, 215, 215);
const cv::Scalar kGrid(235, 235, 235);
const cv::Scalar kService(0, 140, 0);
const cv::Scalar kEstimate(200, 0, 200);
const cv::Scalar kRobotEnd(0, 0, 200);
const cv::Scalar kStart(0, 170, 0);
const cv::Scalar kBlack(0, 0, 0);

cv::Scalar RoleColour(Role role) {
  switch (role) {
    case Role::kInLine:
      return {200, 90, 20};  // blue
    case Role::kJoining:
      return {210, 180, 0};  // cyan
    case Role::kServed:
      return {160, 40, 130};  // purple
    case Role::kBystander:
      return {0, 140, 255};  // orange
  }
  return {140, 140, 140};
}

cv::Scalar Fade(const cv::Scalar& c, double fade) {
  return c * (1.0 - fade) + cv::Scalar(255, 255, 255) * fade;
}

// The true path's colour at fraction a of the run: green to red.
cv::Scalar PathColour(double a) { return {0, 200 * (1.0 - a), 220 * a + 20}; }

struct View {
  double x0, y1, scale;
  cv::Point At(double x, double y) const {
    return {static_cast<int>(std::lround((x - x0) * scale)),
            static_cast<int>(std::lround((y1 - y) * scale))};
  }
  int Px(double m) const { return std::max(1, static_cast<int>(std::lround(m * scale))); }
};

void Text(cv::Mat* image, const std::string& text, cv::Point at, double size = 0.42,
          const cv::Scalar& colour = kBlack) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 1, cv::LINE_AA);
}

// The legend: one row per colour or mark, with a swatch drawn as in the view.
void DrawLegend(cv::Mat* image, const cv::Rect& area, double robot_radius_px, double t0,
                double t1) {
  cv::Mat panel = (*image)(area);
  panel.setTo(cv::Scalar(250, 250, 250));
  cv::rectangle(panel, cv::Rect(0, 0, area.width, area.height), cv::Scalar(180, 180, 180), 1);
  int y = 22;
  const int x = 10, sx = 38;  // swatch left and its centre; text from x + 50
  const auto row = [&](const std::string& text) {
    cv::putText(panel, text, cv::Point(x + 50, y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, kBlack, 1,
                cv::LINE_AA);
    y += 22;
  };
  cv::putText(panel, "legend", cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 1,
              cv::LINE_AA);
  y += 24;
  cv::rectangle(panel, cv::Rect(x + 10, y - 7, 36, 14), kWall, cv::FILLED);
  row("wall, furniture");
  cv::rectangle(panel, cv::Rect(x + 10, y - 7, 36, 14), kUnknown, cv::FILLED);
  row("outside the map");
  cv::drawMarker(panel, cv::Point(sx, y), kService, cv::MARKER_TILTED_CROSS, 14, 2);
  row("point of service");
  for (int k = 0; k < 6; ++k) {
    cv::line(panel, cv::Point(x + 10 + 6 * k, y), cv::Point(x + 16 + 6 * k, y), PathColour(k / 5.0),
             2, cv::LINE_AA);
  }
  row("robot, true path");
  cv::line(panel, cv::Point(x + 10, y), cv::Point(x + 36, y), kEstimate, 1, cv::LINE_AA);
  cv::circle(panel, cv::Point(x + 36, y), 4, kEstimate, 1, cv::LINE_AA);
  row("robot's estimate");
  cv::circle(panel, cv::Point(sx, y), 4, kStart, cv::FILLED);
  row("robot's start");
  const int r = std::clamp(static_cast<int>(std::lround(robot_radius_px)), 4, 9);
  cv::circle(panel, cv::Point(sx, y), r, kRobotEnd, 2, cv::LINE_AA);
  row("robot at the end");
  y += 6;
  const std::pair<Role, const char*> roles[] = {{Role::kInLine, "in line"},
                                                {Role::kJoining, "walking to the line"},
                                                {Role::kServed, "served, leaving"},
                                                {Role::kBystander, "bystander"}};
  for (const auto& [role, name] : roles) {
    cv::circle(panel, cv::Point(sx, y), 6, RoleColour(role), 2, cv::LINE_AA);
    cv::line(panel, cv::Point(sx, y), cv::Point(sx + 9, y), RoleColour(role), 2, cv::LINE_AA);
    row(std::string("person ") + name);
  }
  cv::line(panel, cv::Point(x + 10, y), cv::Point(x + 46, y), Fade(RoleColour(Role::kInLine), 0.5),
           1, cv::LINE_AA);
  row("a person's path");
  cv::drawMarker(panel, cv::Point(sx, y), RoleColour(Role::kServed), cv::MARKER_CROSS, 10, 2);
  row("left the scene");
  y += 6;
  row("t = " + std::to_string(static_cast<int>(std::lround(t0))) + " .. " +
      std::to_string(static_cast<int>(std::lround(t1))) + " s");
}

}  // namespace

void TraceRecorder::Record(const Simulation& sim, const Pose2& estimate, const std::string& state,
                           bool force) {
  if (every_s_ <= 0 || (sim.Time() + 1e-9 < next_ && !force)) return;
  next_ = sim.Time() + every_s_;
  TraceFrame f;
  f.time = sim.Time();
  f.robot = sim.TruePose();
  f.estimate = estimate;
  f.state = state;
  const std::vector<SimPerson>& people = sim.People();
  for (int i = 0; i < static_cast<int>(people.size()); ++i) {
    const SimPerson& p = people[i];
    if (p.role == SimPerson::Role::kLeft) continue;
    TraceFrame::Person q;
    q.id = i;
    q.x = p.spec.x;
    q.y = p.spec.y;
    q.facing = p.spec.facing;
    if (p.role == SimPerson::Role::kBystander) {
      q.role = Role::kBystander;
    } else {
      const Crowd& crowd = sim.crowd(p.line);
      const std::vector<int> order = crowd.LineOrder();
      if (std::find(order.begin(), order.end(), p.member) == order.end()) {
        q.role = Role::kServed;
      } else {
        const Pose2 spot = crowd.Spot(p.member);
        q.role =
            crowd.IsBeingServed(p.member) || std::hypot(q.x - spot.x, q.y - spot.y) < kJoinedWithin
                ? Role::kInLine
                : Role::kJoining;
      }
    }
    f.people.push_back(q);
  }
  frames_.push_back(std::move(f));
}

namespace {

struct Box {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  void Grow(double x, double y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  void Pad(double m) {
    x0 -= m;
    y0 -= m;
    x1 += m;
    y1 += m;
  }
  double Width() const { return x1 - x0; }
  double Height() const { return y1 - y0; }
};

// The trial in `canvas` as seen through `view`, with a scale bar in its lower left; returns the
// bar's left end and length [m].
std::pair<cv::Point, double> DrawScene(cv::Mat canvas, const View& view, const Scenario& scenario,
                                       const std::vector<TraceFrame>& frames, double robot_radius) {
  const navigation::OccupancyMap& map = scenario.map;
  const double scale = view.scale;
  const int width = canvas.cols, height = canvas.rows;
  const double x1 = view.x0 + width / scale, y0 = view.y1 - height / scale;
  // The map: occupied cells (walls, counters, furniture) dark, outside the map light grey.
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const Eigen::Vector2d w(view.x0 + (col + 0.5) / scale, view.y1 - (row + 0.5) / scale);
      const auto state = map.StateAt(w);
      if (state == navigation::CellState::kOccupied) {
        canvas.at<cv::Vec3b>(row, col) = {70, 70, 70};
      } else if (state == navigation::CellState::kUnknown) {
        canvas.at<cv::Vec3b>(row, col) = {215, 215, 215};
      }
    }
  }
  // Grid every metre, on the free floor only.
  const auto grid_line = [&](cv::Point a, cv::Point b) {
    cv::LineIterator it(canvas, a, b);
    for (int k = 0; k < it.count; ++k, ++it) {
      auto* px = reinterpret_cast<cv::Vec3b*>(*it);
      if ((*px)[0] == 255 && (*px)[1] == 255 && (*px)[2] == 255) *px = {235, 235, 235};
    }
  };
  for (double gx = std::ceil(view.x0); gx < x1; gx += 1.0) {
    grid_line(view.At(gx, y0), view.At(gx, view.y1));
  }
  for (double gy = std::ceil(y0); gy < view.y1; gy += 1.0) {
    grid_line(view.At(view.x0, gy), view.At(x1, gy));
  }
  for (const auto& sp : scenario.service_points) {
    const cv::Point c = view.At(sp.pose.x, sp.pose.y);
    cv::drawMarker(canvas, c, kService, cv::MARKER_TILTED_CROSS, std::max(10, view.Px(0.3)), 2);
    Text(&canvas, sp.name, c + cv::Point(7, -7), 0.4, cv::Scalar(0, 110, 0));
  }

  // People: each one's path (thin, faded, in the colour of their role then), then their last
  // pose bold, or an x where they were last seen when they left the scene.
  struct Last {
    TraceFrame::Person person;
    double time;
  };
  std::map<int, Last> last;
  std::map<int, TraceFrame::Person> previous;
  for (const TraceFrame& f : frames) {
    for (const auto& p : f.people) {
      if (const auto it = previous.find(p.id); it != previous.end()) {
        cv::line(canvas, view.At(it->second.x, it->second.y), view.At(p.x, p.y),
                 Fade(RoleColour(p.role), 0.5), 1, cv::LINE_AA);
      }
      previous[p.id] = p;
      last[p.id] = {p, f.time};
    }
  }
  const double t_end = frames.back().time;
  for (const auto& [id, l] : last) {
    const TraceFrame::Person& p = l.person;
    const cv::Point c = view.At(p.x, p.y);
    const cv::Scalar colour = RoleColour(p.role);
    if (l.time + 1e-9 < t_end) {
      cv::drawMarker(canvas, c, colour, cv::MARKER_CROSS, std::max(8, view.Px(0.3)), 2);
      continue;
    }
    cv::circle(canvas, c, std::max(3, view.Px(kBodyRadius)), colour, 2, cv::LINE_AA);
    cv::line(canvas, c, view.At(p.x + 0.35 * std::cos(p.facing), p.y + 0.35 * std::sin(p.facing)),
             colour, 2, cv::LINE_AA);
  }

  // The robot's estimate (thin) under its true path (green to red), its start and its base at
  // the end, with the estimate's base beside it.
  for (size_t i = 1; i < frames.size(); ++i) {
    cv::line(canvas, view.At(frames[i - 1].estimate.x, frames[i - 1].estimate.y),
             view.At(frames[i].estimate.x, frames[i].estimate.y), kEstimate, 1, cv::LINE_AA);
  }
  const double t0 = frames.front().time, t1 = std::max(t_end, t0 + 1e-9);
  for (size_t i = 1; i < frames.size(); ++i) {
    const double a = (frames[i].time - t0) / (t1 - t0);
    cv::line(canvas, view.At(frames[i - 1].robot.x, frames[i - 1].robot.y),
             view.At(frames[i].robot.x, frames[i].robot.y), PathColour(a), 2, cv::LINE_AA);
  }
  const Pose2& e = frames.back().estimate;
  cv::circle(canvas, view.At(e.x, e.y), view.Px(robot_radius), kEstimate, 1, cv::LINE_AA);
  const Pose2& r = frames.back().robot;
  const cv::Point rc = view.At(r.x, r.y);
  cv::circle(canvas, rc, view.Px(robot_radius), kRobotEnd, 2, cv::LINE_AA);
  cv::line(canvas, rc,
           view.At(r.x + robot_radius * std::cos(r.yaw), r.y + robot_radius * std::sin(r.yaw)),
           kRobotEnd, 2, cv::LINE_AA);
  const Pose2& s = frames.front().robot;
  cv::circle(canvas, view.At(s.x, s.y), std::max(3, view.Px(0.06)), kStart, cv::FILLED);

  // The scale bar, lower left on a white box: 5 m with a tick every metre, or 1 m when 5 m
  // would take more than half the view's width.
  const double bar_m = 5.0 * scale <= 0.5 * width ? 5.0 : 1.0;
  const int bar_px = static_cast<int>(std::lround(bar_m * scale));
  const cv::Point bar(12, height - 14);
  cv::rectangle(canvas, cv::Rect(bar.x - 6, bar.y - 26, bar_px + 44, 36), cv::Scalar(255, 255, 255),
                cv::FILLED);
  cv::rectangle(canvas, cv::Rect(bar.x - 6, bar.y - 26, bar_px + 44, 36), cv::Scalar(180, 180, 180),
                1);
  cv::line(canvas, bar, bar + cv::Point(bar_px, 0), kBlack, 2);
  for (int m = 0; m <= static_cast<int>(bar_m); ++m) {
    const int tx = bar.x + static_cast<int>(std::lround(m * scale));
    const int tick = (m == 0 || m == static_cast<int>(bar_m)) ? 8 : 5;
    cv::line(canvas, cv::Point(tx, bar.y - tick), cv::Point(tx, bar.y), kBlack, 1);
  }
  Text(&canvas, "0", bar + cv::Point(-3, -11), 0.38);
  if (bar_m > 1.0) Text(&canvas, "1", bar + cv::Point(view.Px(1.0) - 3, -11), 0.38);
  Text(&canvas, bar_m > 1.0 ? "5 m" : "1 m", bar + cv::Point(bar_px - 3, -11), 0.38);
  return {bar, bar_m};
}

}  // namespace

cv::Mat DrawTrace(const Scenario& scenario, const std::vector<TraceFrame>& frames,
                  double robot_radius, const std::string& title, double pixels_per_m,
                  int max_side_px, TraceLayout* layout) {
  if (frames.empty()) throw std::invalid_argument("DrawTrace: no frames");
  if (!(pixels_per_m > 0) || max_side_px < 200) {
    throw std::invalid_argument("DrawTrace: pixels_per_m must be > 0 and max_side_px >= 200");
  }
  // What happened (the robot, its estimate, the people, the service points), and the site:
  // every known cell of the map, and what happened.
  Box act;
  for (const TraceFrame& f : frames) {
    act.Grow(f.robot.x, f.robot.y);
    act.Grow(f.estimate.x, f.estimate.y);
    for (const auto& p : f.people) act.Grow(p.x, p.y);
  }
  for (const auto& sp : scenario.service_points) act.Grow(sp.pose.x, sp.pose.y);
  Box site = act;
  const navigation::OccupancyMap& map = scenario.map;
  const double res = map.Resolution();
  for (int j = 0; j < map.Height(); ++j) {
    for (int i = 0; i < map.Width(); ++i) {
      if (map.State(i, j) == navigation::CellState::kUnknown) continue;
      const Eigen::Vector2d c = map.CellCenter(i, j);
      site.Grow(c.x() - res / 2, c.y() - res / 2);
      site.Grow(c.x() + res / 2, c.y() + res / 2);
    }
  }
  site.Pad(kMargin);
  act.Pad(kDetailMargin);
  // A detail view below the site's when what happened covers a small part of it.
  const bool detail = act.Width() * act.Height() < kDetailBelow * site.Width() * site.Height();
  const int site_side = detail ? max_side_px * 3 / 4 : max_side_px;
  const double scale = std::min(
      pixels_per_m, static_cast<double>(site_side) / std::max(site.Width(), site.Height()));
  const int width = std::max(static_cast<int>(std::lround(site.Width() * scale)), kMinWidth);
  int height = static_cast<int>(std::lround(site.Height() * scale));
  double detail_scale = 0;
  int detail_height = 0;
  if (detail) {
    detail_scale =
        std::min({1.5 * pixels_per_m, width / act.Width(), 0.5 * max_side_px / act.Height()});
    detail_height = static_cast<int>(std::lround(act.Height() * detail_scale));
  } else {
    height = std::max(height, kMinHeight);
  }
  const int total = height + (detail ? kGap + detail_height : 0);
  cv::Mat image(std::max(total, kMinHeight) + kTop, width + kLegendWidth, CV_8UC3,
                cv::Scalar(255, 255, 255));
  const cv::Rect map_rect(0, kTop, width, height);
  const cv::Rect legend_rect(width, kTop, kLegendWidth, image.rows - kTop);
  const View view{site.x0, site.y1, scale};
  const auto [bar, bar_m] = DrawScene(image(map_rect), view, scenario, frames, robot_radius);
  cv::Rect detail_rect;
  if (detail) {
    detail_rect = cv::Rect(0, kTop + height + kGap, width, detail_height);
    // Centred on what happened, across the whole width.
    const double cx = 0.5 * (act.x0 + act.x1);
    const View dv{cx - 0.5 * width / detail_scale, act.y1, detail_scale};
    DrawScene(image(detail_rect), dv, scenario, frames, robot_radius);
    // Where the detail is in the site's view, and its caption.
    cv::rectangle(image(map_rect),
                  cv::Rect(view.At(dv.x0, act.y1), view.At(dv.x0 + width / detail_scale, act.y0)),
                  cv::Scalar(0, 0, 0), 1);
    Text(&image, "detail (the box above)", cv::Point(6, detail_rect.y - 5), 0.42);
  }
  DrawLegend(&image, legend_rect, robot_radius * scale, frames.front().time, frames.back().time);
  Text(&image, title, cv::Point(6, 19), 0.45);
  if (layout) {
    layout->map = map_rect;
    layout->detail = detail_rect;
    layout->legend = legend_rect;
    layout->pixels_per_m = scale;
    layout->detail_pixels_per_m = detail_scale;
    layout->scale_start = bar + map_rect.tl();
    layout->scale_m = bar_m;
  }
  return image;
}

}  // namespace stand_in_line::sim
