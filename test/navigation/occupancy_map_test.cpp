#include "stand_in_line/navigation/occupancy_map.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <queue>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stand_in_line/common/options.h"

namespace stand_in_line::navigation {
namespace {

namespace fs = std::filesystem;

class OccupancyMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sil_map_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  void WriteImage(const std::string& name, const cv::Mat& img) {
    ASSERT_TRUE(cv::imwrite((dir_ / name).string(), img));
  }
  // A map YAML naming `image` with the given extra lines.
  std::string Yaml(const std::string& image, const std::string& extra = "") {
    return "image: " + image +
           "\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\noccupied_thresh: 0.65\n"
           "free_thresh: 0.196\n" +
           extra;
  }
  // The message of the OptionError thrown by loading `yaml`, or "" if none.
  std::string LoadError(const std::string& yaml) {
    const std::string path = Write("map.yaml", yaml);
    try {
      OccupancyMap::Load(path);
    } catch (const OptionError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

// A 4 x 3 image: row 0 (top) = 0, 100, 205, 254; rows 1, 2 all free.
cv::Mat SmallImage() {
  cv::Mat img(3, 4, CV_8UC1, cv::Scalar(254));
  img.at<uint8_t>(0, 0) = 0;
  img.at<uint8_t>(0, 1) = 100;
  img.at<uint8_t>(0, 2) = 205;
  img.at<uint8_t>(0, 3) = 254;
  return img;
}

TEST_F(OccupancyMapTest, PixelValuesBecomeMapServerStates) {
  WriteImage("small.pgm", SmallImage());
  const OccupancyMap map = OccupancyMap::Load(Write("map.yaml", Yaml("small.pgm")));
  ASSERT_EQ(map.Width(), 4);
  ASSERT_EQ(map.Height(), 3);
  // Image row 0 is the top of the map: j = 2.
  EXPECT_EQ(map.State(0, 2), CellState::kOccupied);  // p = 1
  EXPECT_EQ(map.State(1, 2), CellState::kUnknown);   // p = 0.608, between the thresholds
  EXPECT_EQ(map.State(2, 2), CellState::kUnknown);   // p = 0.196, not < free_thresh
  EXPECT_EQ(map.State(3, 2), CellState::kFree);      // p = 0.004
  EXPECT_NEAR(map.Probability(1, 2), 155.0 / 255.0, 1e-6);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(map.State(i, 0), CellState::kFree);
    EXPECT_EQ(map.State(i, 1), CellState::kFree);
  }
  EXPECT_EQ(map.State(-1, 0), CellState::kUnknown);
  EXPECT_EQ(map.State(4, 0), CellState::kUnknown);
  EXPECT_EQ(map.ImageRow(2), 0);
  EXPECT_EQ(map.Metadata().mode, "trinary");
}

TEST_F(OccupancyMapTest, ThresholdsAreStrict) {
  // v = 89 gives p = 0.651 > 0.65 (occupied); v = 90 gives p = 0.647 (unknown).
  cv::Mat img(1, 2, CV_8UC1);
  img.at<uint8_t>(0, 0) = 89;
  img.at<uint8_t>(0, 1) = 90;
  WriteImage("t.pgm", img);
  const OccupancyMap map = OccupancyMap::Load(Write("map.yaml", Yaml("t.pgm")));
  EXPECT_EQ(map.State(0, 0), CellState::kOccupied);
  EXPECT_EQ(map.State(1, 0), CellState::kUnknown);
}

TEST_F(OccupancyMapTest, NegateInvertsValues) {
  WriteImage("small.pgm", SmallImage());
  const OccupancyMap map =
      OccupancyMap::Load(Write("map.yaml", Yaml("small.pgm", "negate: 1\nmode: scale\n")));
  EXPECT_EQ(map.State(0, 2), CellState::kFree);      // p = 0
  EXPECT_EQ(map.State(3, 2), CellState::kOccupied);  // p = 0.996
  EXPECT_EQ(map.State(0, 0), CellState::kOccupied);
  EXPECT_TRUE(map.Metadata().negate);
  EXPECT_EQ(map.Metadata().mode, "scale");
}

// mode: raw (map_server): pixel values are occupancy values, 0..100 [%], 255 (-1) unknown.
TEST_F(OccupancyMapTest, RawModeTakesPixelValuesAsOccupancy) {
  cv::Mat img(1, 6, CV_8UC1);
  const uint8_t values[] = {0, 19, 50, 66, 100, 255};
  for (int i = 0; i < 6; ++i) img.at<uint8_t>(0, i) = values[i];
  WriteImage("raw.png", img);
  const OccupancyMap map = OccupancyMap::Load(Write("map.yaml", Yaml("raw.png", "mode: raw\n")));
  EXPECT_EQ(map.Metadata().mode, "raw");
  EXPECT_EQ(map.State(0, 0), CellState::kFree);      // 0 %
  EXPECT_EQ(map.State(1, 0), CellState::kFree);      // 19 % < 19.6 %
  EXPECT_EQ(map.State(2, 0), CellState::kUnknown);   // 50 %, between the thresholds
  EXPECT_EQ(map.State(3, 0), CellState::kOccupied);  // 66 % > 65 %
  EXPECT_EQ(map.State(4, 0), CellState::kOccupied);  // 100 %
  EXPECT_EQ(map.State(5, 0), CellState::kUnknown);   // 255: map_server's -1
  EXPECT_NEAR(map.Probability(2, 0), 0.5, 1e-6);
  EXPECT_NEAR(map.Probability(3, 0), 0.66, 1e-6);
  // The same image read as trinary: 0 is black, occupied; 255 is white, free.
  const OccupancyMap trinary = OccupancyMap::Load(Write("t.yaml", Yaml("raw.png")));
  EXPECT_EQ(trinary.State(0, 0), CellState::kOccupied);
  EXPECT_EQ(trinary.State(5, 0), CellState::kFree);
  // negate first, as map_server does: 255 - v; 255 becomes 0 (free), 0 becomes 255 (unknown).
  const OccupancyMap negated =
      OccupancyMap::Load(Write("n.yaml", Yaml("raw.png", "mode: raw\nnegate: 1\n")));
  EXPECT_EQ(negated.State(5, 0), CellState::kFree);
  EXPECT_EQ(negated.State(0, 0), CellState::kUnknown);
  EXPECT_EQ(negated.State(4, 0), CellState::kUnknown);  // 155: beyond 100
}

TEST_F(OccupancyMapTest, ImageIsRelativeToTheYamlFolder) {
  fs::create_directories(dir_ / "maps");
  WriteImage("maps/small.png", SmallImage());
  const std::string yaml = Write("maps/m.yaml", Yaml("small.png"));
  const OccupancyMap map = OccupancyMap::Load(yaml);
  EXPECT_EQ(map.State(0, 2), CellState::kOccupied);
  // An absolute image path works too.
  const OccupancyMap abs =
      OccupancyMap::Load(Write("abs.yaml", Yaml((dir_ / "maps/small.png").string())));
  EXPECT_EQ(abs.Width(), 4);
}

TEST_F(OccupancyMapTest, WorldCellConversionsFollowOriginAndResolution) {
  WriteImage("small.pgm", SmallImage());
  const OccupancyMap map = OccupancyMap::Load(Write("map.yaml", Yaml("small.pgm")));
  // origin (1, 2), resolution 0.1: cell (0, 0) covers x [1, 1.1), y [2, 2.1).
  EXPECT_EQ(map.WorldToCell({1.05, 2.05}), Eigen::Vector2i(0, 0));
  EXPECT_EQ(map.WorldToCell({1.35, 2.25}), Eigen::Vector2i(3, 2));
  EXPECT_EQ(map.WorldToCell({0.99, 1.99}), Eigen::Vector2i(-1, -1));
  EXPECT_TRUE(map.CellCenter(3, 2).isApprox(Eigen::Vector2d(1.35, 2.25), 1e-12));
  // The top-left pixel (occupied) is at the largest y.
  EXPECT_EQ(map.StateAt({1.05, 2.25}), CellState::kOccupied);
  EXPECT_EQ(map.StateAt({1.05, 2.05}), CellState::kFree);
  EXPECT_EQ(map.StateAt({5.0, 5.0}), CellState::kUnknown);
  for (int i = -2; i < 6; ++i) {
    for (int j = -2; j < 5; ++j) {
      EXPECT_EQ(map.WorldToCell(map.CellCenter(i, j)), Eigen::Vector2i(i, j));
    }
  }
}

TEST(OccupancyMapGrid, RotatedOriginRoundTrips) {
  OccupancyMap map(10, 5, 0.2, {3.0, -1.0, M_PI / 2});
  // Map x runs along world +y: cell (2, 0)'s centre is at (3 - 0.1, -1 + 0.5).
  EXPECT_TRUE(map.CellCenter(2, 0).isApprox(Eigen::Vector2d(2.9, -0.5), 1e-12));
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 5; ++j) {
      EXPECT_EQ(map.WorldToCell(map.CellCenter(i, j)), Eigen::Vector2i(i, j));
    }
  }
  map.Set(1, 1, CellState::kOccupied);
  EXPECT_EQ(map.StateAt(map.CellCenter(1, 1)), CellState::kOccupied);
  EXPECT_THROW(map.Set(10, 0, CellState::kFree), std::out_of_range);
  EXPECT_THROW(OccupancyMap(0, 5, 0.1, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST_F(OccupancyMapTest, BadFilesNameTheFileAndTheKey) {
  WriteImage("small.pgm", SmallImage());
  const std::string file = (dir_ / "map.yaml").string();
  auto expect = [&](const std::string& yaml, const std::string& key, const std::string& what) {
    const std::string msg = LoadError(yaml);
    EXPECT_NE(msg.find(file + ": " + key), std::string::npos) << yaml << "\n-> " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << yaml << "\n-> " << msg;
  };
  expect(Yaml("missing.pgm"), "image", "no such file");
  Write("garbage.pgm", "this is not an image");
  expect(Yaml("garbage.pgm"), "image",
         "map image '" + (dir_ / "garbage.pgm").string() + "' is not a readable image");
  // A header claiming 200000 x 200000 cells is refused before a pixel is decoded.
  Write("huge.pgm", "P5\n200000 200000\n255\n\xfe\xfe");
  expect(Yaml("huge.pgm"), "image", "is 200000 x 200000 pixels, more than the limit of 16777216");
  expect("resolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", "image",
         "required");
  expect(
      "image: small.pgm\nresolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
      "free_thresh: 0.2\n",
      "resolution", "must be > 0");
  expect(
      "image: small.pgm\nresolution: -0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
      "free_thresh: 0.2\n",
      "resolution", "must be > 0");
  expect(
      "image: small.pgm\nresolution: 0.1\norigin: [0, 0]\noccupied_thresh: 0.65\n"
      "free_thresh: 0.2\n",
      "origin", "expected [x, y, yaw]");
  expect(
      "image: small.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n"
      "free_thresh: 0.2\n",
      "occupied_thresh", "[0, 1]");
  expect(
      "image: small.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
      "free_thresh: -0.1\n",
      "free_thresh", "[0, 1]");
  expect(
      "image: small.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.5\n"
      "free_thresh: 0.5\n",
      "free_thresh", "must be < occupied_thresh");
  expect("image: small.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.2\n",
         "occupied_thresh", "required");
  expect(Yaml("small.pgm", "negate: 2\n"), "negate", "must be 0, 1");
  expect(Yaml("small.pgm", "mode: binary\n"), "mode", "trinary, scale or raw");
  expect(Yaml("small.pgm", "resolutoin: 0.1\n"), "resolutoin", "unknown option key");
  expect(Yaml("small.pgm", "origin_yaw: 1\n"), "origin_yaw", "unknown option key");
  // A missing YAML names the YAML.
  const std::string missing = (dir_ / "nope.yaml").string();
  try {
    OccupancyMap::Load(missing);
    ADD_FAILURE() << "no error";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
}

// The shipped foyer: an office, a corridor with a turn, doorways >= 1.2 m and the kiosk counter,
// all connected for a robot of radius 0.305 m plus a margin (data/maps/README.md).
TEST(FoyerMap, OfficeReachesTheKioskThroughTheDoorways) {
  const OccupancyMap map =
      OccupancyMap::Load(std::string(SIL_SOURCE_DIR) + "/data/maps/foyer.yaml");
  EXPECT_DOUBLE_EQ(map.Resolution(), 0.05);
  const Eigen::Vector2d office(4.0, 16.5), kiosk(34.9, 4.5), kiosk2(34.9, 2.5);
  EXPECT_EQ(map.StateAt(office), CellState::kFree);
  EXPECT_EQ(map.StateAt(kiosk), CellState::kFree);
  EXPECT_EQ(map.StateAt({35.9, 4.5}), CellState::kOccupied);  // the counter
  EXPECT_EQ(map.StateAt({2.75, 13.9}), CellState::kFree);     // office door
  EXPECT_EQ(map.StateAt({1.5, 13.9}), CellState::kOccupied);  // office wall beside it
  EXPECT_EQ(map.StateAt({29.1, 7.1}), CellState::kFree);      // foyer doorway
  EXPECT_EQ(map.StateAt({27.0, 7.1}), CellState::kOccupied);  // foyer wall beside it
  EXPECT_EQ(map.StateAt({10.0, 5.0}), CellState::kUnknown);   // outside the building

  // Free space clear of everything not free by 0.4 m, by a distance transform.
  cv::Mat free(map.Height(), map.Width(), CV_8UC1);
  for (int j = 0; j < map.Height(); ++j) {
    for (int i = 0; i < map.Width(); ++i) {
      free.at<uint8_t>(j, i) = map.State(i, j) == CellState::kFree ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, 5);
  const auto clear = static_cast<float>(0.4 / map.Resolution());
  // Breadth-first search over 4-connected clear cells; count the path length.
  const Eigen::Vector2i start = map.WorldToCell(office);
  std::vector<int> steps(static_cast<size_t>(map.Width()) * map.Height(), -1);
  std::queue<Eigen::Vector2i> q;
  steps[start.y() * map.Width() + start.x()] = 0;
  q.push(start);
  const int di[] = {1, -1, 0, 0}, dj[] = {0, 0, 1, -1};
  while (!q.empty()) {
    const Eigen::Vector2i c = q.front();
    q.pop();
    for (int k = 0; k < 4; ++k) {
      const int i = c.x() + di[k], j = c.y() + dj[k];
      if (!map.InBounds(i, j) || dist.at<float>(j, i) < clear) continue;
      int& s = steps[j * map.Width() + i];
      if (s >= 0) continue;
      s = steps[c.y() * map.Width() + c.x()] + 1;
      q.push({i, j});
    }
  }
  for (const Eigen::Vector2d& goal : {kiosk, kiosk2}) {
    const Eigen::Vector2i g = map.WorldToCell(goal);
    const int s = steps[g.y() * map.Width() + g.x()];
    ASSERT_GE(s, 0) << "no route to " << goal.transpose();
    EXPECT_GT(s * map.Resolution(), 30.0);  // tens of metres
  }
  // Beside the door the wall is not clear: the route must use the doorway.
  EXPECT_LT(dist.at<float>(map.WorldToCell({1.5, 13.9}).y(), map.WorldToCell({1.5, 13.9}).x()),
            clear);
}

}  // namespace
}  // namespace stand_in_line::navigation
