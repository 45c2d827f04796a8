#include "stand_in_line/sim/map_boxes.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace stand_in_line::sim {

using navigation::CellState;
using navigation::OccupancyMap;

namespace {

struct Rect {
  int i0, i1;  // columns, inclusive
  int j0, j1;  // rows, inclusive
};

BoxSpec ToBox(const OccupancyMap& map, const Rect& r, double height) {
  const double res = map.Resolution();
  const Eigen::Vector2d a = map.CellCenter(r.i0, r.j0);
  const Eigen::Vector2d b = map.CellCenter(r.i1, r.j1);
  BoxSpec box;
  const Eigen::Vector2d c = 0.5 * (a + b);
  box.center = {c.x(), c.y(), 0.5 * height};
  box.size = {(r.i1 - r.i0 + 1) * res, (r.j1 - r.j0 + 1) * res, height};
  box.yaw = map.Origin().z();
  return box;
}

}  // namespace

std::vector<BoxSpec> MapBoxes(const OccupancyMap& map, const MapBoxOptions& options) {
  if (!(options.height_m > 0.0)) throw std::invalid_argument("MapBoxes: height_m must be > 0");
  std::vector<Rect> done;
  std::map<std::pair<int, int>, Rect> open;  // runs (i0, i1) still growing upwards
  for (int j = 0; j < map.Height(); ++j) {
    std::map<std::pair<int, int>, Rect> next;
    for (int i = 0; i < map.Width();) {
      if (map.State(i, j) != CellState::kOccupied) {
        ++i;
        continue;
      }
      int k = i;
      while (k + 1 < map.Width() && map.State(k + 1, j) == CellState::kOccupied) ++k;
      const std::pair<int, int> key(i, k);
      auto it = open.find(key);
      if (options.merge_rows && it != open.end()) {
        Rect r = it->second;
        r.j1 = j;
        next.emplace(key, r);
        open.erase(it);
      } else {
        next.emplace(key, Rect{i, k, j, j});
      }
      i = k + 1;
    }
    for (const auto& [key, r] : open) done.push_back(r);
    open = std::move(next);
  }
  for (const auto& [key, r] : open) done.push_back(r);

  std::vector<BoxSpec> boxes;
  boxes.reserve(done.size());
  for (const Rect& r : done) boxes.push_back(ToBox(map, r, options.height_m));
  return boxes;
}

int AddMapBoxes(const OccupancyMap& map, World* world, const MapBoxOptions& options) {
  const std::vector<BoxSpec> boxes = MapBoxes(map, options);
  for (const BoxSpec& b : boxes) world->AddBox(b);
  return static_cast<int>(boxes.size());
}

}  // namespace stand_in_line::sim
