#include "stand_in_line/perception/smoothing.h"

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
  const auto range = static_cast<float>(options_.max_range_m);
  const auto gap = static_cast<float>(options_.max_gap_m);
  const int cols = in.cols;
  const auto usable = [range](float d) { return d > 0.0F && d <= range; };
  // Opposite pairs as (dr, dc) of one side; the other side is (-dr, -dc).
  constexpr int kPairs[4][2] = {{0, 1}, {1, 0}, {1, 1}, {1, -1}};
  // Most columns of the grid are empty (people are narrow): only visit columns with data in
  // them or next to them.
  std::vector<uint8_t> column_used(cols, 0);
  for (int r = 0; r < in.rows; ++r) {
    const float* row = &in.depth[static_cast<size_t>(r) * cols];
    for (int c = 0; c < cols; ++c) column_used[c] |= static_cast<uint8_t>(row[c] > 0.0F);
  }
  std::vector<int> visit;
  for (int c = 1; c + 1 < cols; ++c) {
    if (column_used[c - 1] | column_used[c] | column_used[c + 1]) visit.push_back(c);
  }
  for (int r = 1; r + 1 < in.rows; ++r) {
    const float* row = &in.depth[static_cast<size_t>(r) * cols];
    float* out_row = &out.depth[static_cast<size_t>(r) * cols];
    for (const int c : visit) {
      const float d = row[c];
      if (d > 0.0F) {
        if (d > range) continue;
        float sum = d;
        int n = 1;
        for (int dr = -1; dr <= 1; ++dr) {
          const float* nrow = row + static_cast<ptrdiff_t>(dr) * cols;
          for (int dc = -1; dc <= 1; ++dc) {
            if (dr == 0 && dc == 0) continue;
            const float e = nrow[c + dc];
            if (usable(e) && std::abs(e - d) <= gap) {
              sum += e;
              ++n;
            }
          }
        }
        out_row[c] = sum / static_cast<float>(n);
      } else {
        float sum = 0.0F;
        int n = 0;
        for (const auto& p : kPairs) {
          const ptrdiff_t off = static_cast<ptrdiff_t>(p[0]) * cols + p[1];
          const float a = row[c + off];
          const float b = row[c - off];
          if (usable(a) && usable(b) && std::abs(a - b) <= gap) {
            sum += a + b;
            n += 2;
          }
        }
        if (n > 0) out_row[c] = sum / static_cast<float>(n);
      }
    }
  }
  return out;
}

}  // namespace stand_in_line::perception
