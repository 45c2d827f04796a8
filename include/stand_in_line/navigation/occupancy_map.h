#pragma once

// An occupancy grid in the ROS map_server format: a YAML file naming a grey-level image (PGM,
// PNG, ...) with its resolution, origin and thresholds. The YAML is read through OptionReader
// (the one loader): unknown keys and bad values are OptionErrors naming the file and the key.
//
// YAML keys (map_server's):
//   image: foyer.pgm          # required; relative to the YAML file's folder unless absolute
//   resolution: 0.05          # required; [m/cell], > 0
//   origin: [x, y, yaw]       # required; pose of cell (0, 0)'s lower-left corner [m, m, rad]
//   occupied_thresh: 0.65     # required; in [0, 1]
//   free_thresh: 0.196        # required; in [0, 1], < occupied_thresh
//   negate: 0                 # optional (0/1 or false/true); default 0
//   mode: trinary             # optional: trinary (default), scale or raw
//
// Cell semantics are map_server's: a pixel value v in [0, 255] has occupancy probability
// p = (255 - v) / 255 (p = v / 255 with negate); the cell is occupied if p > occupied_thresh,
// free if p < free_thresh, unknown otherwise. trinary and scale classify cells the same way;
// Probability() keeps p for every cell. In raw mode (map_server's: the pixel value is the
// occupancy value, after negate's v -> 255 - v), a value in [0, 100] is p = value / 100 [%],
// classified by the same thresholds, and any other value (map_server's 255 = -1) is unknown.
//
// Cells are indexed (i, j) with i along the map's x axis and j along its y axis: cell (0, 0) is
// the image's bottom-left pixel (row 0 of the image is the top of the map = the largest y), as in
// map_server's OccupancyGrid. World coordinates are in the map frame's parent (the scene frame),
// related by the origin pose.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace stand_in_line::navigation {

enum class CellState : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

struct MapMetadata {
  std::string image;                                 // as written in the YAML
  double resolution = 0.05;                          // [m/cell]
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // [x m, y m, yaw rad]
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
  std::string mode = "trinary";
};

class OccupancyMap {
 public:
  OccupancyMap() = default;
  // A width x height grid with every cell `fill` (probability 0, 1 or 0.5 to match).
  // Throws std::invalid_argument for a non-positive size or resolution.
  OccupancyMap(int width, int height, double resolution, const Eigen::Vector3d& origin,
               CellState fill = CellState::kFree);

  // Reads a map_server YAML and its image; throws OptionError naming the file and the key
  // (missing or unreadable image, thresholds out of [0, 1] or free >= occupied, resolution <= 0,
  // an unknown key, ...).
  static OccupancyMap Load(const std::string& yaml_path);
  // Classifies a grey-level image (CV_8UC1, row 0 = top) with the given metadata (image unused).
  static OccupancyMap FromImage(const cv::Mat& gray, const MapMetadata& metadata);

  int Width() const { return width_; }
  int Height() const { return height_; }
  double Resolution() const { return metadata_.resolution; }
  const Eigen::Vector3d& Origin() const { return metadata_.origin; }
  const MapMetadata& Metadata() const { return metadata_; }

  bool InBounds(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  // State of cell (i, j); cells outside the grid are unknown.
  CellState State(int i, int j) const;
  // Occupancy probability in [0, 1]; 0.5 outside the grid.
  double Probability(int i, int j) const;
  void Set(int i, int j, CellState state);  // throws std::out_of_range outside the grid

  // World (scene frame) point -> the cell containing it (may be outside the grid).
  Eigen::Vector2i WorldToCell(const Eigen::Vector2d& world) const;
  // Centre of cell (i, j) in the world; defined for any (i, j).
  Eigen::Vector2d CellCenter(int i, int j) const;
  // State of the cell containing a world point (unknown outside).
  CellState StateAt(const Eigen::Vector2d& world) const;

  // The image row of grid row j (row 0 of the image is j = Height() - 1).
  int ImageRow(int j) const { return height_ - 1 - j; }

 private:
  int Index(int i, int j) const { return j * width_ + i; }

  int width_ = 0;
  int height_ = 0;
  MapMetadata metadata_;
  std::vector<CellState> states_;     // j * width + i
  std::vector<float> probabilities_;  // j * width + i
};

const char* ToString(CellState state);

}  // namespace stand_in_line::navigation
