#include "stand_in_line/sim/generator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "stand_in_line/common/format.h"
#include "stand_in_line/common/geometry.h"

namespace stand_in_line::sim {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;

constexpr double kCell = 0.05;  // [m] the map's resolution
constexpr double kWall = 0.2;   // [m] wall thickness
constexpr double kSpacing = PlacementRules{}.initial_spacing_m;
constexpr int kMaxAttempts = 400;
constexpr std::uint8_t kFreeGrey = 254, kWallGrey = 0, kUnknownGrey = 205;

// The attempts' random streams: splitmix64 of (seed, attempt), so that attempt k of seed N is the
// same whatever happened before it. Draws are computed from the raw 64-bit output (not through
// std::uniform_real_distribution, whose algorithm the standard leaves open): the same seed gives
// the same files with any standard library.
std::uint64_t SplitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double U(double lo, double hi) {
    const double u = static_cast<double>(engine_() >> 11U) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * u;
  }
  int I(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(std::floor(U(0.0, 1.0) * (hi - lo + 1) - 1e-12));
  }
  bool P(double p) { return U(0.0, 1.0) < p; }
  double Sign() { return P(0.5) ? 1.0 : -1.0; }

 private:
  std::mt19937_64 engine_;
};

double Snap(double v) { return std::round(v / kCell) * kCell; }
// v to a multiple of unit (1, 0.1, 0.01, ...), divided last so that 12.1 prints as 12.1.
double Round(double v, double unit) {
  const double per = std::round(1.0 / unit);
  return std::round(v * per) / per;
}
double Deg(double d) { return d * M_PI / 180.0; }

struct Rect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  static Rect Of(const Vector2d& a, const Vector2d& b) {
    return {Snap(std::min(a.x(), b.x())), Snap(std::min(a.y(), b.y())),
            Snap(std::max(a.x(), b.x())), Snap(std::max(a.y(), b.y()))};
  }
  Rect Grown(double g) const { return {x0 - g, y0 - g, x1 + g, y1 + g}; }
  bool Contains(const Vector2d& p, double inset = 0.0) const {
    return p.x() >= x0 + inset && p.x() <= x1 - inset && p.y() >= y0 + inset && p.y() <= y1 - inset;
  }
  bool Overlaps(const Rect& o) const {  // interiors meet
    return x0 < o.x1 - 1e-9 && o.x0 < x1 - 1e-9 && y0 < o.y1 - 1e-9 && o.y0 < y1 - 1e-9;
  }
  double Distance(const Vector2d& p) const {
    const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
    const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
    return std::hypot(dx, dy);
  }
  Vector2d Center() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  double Width() const { return x1 - x0; }
  double Height() const { return y1 - y0; }
};

struct Disc {
  Vector2d c;
  double r = 0;
};

// A wall of the hall seen from inside: `n` points out of the hall, `t` along the wall.
struct Side {
  std::string name;  // in the canonical frame: north, south, west (the counter is east)
  Vector2d n, t;
};

// The rectangle spanned by local coordinates (u along t, v along n) from `base`.
Rect Local(const Vector2d& base, const Side& s, double u0, double u1, double v0, double v1) {
  return Rect::Of(base + u0 * s.t + v0 * s.n, base + u1 * s.t + v1 * s.n);
}

// Everything drawn, in the canonical frame (the counter on the east wall), before it is turned.
struct Draft {
  std::vector<Rect> hall, corridor, rooms, doors, blocks;
  std::vector<Disc> discs;
  std::vector<Vector2d> door_inside;  // a point 0.5 m into the hall (or room) at each doorway
  std::vector<Vector2d> door_axis;    // the doorway's direction across (unit)
  std::vector<std::string> door_between;
  std::vector<ServicePointSpec> points;
  std::vector<Pose2> bystanders;
  std::vector<std::string> bystander_kinds;
  Pose2 start;
  std::string start_kind;
  std::optional<Vector2d> arrivals_from;
  double arrivals_rate = 0;
  Lighting lighting = Lighting::kNormal;
  double time_limit_s = 600;
  nlohmann::ordered_json site, people;
};

bool InAny(const std::vector<Rect>& rects, const Vector2d& p, double inset = 0.0) {
  return std::any_of(rects.begin(), rects.end(),
                     [&](const Rect& r) { return r.Contains(p, inset); });
}

Vector2d Turn(const Vector2d& v, double a) {
  return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()};
}

// The map_server image of a draft's geometry (grid of kCell from `origin`, w x h cells).
cv::Mat Rasterize(const Draft& d, const Vector2d& origin, int w, int h) {
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(kUnknownGrey));
  const auto paint = [&](const Rect& r, std::uint8_t grey) {
    const int i0 = std::max(0, static_cast<int>(std::ceil((r.x0 - origin.x()) / kCell - 0.5)));
    const int i1 = std::min(w - 1, static_cast<int>(std::floor((r.x1 - origin.x()) / kCell - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((r.y0 - origin.y()) / kCell - 0.5)));
    const int j1 = std::min(h - 1, static_cast<int>(std::floor((r.y1 - origin.y()) / kCell - 0.5)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) img.at<std::uint8_t>(h - 1 - j, i) = grey;
    }
  };
  for (const auto* list : {&d.hall, &d.corridor, &d.rooms}) {
    for (const Rect& r : *list) paint(r.Grown(kWall), kWallGrey);
  }
  for (const auto* list : {&d.hall, &d.corridor, &d.rooms, &d.doors}) {
    for (const Rect& r : *list) paint(r, kFreeGrey);
  }
  for (const Rect& r : d.blocks) paint(r, kWallGrey);
  for (const Disc& c : d.discs) {
    const Rect box{c.c.x() - c.r, c.c.y() - c.r, c.c.x() + c.r, c.c.y() + c.r};
    const int i0 = std::max(0, static_cast<int>(std::floor((box.x0 - origin.x()) / kCell)));
    const int i1 = std::min(w - 1, static_cast<int>(std::ceil((box.x1 - origin.x()) / kCell)));
    const int j0 = std::max(0, static_cast<int>(std::floor((box.y0 - origin.y()) / kCell)));
    const int j1 = std::min(h - 1, static_cast<int>(std::ceil((box.y1 - origin.y()) / kCell)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Vector2d p = origin + Vector2d((i + 0.5) * kCell, (j + 0.5) * kCell);
        if ((p - c.c).norm() <= c.r) img.at<std::uint8_t>(h - 1 - j, i) = kWallGrey;
      }
    }
  }
  return img;
}

navigation::MapMetadata Metadata(const Vector2d& origin) {
  navigation::MapMetadata m;
  m.image = "map.pgm";
  m.resolution = kCell;
  m.origin = Eigen::Vector3d(origin.x(), origin.y(), 0.0);
  m.occupied_thresh = 0.65;
  m.free_thresh = 0.196;
  return m;
}

// The grid that holds a draft: the free floor's bounding box (its minimum at (0, 0) after
// Normalize) and 1 m around it.
void Grid(const Draft& d, Vector2d* origin, int* w, int* h) {
  Rect box{1e9, 1e9, -1e9, -1e9};
  for (const auto* list : {&d.hall, &d.corridor, &d.rooms}) {
    for (const Rect& r : *list) {
      box = {std::min(box.x0, r.x0), std::min(box.y0, r.y0), std::max(box.x1, r.x1),
             std::max(box.y1, r.y1)};
    }
  }
  *origin = Vector2d(box.x0 - 1.0, box.y0 - 1.0);
  *w = static_cast<int>(std::lround((box.Width() + 2.0) / kCell));
  *h = static_cast<int>(std::lround((box.Height() + 2.0) / kCell));
}

// People at time 0 as the simulator stands them (for distances while drawing).
std::vector<Vector2d> PeopleOf(const Draft& d) {
  std::vector<Vector2d> out;
  for (const ServicePointSpec& sp : d.points) {
    for (int k = 0; k < sp.people_in_line; ++k) out.push_back(PointAlongLine(sp, k * kSpacing));
  }
  for (const Pose2& b : d.bystanders) out.emplace_back(b.x, b.y);
  return out;
}

double NearestPerson(const std::vector<Vector2d>& people, const Vector2d& p) {
  double best = 1e9;
  for (const Vector2d& q : people) best = std::min(best, (q - p).norm());
  return best;
}

// The lane a line keeps clear of furniture: from its point through two places beyond its end.
double LaneDistance(const ServicePointSpec& sp, const Rect& r) {
  const double end = (sp.people_in_line + 2) * kSpacing + 0.5;
  double best = 1e9;
  for (double s = 0; s <= end; s += 0.1) best = std::min(best, r.Distance(PointAlongLine(sp, s)));
  return best;
}

// One candidate in the canonical frame; nullopt when a draw does not fit (the next attempt
// draws again).
std::optional<Draft> DrawCanonical(Rng& rng, Task task) {
  Draft d;
  const double W = Snap(rng.U(6.0, 40.0));
  const double H = Snap(rng.U(6.0, std::min(25.0, W)));
  std::string shape = "rectangle";
  if (rng.P(0.3)) {
    const double a = Snap(rng.U(0.3, 0.5) * W), b = Snap(rng.U(0.3, 0.5) * H);
    if (rng.P(0.5)) {
      shape = "L-shaped (north-west corner cut)";
      d.hall = {{0, 0, W, H - b}, {a, H - b, W, H}};
    } else {
      shape = "L-shaped (south-west corner cut)";
      d.hall = {{0, b, W, H}, {a, 0, W, b}};
    }
  } else {
    d.hall = {{0, 0, W, H}};
  }

  // The counter on the east wall and its servers.
  const double pick = rng.U(0.0, 1.0);
  int servers = pick < 0.6 ? 1 : (pick < 0.85 ? 2 : 3);
  const bool fed = servers > 1 && rng.P(0.5);
  const double server_gap = rng.U(1.6, 2.2);
  const double end0 = rng.U(0.5, 2.0), end1 = rng.U(0.5, 2.0);
  const double length = (servers - 1) * server_gap + end0 + end1;
  if (length > H - 0.4) return std::nullopt;
  const double depth = Snap(rng.U(0.6, 0.9));
  const double c0 = Snap(rng.U(0.0, H - length));
  const Rect counter{W - depth, c0, W, Snap(c0 + length)};
  d.blocks.push_back(counter);
  const double face = W - depth;
  const double tilt = Deg(rng.U(-10.0, 10.0));
  std::vector<double> server_y;
  for (int k = 0; k < servers; ++k) server_y.push_back(c0 + end0 + k * server_gap);
  const auto service = [&rng](ServicePointSpec* sp) {
    sp->service_time_min_s = Round(rng.U(8.0, 30.0), 1.0);
    sp->service_time_max_s = sp->service_time_min_s + Round(rng.U(5.0, 30.0), 1.0);
    sp->service_time_given = true;
  };
  if (fed) {
    ServicePointSpec line;
    line.name = "line";
    const double wait = rng.U(2.5, 3.5);
    double mean_y = 0;
    for (double y : server_y) mean_y += y / servers;
    line.pose = {face - wait, mean_y, 0.0};
    line.line_direction = WrapAngle(M_PI + tilt);
    line.people_in_line = rng.I(0, 8);
    service(&line);
    for (int k = 0; k < servers; ++k) {
      ServicePointSpec till;
      till.name = "till_" + std::to_string(k + 1);
      till.pose = {face - 0.6, server_y[k], 0.0};
      till.line_direction = M_PI;
      line.feeds.push_back(till.name);
      d.points.push_back(till);
    }
    line.mean_service_s =
        0.5 * (line.service_time_min_s + line.service_time_max_s) / static_cast<double>(servers);
    d.points.insert(d.points.begin(), line);
  } else {
    for (int k = 0; k < servers; ++k) {
      ServicePointSpec sp;
      sp.name = servers == 1 ? "counter" : "counter_" + std::to_string(k + 1);
      sp.pose = {face - 0.6, server_y[k], 0.0};
      sp.line_direction = WrapAngle(M_PI + tilt);
      sp.people_in_line = rng.I(0, 8);
      service(&sp);
      sp.mean_service_s = 0.5 * (sp.service_time_min_s + sp.service_time_max_s);
      d.points.push_back(sp);
    }
  }
  // Which people face away from the one ahead.
  for (ServicePointSpec& sp : d.points) {
    for (int k = 0; k < sp.people_in_line; ++k) {
      if (rng.P(0.1)) sp.backwards.push_back(k);
    }
  }
  // A single line may bend, and then may follow a piece of furniture.
  std::optional<Rect> followed;
  ServicePointSpec& first = d.points.front();
  if (d.points.size() - (fed ? servers : 0) == 1 && first.people_in_line >= 3 && rng.P(0.3)) {
    const int k = rng.I(1, first.people_in_line - 2);
    const Vector2d dir(std::cos(first.line_direction), std::sin(first.line_direction));
    const Vector2d bend = Vector2d(first.pose.x, first.pose.y) + k * kSpacing * dir;
    const Vector2d new_dir = Turn(dir, rng.Sign() * Deg(rng.U(30.0, 75.0)));
    const Vector2d last = bend + ((first.people_in_line - k) * kSpacing + 0.5) * new_dir;
    first.line_path = {bend, last};
    if (rng.P(0.5)) {
      const Vector2d c = bend + rng.U(1.3, 2.0) * dir;
      const double half = rng.U(0.3, 0.6);
      followed = Rect::Of(c - Vector2d(half, half), c + Vector2d(half, half));
      if (LaneDistance(first, *followed) < 0.45) return std::nullopt;
      d.blocks.push_back(*followed);
    }
  }

  // A room, directly behind a door or down a corridor, on a wall other than the counter's.
  const bool room = task == Task::kCoffee || rng.P(0.5);
  nlohmann::ordered_json room_j = nullptr;
  if (room) {
    const std::vector<Side> sides = {
        {"north", {0, 1}, {1, 0}}, {"south", {0, -1}, {-1, 0}}, {"west", {-1, 0}, {0, 1}}};
    const Side side = sides[rng.I(0, 2)];
    // The wall's line and the door's centre along it.
    const double along_len = side.name == "west" ? H : W;
    const Vector2d corner = side.name == "north"   ? Vector2d(0, H)
                            : side.name == "south" ? Vector2d(W, 0)
                                                   : Vector2d(0, 0);
    const double corridor_w = rng.U(1.4, 2.4);
    const double door_w = rng.U(0.9, std::min(1.6, corridor_w));
    const double u = rng.U(1.0 + corridor_w / 2, along_len - 1.0 - corridor_w / 2);
    // The door's centre must be on the hall's boundary (an L's cut corner is not).
    const Vector2d door_c = corner + u * side.t;
    for (double du : {-door_w / 2, 0.0, door_w / 2}) {
      if (!InAny(d.hall, door_c + du * side.t - 0.1 * side.n) ||
          InAny(d.hall, door_c + du * side.t + 0.3 * side.n)) {
        return std::nullopt;
      }
    }
    const auto door = [&](const Vector2d& c, const Side& s, double width,
                          const std::string& between) {
      d.doors.push_back(Local(c, s, -width / 2, width / 2, -0.05, kWall + 0.05));
      d.door_inside.emplace_back(c - 0.5 * s.n);
      d.door_axis.push_back(s.n);
      d.door_between.push_back(between);
    };
    const double room_w = rng.U(4.0, 9.0), room_d = rng.U(4.0, 8.0);
    Vector2d end = door_c;  // where the room's door is, on the last wall
    Side last = side;
    double last_w = corridor_w;
    std::string via;
    if (rng.P(0.35)) {
      via = "a door";
      door(door_c, side, door_w, "hall-room");
      last_w = door_w;
    } else {
      const double l1 = rng.U(3.0, 12.0);
      door(door_c, side, door_w, "hall-corridor");
      d.corridor.push_back(Local(door_c, side, -corridor_w / 2, corridor_w / 2, kWall, kWall + l1));
      end = door_c + (kWall + l1) * side.n;
      via = "a corridor (" + FormatFixed(corridor_w, 1) + " m wide, " + FormatFixed(l1, 1) + " m";
      if (rng.P(0.5)) {
        const double turn = rng.Sign();
        const double l2 = rng.U(3.0, 12.0);
        Side next{"", turn * side.t, -turn * side.n};  // t keeps the right-handed (t, n) pair
        next.t = Vector2d(-next.n.y(), next.n.x());
        const Vector2d centre = end - corridor_w / 2 * side.n;
        d.corridor.push_back(
            Local(centre, next, -corridor_w / 2, corridor_w / 2, -corridor_w / 2, l2));
        end = centre + l2 * next.n;
        last = next;
        via += ", a turn, " + FormatFixed(l2, 1) + " m";
      }
      via += ")";
    }
    const double room_door_w = rng.U(0.9, std::min(1.6, last_w));
    const double lateral = rng.U(room_door_w / 2 + 0.3, room_w - room_door_w / 2 - 0.3);
    // The room begins beyond the last wall (`end` is that wall's inner face).
    const Vector2d room_base = end;
    const Rect r = Local(room_base, last, -lateral, room_w - lateral, kWall, kWall + room_d);
    // Nothing may meet what it is not joined to (walls of 0.2 m on both sides).
    // (A room behind a door shares the hall's wall; everything else keeps two walls apart.)
    for (const Rect& h : d.hall) {
      if (r.Overlaps(h.Grown((via == "a door" ? 1 : 2) * kWall))) return std::nullopt;
      for (size_t k = 1; k < d.corridor.size(); ++k) {
        if (d.corridor[k].Overlaps(h.Grown(2 * kWall))) return std::nullopt;
      }
    }
    if (d.corridor.size() == 2 && r.Overlaps(d.corridor[0].Grown(2 * kWall))) return std::nullopt;
    if (via != "a door") door(room_base, last, room_door_w, "corridor-room");
    d.rooms.push_back(r);
    // A desk in the room, away from its door.
    for (int tries = 0; tries < 20; ++tries) {
      const double dw = rng.U(1.2, 1.6), dd = rng.U(0.6, 0.8);
      const Vector2d c(rng.U(r.x0 + 0.3 + dw / 2, r.x1 - 0.3 - dw / 2),
                       rng.U(r.y0 + 0.3 + dd / 2, r.y1 - 0.3 - dd / 2));
      const Rect desk = Rect::Of(c - Vector2d(dw / 2, dd / 2), c + Vector2d(dw / 2, dd / 2));
      if (desk.Distance(room_base) < 1.6) continue;
      d.blocks.push_back(desk);
      break;
    }
    room_j = {{"size_m", {Round(r.Width(), 0.1), Round(r.Height(), 0.1)}},
              {"wall", side.name},
              {"via", via},
              {"doors_m", nlohmann::ordered_json::array()}};
  }

  // Pillars and tables in the hall, off the service area, the lanes and the doorways.
  double area = 0;
  for (const Rect& h : d.hall) area += h.Width() * h.Height();
  const Rect service_area{face - (fed ? 4.0 : 2.0), counter.y0 - 0.6, face, counter.y1 + 0.6};
  const int pillars = rng.I(0, 3);
  const int tables = rng.I(0, std::min(6, static_cast<int>(area / 25.0)));
  int placed_pillars = 0, placed_tables = 0;
  std::vector<Rect> furniture;
  if (followed) furniture.push_back(*followed);
  for (int k = 0; k < pillars + tables; ++k) {
    const bool pillar = k < pillars;
    for (int tries = 0; tries < 30; ++tries) {
      const bool round = pillar && rng.P(0.5);
      double hx = 0, hy = 0;
      if (pillar) {
        hx = hy = rng.U(0.2, 0.4);
      } else {
        hx = rng.U(0.35, 0.8);
        hy = rng.U(0.3, 0.5);
        if (rng.P(0.5)) std::swap(hx, hy);
      }
      const Vector2d c(rng.U(0.5, W - 0.5), rng.U(0.5, H - 0.5));
      const Rect box = Rect::Of(c - Vector2d(hx, hy), c + Vector2d(hx, hy));
      bool ok = InAny(d.hall, {box.x0 - 0.5, box.y0 - 0.5}) &&
                InAny(d.hall, {box.x1 + 0.5, box.y0 - 0.5}) &&
                InAny(d.hall, {box.x0 - 0.5, box.y1 + 0.5}) &&
                InAny(d.hall, {box.x1 + 0.5, box.y1 + 0.5}) && !box.Overlaps(service_area);
      for (const Vector2d& p : d.door_inside) ok = ok && box.Distance(p) > 1.4;
      for (const ServicePointSpec& sp : d.points) ok = ok && LaneDistance(sp, box) > 0.7;
      for (const Rect& f : furniture) ok = ok && !box.Overlaps(f.Grown(0.9));
      if (!ok) continue;
      furniture.push_back(box);
      if (round) {
        d.discs.push_back({c, hx});
      } else {
        d.blocks.push_back(box);
      }
      ++(pillar ? placed_pillars : placed_tables);
      break;
    }
  }

  d.site = {
      {"hall_m", {Round(W, 0.1), Round(H, 0.1)}},
      {"shape", shape},
      {"counter_wall", "east"},
      {"servers", servers},
      {"layout", fed ? "one line feeding the servers" : (servers > 1 ? "a line each" : "one line")},
      {"pillars", placed_pillars},
      {"tables", placed_tables},
      {"line_follows_furniture", followed.has_value()},
      {"room", room_j}};
  if (room) {
    for (size_t k = 0; k < d.doors.size(); ++k) {
      const Rect& r = d.doors[k];
      d.site["room"]["doors_m"].push_back(Round(std::max(r.Width(), r.Height()), 0.05));
    }
  }
  return d;
}

// Turns a draft by q quarter turns about the origin and moves its free floor's corner to (0, 0).
void Normalize(Draft* d, int q) {
  const double a = q * M_PI / 2;
  const auto rot = [a](const Vector2d& p) -> Vector2d { return Turn(p, a); };
  const auto rot_rect = [&rot](Rect* r) {
    *r = Rect::Of(rot({r->x0, r->y0}), rot({r->x1, r->y1}));
  };
  for (auto* list : {&d->hall, &d->corridor, &d->rooms, &d->doors, &d->blocks}) {
    for (Rect& r : *list) rot_rect(&r);
  }
  Vector2d lo(1e9, 1e9);
  for (const auto* list : {&d->hall, &d->corridor, &d->rooms}) {
    for (const Rect& r : *list) lo = lo.cwiseMin(Vector2d(r.x0, r.y0));
  }
  const Vector2d t = -lo;
  const auto move = [&](const Vector2d& p) -> Vector2d { return rot(p) + t; };
  for (auto* list : {&d->hall, &d->corridor, &d->rooms, &d->doors, &d->blocks}) {
    for (Rect& r : *list) r = Rect::Of({r.x0 + t.x(), r.y0 + t.y()}, {r.x1 + t.x(), r.y1 + t.y()});
  }
  for (Disc& c : d->discs) c.c = move(c.c);
  for (Vector2d& p : d->door_inside) p = move(p);
  for (Vector2d& v : d->door_axis) v = rot(v);
  const auto pose = [&](Pose2* p) {
    const Vector2d v = move({p->x, p->y});
    *p = {Round(v.x(), 0.01), Round(v.y(), 0.01), Round(WrapAngle(p->yaw + a), 1e-4)};
  };
  for (ServicePointSpec& sp : d->points) {
    pose(&sp.pose);
    sp.line_direction = Round(WrapAngle(sp.line_direction + a), 1e-4);
    for (Vector2d& p : sp.line_path) {
      p = move(p);
      p = {Round(p.x(), 0.01), Round(p.y(), 0.01)};
    }
  }
  for (Pose2& b : d->bystanders) pose(&b);
  pose(&d->start);
  if (d->arrivals_from) {
    const Vector2d v = move(*d->arrivals_from);
    d->arrivals_from = Vector2d(Round(v.x(), 0.01), Round(v.y(), 0.01));
  }
  static const char* const kWalls[] = {"east", "north", "west", "south"};
  const auto wall = [q](const std::string& w) {
    int k = 0;
    for (int i = 0; i < 4; ++i) {
      if (w == kWalls[i]) k = i;
    }
    return std::string(kWalls[(k + q) % 4]);
  };
  d->site["counter_wall"] = wall("east");
  if (!d->site["room"].is_null()) d->site["room"]["wall"] = wall(d->site["room"]["wall"]);
}

// The people, the robot, arrivals, lighting and the time limit of a draft, drawn on its map.
bool DrawPeople(Rng& rng, Task task, Draft* d) {
  Vector2d origin;
  int w = 0, h = 0;
  Grid(*d, &origin, &w, &h);
  const navigation::OccupancyMap map =
      navigation::OccupancyMap::FromImage(Rasterize(*d, origin, w, h), Metadata(origin));
  navigation::GridPlanner planner(map, {});
  Rect hall_box{1e9, 1e9, -1e9, -1e9};
  for (const Rect& r : d->hall) {
    hall_box = {std::min(hall_box.x0, r.x0), std::min(hall_box.y0, r.y0),
                std::max(hall_box.x1, r.x1), std::max(hall_box.y1, r.y1)};
  }
  const auto in_hall = [&](double x_lo, double x_hi) {
    return Vector2d(rng.U(x_lo, x_hi), rng.U(hall_box.y0, hall_box.y1));
  };
  // The robot's line: the first line (the behaviour picks its own; this one sets distances).
  const ServicePointSpec& line = d->points.front();
  const Vector2d line_end = PointAlongLine(line, line.people_in_line * kSpacing);
  const Vector2d line_dir =
      (PointAlongLine(line, line.people_in_line * kSpacing + 0.1) - line_end).normalized();
  const std::vector<Vector2d> in_line = PeopleOf(*d);
  const auto near_line = [&](const Vector2d& p) {
    double best = 1e9;
    for (const ServicePointSpec& sp : d->points) {
      for (double s = 0; s <= (sp.people_in_line + 1) * kSpacing; s += 0.1) {
        best = std::min(best, (PointAlongLine(sp, s) - p).norm());
      }
    }
    return best;
  };

  // The robot.
  std::string kind;
  if (task == Task::kCoffee) {
    kind = "in the room";
  } else {
    const double k = rng.U(0.0, 1.0);
    kind = k < 0.35 ? "near the line"
                    : (k < 0.7 || d->rooms.empty() ? "across the hall" : "in the room");
  }
  bool found = false;
  for (int tries = 0; tries < 400 && !found; ++tries) {
    Vector2d p;
    if (kind == "near the line") {
      const Vector2d side(-line_dir.y(), line_dir.x());
      p = line_end + rng.Sign() * rng.U(1.5, 3.0) * side + rng.U(-1.0, 1.0) * line_dir;
    } else if (kind == "across the hall") {
      p = in_hall(hall_box.x0, 0.5 * (hall_box.x0 + hall_box.x1));
    } else {
      const Rect& r = d->rooms.front();
      p = Vector2d(rng.U(r.x0, r.x1), rng.U(r.y0, r.y1));
    }
    if (!planner.Traversable(p) || planner.Clearance(p) < 0.55) continue;
    if (near_line(p) < 1.0 || NearestPerson(in_line, p) < 1.0) continue;
    d->start = {p.x(), p.y(), rng.U(-M_PI, M_PI)};
    found = true;
  }
  if (!found) return false;
  d->start_kind = kind;
  const Vector2d start(d->start.x, d->start.y);

  // Bystanders.
  const int count = rng.P(0.3) ? 0 : rng.I(1, 5);
  for (int b = 0; b < count; ++b) {
    std::vector<std::string> kinds = {"anywhere", "on the way", "beside the viewing spot"};
    std::vector<int> hall_doors;
    for (size_t k = 0; k < d->door_between.size(); ++k) {
      if (d->door_between[k].rfind("hall", 0) == 0) hall_doors.push_back(static_cast<int>(k));
    }
    if (!hall_doors.empty()) kinds.emplace_back("beside a doorway");
    const std::string what = kinds[rng.I(0, static_cast<int>(kinds.size()) - 1)];
    for (int tries = 0; tries < 40; ++tries) {
      Vector2d p;
      double yaw = rng.U(-M_PI, M_PI);
      if (what == "anywhere") {
        p = in_hall(hall_box.x0, hall_box.x1);
      } else if (what == "on the way") {
        const Vector2d q = start + rng.U(0.3, 0.7) * (line_end - start);
        const Vector2d off = Turn((line_end - start).normalized(), M_PI / 2);
        p = q + rng.U(-0.3, 0.3) * off;
      } else if (what == "beside the viewing spot") {
        const Vector2d side(-line_dir.y(), line_dir.x());
        p = line_end + rng.Sign() * rng.U(1.0, 1.6) * side + rng.U(0.0, 1.0) * line_dir;
        yaw = std::atan2(line_end.y() - p.y(), line_end.x() - p.x()) + Deg(rng.U(-20, 20));
      } else {
        const int k = hall_doors[rng.I(0, static_cast<int>(hall_doors.size()) - 1)];
        const Vector2d across = Turn(d->door_axis[k], M_PI / 2);
        p = d->door_inside[k] + rng.Sign() * rng.U(0.6, 1.0) * across;
      }
      std::vector<Vector2d> everyone = PeopleOf(*d);
      if (map.StateAt(p) != navigation::CellState::kFree || planner.Clearance(p) < 0.3) continue;
      if (NearestPerson(everyone, p) < 0.8 || (p - start).norm() < 1.0) continue;
      if (what != "beside the viewing spot" && near_line(p) < 0.8) continue;
      d->bystanders.push_back({p.x(), p.y(), WrapAngle(yaw)});
      d->bystander_kinds.push_back(what);
      break;
    }
  }

  // Arrivals, from a doorway when there is one.
  double served_per_min = 0;
  for (const ServicePointSpec& sp : d->points) {
    if (!sp.service_time_given) continue;
    const double per = 0.5 * (sp.service_time_min_s + sp.service_time_max_s);
    served_per_min += 60.0 / per * std::max<size_t>(1, sp.feeds.size());
  }
  if (!rng.P(0.4)) {
    d->arrivals_rate = Round(std::min(rng.U(0.3, 4.0), 0.8 * served_per_min), 0.1);
    for (int tries = 0; tries < 40 && !d->arrivals_from; ++tries) {
      Vector2d p = d->door_inside.empty() || tries > 20
                       ? in_hall(hall_box.x0, hall_box.x1)
                       : d->door_inside[rng.I(0, static_cast<int>(d->door_inside.size()) - 1)];
      if (InAny(d->rooms, p) || InAny(d->corridor, p)) continue;
      if (!planner.Traversable(p) || near_line(p) < 2.0 || (p - start).norm() < 1.0) continue;
      if (NearestPerson(PeopleOf(*d), p) < 1.0) continue;
      d->arrivals_from = p;
    }
    if (!d->arrivals_from) d->arrivals_rate = 0;
  }
  d->lighting = rng.P(0.25) ? Lighting::kHarsh : Lighting::kNormal;

  // The time limit from the planned route and the people ahead.
  const navigation::Plan plan = planner.MakePlan(start, line_end);
  if (!plan.Ok()) return false;
  double wait = 0;
  for (const ServicePointSpec& sp : d->points) {
    if (!sp.service_time_given) continue;
    wait = std::max(wait, (sp.people_in_line + 1) * sp.mean_service_s);
  }
  const double legs = task == Task::kCoffee ? 2.0 : 1.0;
  d->time_limit_s =
      std::min(kMaxTimeLimitS, Round(240.0 + legs * 1.3 * plan.length_m / 0.3 + 1.5 * wait, 10.0));

  nlohmann::ordered_json lines = nlohmann::ordered_json::array();
  for (const ServicePointSpec& sp : d->points) {
    if (!sp.service_time_given) continue;
    lines.push_back({{"name", sp.name},
                     {"people", sp.people_in_line},
                     {"bent", !sp.line_path.empty()},
                     {"backwards", sp.backwards},
                     {"service_time_s", {sp.service_time_min_s, sp.service_time_max_s}}});
  }
  d->people = {
      {"lines", lines}, {"bystanders", d->bystander_kinds}, {"arrivals_per_min", d->arrivals_rate}};
  return true;
}

std::string Num(double v, int digits = 2) { return FormatFixed(v, digits); }
std::string Point(const Vector2d& p) { return "[" + Num(p.x()) + ", " + Num(p.y()) + "]"; }
std::string PoseText(const Pose2& p) {
  return "[" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.yaw, 4) + "]";
}

std::string PointsYaml(const std::vector<ServicePointSpec>& points, bool people) {
  std::ostringstream y;
  y << "service_points:\n";
  for (const ServicePointSpec& sp : points) {
    y << "  - name: " << sp.name << "\n";
    y << "    pose: " << PoseText(sp.pose) << "\n";
    y << "    line_direction: " << Num(sp.line_direction, 4) << "\n";
    if (!sp.feeds.empty()) {
      y << "    feeds: [";
      for (size_t k = 0; k < sp.feeds.size(); ++k) y << (k ? ", " : "") << sp.feeds[k];
      y << "]\n";
    }
    if (!people) {
      if (sp.service_time_given) y << "    mean_service_s: " << Num(sp.mean_service_s, 1) << "\n";
      continue;
    }
    if (!sp.line_path.empty()) {
      y << "    line_path: [";
      for (size_t k = 0; k < sp.line_path.size(); ++k)
        y << (k ? ", " : "") << Point(sp.line_path[k]);
      y << "]\n";
    }
    if (!sp.service_time_given) continue;  // a fed server: its customers come from the line
    y << "    people_in_line: " << sp.people_in_line << "\n";
    y << "    service_time_s: [" << Num(sp.service_time_min_s, 0) << ", "
      << Num(sp.service_time_max_s, 0) << "]\n";
    if (!sp.backwards.empty()) {
      y << "    backwards: [";
      for (size_t k = 0; k < sp.backwards.size(); ++k) y << (k ? ", " : "") << sp.backwards[k];
      y << "]\n";
    }
  }
  return y.str();
}

std::string TaskName(Task t) { return t == Task::kCoffee ? "coffee" : "line"; }

std::string Describe(const Draft& d, Task task) {
  std::ostringstream s;
  const auto& site = d.site;
  s << site["shape"].get<std::string>() << " hall " << Num(site["hall_m"][0].get<double>(), 1)
    << " x " << Num(site["hall_m"][1].get<double>(), 1) << " m, counter on the "
    << site["counter_wall"].get<std::string>() << " wall, " << site["servers"].get<int>()
    << (site["servers"].get<int>() == 1 ? " server" : " servers") << " ("
    << site["layout"].get<std::string>() << ")";
  if (!site["room"].is_null()) {
    s << ", a room on the " << site["room"]["wall"].get<std::string>() << " through "
      << site["room"]["via"].get<std::string>();
  }
  s << ", " << site["pillars"].get<int>() << " pillar(s), " << site["tables"].get<int>()
    << " table(s); " << (d.people["lines"].size() == 1 ? "a line of" : "lines of");
  for (size_t k = 0; k < d.people["lines"].size(); ++k) {
    const auto& l = d.people["lines"][k];
    s << (k == 0 ? " " : " and ") << l["people"].get<int>()
      << (l["bent"].get<bool>() ? " (bent)" : "");
  }
  s << ", " << d.bystanders.size() << " bystanders, arrivals " << Num(d.arrivals_rate, 1)
    << "/min; " << TaskName(task) << " task, the robot " << d.start_kind << ", "
    << (d.lighting == Lighting::kHarsh ? "harsh" : "normal") << " light";
  return s.str();
}

// The extra checks of a finished candidate: the loaders' (every pose on a free cell) and
// reachability. Returns why not, or empty.
std::string Refusal(const Scenario& sc) {
  const auto free = [&sc](const Vector2d& p) {
    return sc.map.StateAt(p) == navigation::CellState::kFree;
  };
  for (const ServicePointSpec& sp : sc.service_points) {
    if (!free({sp.pose.x, sp.pose.y})) return "service point " + sp.name + " not on free floor";
    for (const Vector2d& p : sp.line_path) {
      if (!free(p)) return "a line_path point of " + sp.name + " not on free floor";
    }
  }
  for (const Pose2& b : sc.bystanders) {
    if (!free({b.x, b.y})) return "a bystander not on free floor";
  }
  if (sc.arrivals.from && !free(*sc.arrivals.from)) return "arrivals.from not on free floor";
  try {
    sc.Check();
  } catch (const OptionError& e) {
    return e.what();
  }
  return Unreachable(sc);
}

}  // namespace

std::string Unreachable(const Scenario& scenario, const navigation::GridPlannerOptions& options,
                        double initial_spacing_m, double person_radius_m) {
  navigation::GridPlanner planner(scenario.map, options);
  const Vector2d start(scenario.robot_start.x, scenario.robot_start.y);
  const auto at = [](const Vector2d& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; };
  // The servers on the map alone: a line of people stands on the way to its own head.
  for (size_t i = 0; i < scenario.service_points.size(); ++i) {
    const ServicePointSpec& sp = scenario.service_points[i];
    if (!scenario.Servers(static_cast<int>(i)).empty()) continue;  // its servers count
    const navigation::Plan plan = planner.MakePlan(start, {sp.pose.x, sp.pose.y});
    if (!plan.Ok()) {
      return "the robot at " + at(start) + " cannot reach service point '" + sp.name + "' at " +
             at({sp.pose.x, sp.pose.y}) + ": " + plan.message;
    }
  }
  {
    const navigation::Plan plan =
        planner.MakePlan(start, {scenario.order_at.x, scenario.order_at.y});
    if (!plan.Ok()) return "the robot cannot reach robot.order_at: " + plan.message;
  }
  // The ends of the lines past the people standing at time 0 (each a disc of person_radius_m:
  // points on a ring, which the planner marks with its obstacle radius).
  std::vector<Vector2d> marks;
  const double ring = std::max(0.0, person_radius_m - options.obstacle_mark_radius_m);
  const auto person = [&](const Vector2d& c) {
    marks.push_back(c);
    for (int k = 0; k < 12 && ring > 0; ++k) {
      marks.emplace_back(c + ring * Vector2d(std::cos(k * M_PI / 6), std::sin(k * M_PI / 6)));
    }
  };
  for (const int i : scenario.Lines()) {
    const ServicePointSpec& sp = scenario.service_points[i];
    for (int k = 0; k < sp.people_in_line; ++k) person(PointAlongLine(sp, k * initial_spacing_m));
  }
  for (const Pose2& b : scenario.bystanders) person({b.x, b.y});
  planner.AddObstacles(marks);
  for (const int i : scenario.Lines()) {
    const ServicePointSpec& sp = scenario.service_points[i];
    const Vector2d end = PointAlongLine(sp, sp.people_in_line * initial_spacing_m);
    const navigation::Plan plan = planner.MakePlan(start, end);
    if (!plan.Ok()) {
      return "the robot at " + at(start) + " cannot reach the end of line '" + sp.name + "' at " +
             at(end) + " past the people standing there: " + plan.message;
    }
  }
  return "";
}

GeneratedScenario Generate(std::uint64_t seed, Task task) {
  std::string last_refusal = "no candidate drawn";
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    Rng rng(SplitMix(SplitMix(seed) ^ (static_cast<std::uint64_t>(attempt) + 1) ^
                     (task == Task::kCoffee ? 0xC0FFEEULL : 0ULL)));
    std::optional<Draft> draft = DrawCanonical(rng, task);
    if (!draft) continue;
    if (!DrawPeople(rng, task, &*draft)) {
      last_refusal = "no place for the robot";
      continue;
    }
    Normalize(&*draft, rng.I(0, 3));
    Vector2d origin;
    int w = 0, h = 0;
    Grid(*draft, &origin, &w, &h);

    GeneratedScenario g;
    g.seed = seed;
    g.task = task;
    g.attempts = attempt + 1;
    g.map_image = Rasterize(*draft, origin, w, h);
    g.map_metadata = Metadata(origin);

    Scenario sc;
    sc.map_path = "map.yaml";
    sc.map = navigation::OccupancyMap::FromImage(g.map_image, g.map_metadata);
    sc.service_points = draft->points;
    sc.bystanders = draft->bystanders;
    sc.arrivals.rate_per_min = draft->arrivals_rate;
    if (draft->arrivals_rate > 0) sc.arrivals.from = draft->arrivals_from;
    sc.lighting = draft->lighting;
    sc.robot_start = draft->start;
    sc.order_at = draft->start;
    sc.task = task;
    sc.time_limit_s = draft->time_limit_s;
    sc.seed = seed;
    sc.source = "generated scenario (seed " + std::to_string(seed) + ")";
    const std::string refusal = Refusal(sc);
    if (!refusal.empty()) {
      last_refusal = refusal;
      continue;
    }

    g.description = Describe(*draft, task);
    g.summary = {{"seed", seed},
                 {"task", TaskName(task)},
                 {"attempts", g.attempts},
                 {"description", g.description},
                 {"site", draft->site},
                 {"people", draft->people},
                 {"robot",
                  {{"start", {sc.robot_start.x, sc.robot_start.y, sc.robot_start.yaw}},
                   {"where", draft->start_kind}}},
                 {"lighting", draft->lighting == Lighting::kHarsh ? "harsh" : "normal"},
                 {"time_limit_s", sc.time_limit_s},
                 {"map_cells", {w, h}}};

    std::ostringstream m;
    m << "# Generated by `sil scenario generate --seed " << seed << " --task " << TaskName(task)
      << "` (include/stand_in_line/sim/generator.h).\n"
      << "image: map.pgm\nresolution: " << Num(kCell) << "\norigin: [" << Num(origin.x()) << ", "
      << Num(origin.y()) << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    g.map_yaml = m.str();

    const std::string header =
        "# Generated by `sil scenario generate --seed " + std::to_string(seed) + " --task " +
        TaskName(task) + "` (include/stand_in_line/sim/generator.h):\n# " + g.description + "\n";
    g.site_yaml = header + "map: map.yaml\n" + PointsYaml(draft->points, false);

    std::ostringstream y;
    y << header << "map: map.yaml\n" << PointsYaml(draft->points, true);
    if (!sc.bystanders.empty()) {
      y << "bystanders:";
      for (size_t k = 0; k < sc.bystanders.size(); ++k) {
        y << "\n  - " << PoseText(sc.bystanders[k]) << "  # " << draft->bystander_kinds[k];
      }
      y << "\n";
    }
    if (sc.arrivals.rate_per_min > 0) {
      y << "arrivals: {rate_per_min: " << Num(sc.arrivals.rate_per_min, 1)
        << ", from: " << Point(*sc.arrivals.from) << "}\n";
    }
    y << "lighting: " << (sc.lighting == Lighting::kHarsh ? "harsh" : "normal") << "\n";
    y << "robot: {start: " << PoseText(sc.robot_start) << "}  # " << draft->start_kind << "\n";
    y << "task: " << TaskName(task) << "\n";
    y << "time_limit_s: " << Num(sc.time_limit_s, 0) << "\n";
    y << "seed: " << seed << "\n";
    g.scenario_yaml = y.str();
    return g;
  }
  throw std::runtime_error("the generator found no valid " + TaskName(task) +
                           " scenario for seed " + std::to_string(seed) + " in " +
                           std::to_string(kMaxAttempts) + " attempts (last: " + last_refusal + ")");
}

std::string WriteGenerated(const GeneratedScenario& g, const std::string& dir) {
  fs::create_directories(dir);
  const auto write = [&dir](const std::string& name, const std::string& text) {
    const std::string path = (fs::path(dir) / name).string();
    std::ofstream f(path);
    f << text;
    if (!f) throw std::runtime_error(path + ": cannot write");
  };
  const std::string pgm = (fs::path(dir) / "map.pgm").string();
  if (!cv::imwrite(pgm, g.map_image)) throw std::runtime_error(pgm + ": cannot write");
  write("map.yaml", g.map_yaml);
  write("site.yaml", g.site_yaml);
  write("scenario.yaml", g.scenario_yaml);
  const std::string path = (fs::path(dir) / "scenario.yaml").string();
  const Scenario loaded = Scenario::Load(path);
  (void)robot::Site::Load((fs::path(dir) / "site.yaml").string());
  if (const std::string why = Unreachable(loaded); !why.empty()) {
    throw std::runtime_error(path + ": " + why);
  }
  return path;
}

}  // namespace stand_in_line::sim
