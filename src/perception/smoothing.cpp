#include "stand_in_line/perception/smoothing.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace stand_in_line::perception {
namespace {
constexpr const char* kSection = "smoothing";
}

SmoothingOptions SmoothingOptions::Load(OptionReader& reader) {
  SmoothingOptions o;
  reader.Get("max_range_m", &o.max_range_m);
  reader.Get("max_gap_m", &o.max_gap_m);
  reader.Finish();
  o.Validate();
  return o;
}

void SmoothingOptions::Validate() const {
  RequireInRange(max_range_m, 0.1, 50.0, kSection, "max_range_m");
  RequireInRange(max_gap_m, 0.0, 2.0, kSection, "max_gap_m");
}

Smoother::Smoother(SmoothingOptions options) : options_(std::move(options)) { options_.Validate(); }

DistanceMap Smoother::Smooth(const DistanceMap& in) const {
  DistanceMap out = in;
  SmoothInPlace(&out);
  return out;
}

void Smoother::SmoothInPlace(DistanceMap* map) const {
  const auto range = static_cast<float>(options_.max_range_m);
  const auto gap = static_cast<float>(options_.max_gap_m);
  const int cols = map->cols;
  const auto usable = [range](float d) { return d > 0.0F && d <= range; };
  // Most columns of the grid are empty (people are narrow): only visit columns with data in
  // them or next to them.
  std::vector<uint8_t> column_used(cols, 0);
  for (int r = 0; r < map->rows; ++r) {
    const float* row = &map->depth[static_cast<size_t>(r) * cols];
    for (int c = 0; c < cols; ++c) column_used[c] |= static_cast<uint8_t>(row[c] > 0.0F);
  }
  std::vector<int> visit;
  for (int c = 1; c + 1 < cols; ++c) {
    if (column_used[c - 1] | column_used[c] | column_used[c + 1]) visit.push_back(c);
  }
  if (map->rows < 3 || visit.empty()) return;
  // Row r is rewritten in place; the unsmoothed rows r - 1 and r are kept in two row buffers and
  // row r + 1 is still unsmoothed in the map, so every result reads only input values.
  std::vector<float> above(map->depth.begin(), map->depth.begin() + cols);
  std::vector<float> centre(map->depth.begin() + cols, map->depth.begin() + 2L * cols);
  for (int r = 1; r + 1 < map->rows; ++r) {
    const float* up = above.data();
    const float* mid = centre.data();
    const float* down = &map->depth[static_cast<size_t>(r + 1) * cols];
    float* out = &map->depth[static_cast<size_t>(r) * cols];
    const float* rows[3] = {up, mid, down};
    for (const int c : visit) {
      const float d = mid[c];
      if (d > 0.0F) {
        if (d > range) continue;
        float sum = d;
        int n = 1;
        for (int dr = 0; dr < 3; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            if (dr == 1 && dc == 0) continue;
            const float e = rows[dr][c + dc];
            if (usable(e) && std::abs(e - d) <= gap) {
              sum += e;
              ++n;
            }
          }
        }
        out[c] = sum / static_cast<float>(n);
      } else {
        // Opposite pairs: left-right, up-down and both diagonals.
        const float pairs[4][2] = {{mid[c - 1], mid[c + 1]},
                                   {up[c], down[c]},
                                   {up[c - 1], down[c + 1]},
                                   {up[c + 1], down[c - 1]}};
        float sum = 0.0F;
        int n = 0;
        for (const auto& p : pairs) {
          if (usable(p[0]) && usable(p[1]) && std::abs(p[0] - p[1]) <= gap) {
            sum += p[0] + p[1];
            n += 2;
          }
        }
        if (n > 0) out[c] = sum / static_cast<float>(n);
      }
    }
    above.swap(centre);
    std::copy(down, down + cols, centre.begin());
  }
}

}  // namespace stand_in_line::perception
