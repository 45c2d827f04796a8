#include "stand_in_line/perception/clustering.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace stand_in_line::perception {
namespace {
constexpr const char* kSection = "clustering";

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}
}  // namespace

ClusteringOptions ClusteringOptions::Load(OptionReader& reader) {
  ClusteringOptions o;
  reader.Get("tolerance_m", &o.tolerance_m);
  reader.Get("min_points", &o.min_points);
  reader.Finish();
  o.Validate();
  return o;
}

void ClusteringOptions::Validate() const {
  RequireInRange(tolerance_m, 0.001, 1.0, kSection, "tolerance_m");
  RequireOption(min_points >= 1, kSection, "min_points", "must be >= 1", min_points);
}

Clusterer::Clusterer(ClusteringOptions options) : options_(std::move(options)) {
  options_.Validate();
}

std::vector<Cluster> Clusterer::Extract(const DistanceMap& map) const {
  const int rows = map.rows;
  const int cols = map.cols;
  const double tol2 = options_.tolerance_m * options_.tolerance_m;
  // Forward half of the window: offsets (dr, dc) after (0, 0) in scan order whose in-plane
  // distance alone is within the tolerance; the depth difference may use what is left.
  const int reach = static_cast<int>(std::floor(options_.tolerance_m / map.cell + 1e-9));
  struct Offset {
    int dr, dc;
    ptrdiff_t linear;  // dr * cols + dc
    float depth2;      // [m^2] largest squared depth difference still connected
  };
  std::vector<Offset> offsets;
  for (int dr = 0; dr <= reach; ++dr) {
    for (int dc = -reach; dc <= reach; ++dc) {
      if (dr == 0 && dc <= 0) continue;
      // "Within 5 cm" includes 5 cm: a relative epsilon keeps exact lattice distances in.
      const double plane2 = (dr * dr + dc * dc) * map.cell * map.cell;
      if (plane2 <= tol2 * (1.0 + 1e-9)) {
        offsets.push_back({dr, dc, static_cast<ptrdiff_t>(dr) * cols + dc,
                           static_cast<float>(std::max(0.0, tol2 - plane2))});
      }
    }
  }
  // Compact occupied cells into ids so union-find touches only them.
  std::vector<int> id(map.depth.size(), -1);
  std::vector<int> cell_of;
  cell_of.reserve(map.depth.size() / 8);
  for (size_t i = 0; i < map.depth.size(); ++i) {
    if (map.depth[i] > 0.0F) {
      id[i] = static_cast<int>(cell_of.size());
      cell_of.push_back(static_cast<int>(i));
    }
  }
  std::vector<int> parent(cell_of.size());
  std::iota(parent.begin(), parent.end(), 0);
  const float* depth = map.depth.data();
  for (size_t k = 0; k < cell_of.size(); ++k) {
    const int i = cell_of[k];
    const int r = i / cols;
    const int c = i % cols;
    const float d = depth[i];
    const bool inside = r + reach < rows && c >= reach && c + reach < cols;
    int a = Find(parent, static_cast<int>(k));
    for (const auto& o : offsets) {
      if (!inside) {
        const int rr = r + o.dr;
        const int cc = c + o.dc;
        if (rr >= rows || cc < 0 || cc >= cols) continue;
      }
      const ptrdiff_t j = i + o.linear;
      const int kj = id[j];
      if (kj < 0) continue;
      const float dd = depth[j] - d;
      if (dd * dd > o.depth2) continue;
      const int b = Find(parent, kj);
      if (a == b) continue;
      // Union towards the smaller index, so a root is its set's first cell in scan order.
      if (a < b) {
        parent[b] = a;
      } else {
        parent[a] = b;
        a = b;
      }
    }
  }
  // Sizes first, so only the kept clusters allocate.
  std::vector<int> size(cell_of.size(), 0);
  for (size_t k = 0; k < cell_of.size(); ++k) {
    parent[k] = Find(parent, static_cast<int>(k));
    ++size[parent[k]];
  }
  std::vector<int> root_to_cluster(cell_of.size(), -1);
  std::vector<Cluster> kept;
  for (size_t k = 0; k < cell_of.size(); ++k) {
    if (parent[k] == static_cast<int>(k) && size[k] >= options_.min_points) {
      root_to_cluster[k] = static_cast<int>(kept.size());
      kept.emplace_back();
      kept.back().cells.reserve(size[k]);
      kept.back().min_row = rows;
      kept.back().min_col = cols;
      kept.back().max_row = -1;
      kept.back().max_col = -1;
    }
  }
  for (size_t k = 0; k < cell_of.size(); ++k) {
    const int ci = root_to_cluster[parent[k]];
    if (ci < 0) continue;
    Cluster& cl = kept[ci];
    const int i = cell_of[k];
    cl.cells.push_back(i);
    const int r = i / cols;
    const int c = i % cols;
    cl.min_row = std::min(cl.min_row, r);
    cl.max_row = std::max(cl.max_row, r);
    cl.min_col = std::min(cl.min_col, c);
    cl.max_col = std::max(cl.max_col, c);
  }
  std::stable_sort(kept.begin(), kept.end(), [](const Cluster& a, const Cluster& b) {
    return a.cells.size() > b.cells.size();
  });
  return kept;
}

}  // namespace stand_in_line::perception
