#include "stand_in_line/navigation/occupancy_map.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "stand_in_line/common/image_file.h"
#include "stand_in_line/common/options.h"

namespace stand_in_line::navigation {
namespace {

[[noreturn]] void Fail(const OptionReader& reader, const std::string& key,
                       const std::string& what) {
  throw OptionError(reader.KeyPath(key) + ": " + what);
}

double RequiredNumber(OptionReader* reader, const std::string& key) {
  if (!reader->Has(key)) Fail(*reader, key, "required");
  double v = 0.0;
  reader->Get(key, &v);
  if (!std::isfinite(v)) Fail(*reader, key, "not finite");
  return v;
}

std::string Got(double v) {
  std::ostringstream s;
  s << ", got " << v;
  return s.str();
}

}  // namespace

const char* ToString(CellState state) {
  switch (state) {
    case CellState::kFree:
      return "free";
    case CellState::kOccupied:
      return "occupied";
    case CellState::kUnknown:
      return "unknown";
  }
  return "?";
}

OccupancyMap::OccupancyMap(int width, int height, double resolution, const Eigen::Vector3d& origin,
                           CellState fill)
    : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("OccupancyMap: size must be > 0");
  if (!(resolution > 0.0)) throw std::invalid_argument("OccupancyMap: resolution must be > 0");
  metadata_.resolution = resolution;
  metadata_.origin = origin;
  const float p = fill == CellState::kFree ? 0.0f : fill == CellState::kOccupied ? 1.0f : 0.5f;
  states_.assign(static_cast<size_t>(width) * height, fill);
  probabilities_.assign(states_.size(), p);
}

OccupancyMap OccupancyMap::Load(const std::string& yaml_path) {
  OptionReader reader = OptionReader::FromFile(yaml_path);
  MapMetadata m;
  if (!reader.Has("image")) Fail(reader, "image", "required");
  reader.Get("image", &m.image);
  if (m.image.empty()) Fail(reader, "image", "empty");
  m.resolution = RequiredNumber(&reader, "resolution");
  if (!(m.resolution > 0.0)) Fail(reader, "resolution", "must be > 0" + Got(m.resolution));
  if (!reader.Has("origin")) Fail(reader, "origin", "required");
  std::vector<double> origin;
  reader.Get("origin", &origin);
  if (origin.size() != 3) Fail(reader, "origin", "expected [x, y, yaw]");
  for (double v : origin) {
    if (!std::isfinite(v)) Fail(reader, "origin", "not finite");
  }
  m.origin = {origin[0], origin[1], origin[2]};
  m.occupied_thresh = RequiredNumber(&reader, "occupied_thresh");
  m.free_thresh = RequiredNumber(&reader, "free_thresh");
  if (m.occupied_thresh < 0.0 || m.occupied_thresh > 1.0) {
    Fail(reader, "occupied_thresh", "must be in [0, 1]" + Got(m.occupied_thresh));
  }
  if (m.free_thresh < 0.0 || m.free_thresh > 1.0) {
    Fail(reader, "free_thresh", "must be in [0, 1]" + Got(m.free_thresh));
  }
  if (m.free_thresh >= m.occupied_thresh) {
    Fail(reader, "free_thresh",
         "must be < occupied_thresh (" + std::to_string(m.occupied_thresh) + ")" +
             Got(m.free_thresh));
  }
  if (reader.Has("negate")) {
    YAML::Node n;
    reader.Get("negate", &n);
    bool negate = false;
    int as_int = 0;
    if (YAML::convert<int>::decode(n, as_int) && (as_int == 0 || as_int == 1)) {
      negate = as_int == 1;
    } else if (!YAML::convert<bool>::decode(n, negate)) {
      Fail(reader, "negate", "must be 0, 1, false or true");
    }
    m.negate = negate;
  }
  reader.Get("mode", &m.mode);
  if (m.mode != "trinary" && m.mode != "scale" && m.mode != "raw") {
    Fail(reader, "mode", "must be trinary, scale or raw, got '" + m.mode + "'");
  }
  reader.Finish();

  namespace fs = std::filesystem;
  fs::path image_path(m.image);
  if (image_path.is_relative()) image_path = fs::path(yaml_path).parent_path() / image_path;
  std::error_code ec;
  if (!fs::is_regular_file(image_path, ec)) {
    Fail(reader, "image", "no such file '" + image_path.string() + "'");
  }
  cv::Mat gray;
  try {
    gray = ReadImageFile(image_path.string(), cv::IMREAD_GRAYSCALE, "map image");
  } catch (const std::runtime_error& e) {
    Fail(reader, "image", e.what());
  }
  return FromImage(gray, m);
}

OccupancyMap OccupancyMap::FromImage(const cv::Mat& gray, const MapMetadata& metadata) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw std::invalid_argument("OccupancyMap::FromImage: expected a non-empty CV_8UC1 image");
  }
  OccupancyMap map(gray.cols, gray.rows, metadata.resolution, metadata.origin, CellState::kUnknown);
  map.metadata_ = metadata;
  const bool raw = metadata.mode == "raw";
  for (int r = 0; r < gray.rows; ++r) {
    const int j = map.height_ - 1 - r;
    const auto* row = gray.ptr<std::uint8_t>(r);
    for (int i = 0; i < gray.cols; ++i) {
      const double v = row[i];
      double p = metadata.negate ? v / 255.0 : (255.0 - v) / 255.0;
      CellState s = CellState::kUnknown;
      if (raw) {
        // The (negated) pixel value is the occupancy value: 0..100 [%], anything else unknown.
        const double value = metadata.negate ? 255.0 - v : v;
        p = value <= 100.0 ? value / 100.0 : 0.5;
        if (value > 100.0) {
          map.states_[map.Index(i, j)] = CellState::kUnknown;
          map.probabilities_[map.Index(i, j)] = 0.5f;
          continue;
        }
      }
      if (p > metadata.occupied_thresh) {
        s = CellState::kOccupied;
      } else if (p < metadata.free_thresh) {
        s = CellState::kFree;
      }
      map.states_[map.Index(i, j)] = s;
      map.probabilities_[map.Index(i, j)] = static_cast<float>(p);
    }
  }
  return map;
}

CellState OccupancyMap::State(int i, int j) const {
  return InBounds(i, j) ? states_[Index(i, j)] : CellState::kUnknown;
}

double OccupancyMap::Probability(int i, int j) const {
  return InBounds(i, j) ? probabilities_[Index(i, j)] : 0.5;
}

void OccupancyMap::Set(int i, int j, CellState state) {
  if (!InBounds(i, j)) throw std::out_of_range("OccupancyMap::Set: cell outside the grid");
  states_[Index(i, j)] = state;
  probabilities_[Index(i, j)] = state == CellState::kFree       ? 0.0f
                                : state == CellState::kOccupied ? 1.0f
                                                                : 0.5f;
}

Eigen::Vector2i OccupancyMap::WorldToCell(const Eigen::Vector2d& world) const {
  const Eigen::Vector3d& o = metadata_.origin;
  const double c = std::cos(o.z()), s = std::sin(o.z());
  const Eigen::Vector2d d = world - o.head<2>();
  const double mx = c * d.x() + s * d.y();
  const double my = -s * d.x() + c * d.y();
  return {static_cast<int>(std::floor(mx / metadata_.resolution)),
          static_cast<int>(std::floor(my / metadata_.resolution))};
}

Eigen::Vector2d OccupancyMap::CellCenter(int i, int j) const {
  const Eigen::Vector3d& o = metadata_.origin;
  const double c = std::cos(o.z()), s = std::sin(o.z());
  const double mx = (i + 0.5) * metadata_.resolution;
  const double my = (j + 0.5) * metadata_.resolution;
  return {o.x() + c * mx - s * my, o.y() + s * mx + c * my};
}

CellState OccupancyMap::StateAt(const Eigen::Vector2d& world) const {
  const Eigen::Vector2i c = WorldToCell(world);
  return State(c.x(), c.y());
}

}  // namespace stand_in_line::navigation
