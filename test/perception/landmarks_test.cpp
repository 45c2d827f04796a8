#include "stand_in_line/perception/landmarks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stand_in_line::perception {
namespace {

// A front-view silhouette on a distance map at depth 2 m, lateral centre at column 100:
// widths per height [m] of a 1.75 m person.
double SilhouetteWidth(double z) {
  if (z > 1.75) return 0.0;
  if (z > 1.72) return 0.08;  // crown
  if (z > 1.56) return 0.16;  // head
  if (z > 1.49) return 0.11;  // neck: 1.49-1.56, narrowest below the head
  if (z > 0.85) return 0.44;  // shoulders and torso
  return 0.30;                // legs (two legs read as their outer extent)
}

struct Built {
  DistanceMap map;
  Cluster cluster;
};

Built MakePerson(double (*width)(double)) {
  Built b;
  auto& m = b.map;
  m.rows = 240;
  m.cols = 200;
  m.cell = 0.01;
  m.min_height = 0.1;
  m.min_lateral = -1.0;
  m.depth.assign(static_cast<size_t>(m.rows) * m.cols, 0.0F);
  for (int r = 0; r < m.rows; ++r) {
    const double w = width(m.Height(r));
    for (int c = 0; c < m.cols; ++c) {
      if (std::abs(m.Lateral(c)) < w / 2) {
        m.at(r, c) = 2.0F;
        b.cluster.cells.push_back(r * m.cols + c);
      }
    }
  }
  b.cluster.min_row = b.cluster.cells.front() / m.cols;
  b.cluster.max_row = b.cluster.cells.back() / m.cols;
  b.cluster.min_col = m.cols;
  b.cluster.max_col = 0;
  for (int i : b.cluster.cells) {
    b.cluster.min_col = std::min(b.cluster.min_col, i % m.cols);
    b.cluster.max_col = std::max(b.cluster.max_col, i % m.cols);
  }
  return b;
}

TEST(Landmarks, SilhouetteGivesNeckAndChestHeights) {
  const auto b = MakePerson(SilhouetteWidth);
  std::string why;
  const auto lm = LandmarkFinder({}).Find(b.map, b.cluster, &why);
  ASSERT_TRUE(lm) << why;
  EXPECT_NEAR(lm->top_height, 1.75, 0.011);
  EXPECT_NEAR(lm->neck_height, 1.525, 0.03);  // middle of the 1.49-1.56 neck
  EXPECT_NEAR(lm->nose_height, (1.75 + lm->neck_height) / 2, 1e-9);
  EXPECT_NEAR(lm->chest_height, lm->neck_height - 0.20, 1e-9);  // paper: 20 cm below the neck
  // Chest slice: one point per column of the 44 cm torso, at 2 m depth.
  EXPECT_NEAR(static_cast<double>(lm->chest_points.size()), 44.0, 1.0);
  for (const auto& p : lm->chest_points) EXPECT_NEAR(p.x(), 2.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(lm->head_points.size()), 16.0, 1.0);
}

double Short(double z) { return z < 1.0 ? 0.4 : 0.0; }  // a table or a child
double Wall(double z) { return z < 1.8 ? 1.6 : 0.0; }

TEST(Landmarks, RejectsClustersThatAreNotPeople) {
  std::string why;
  const auto a = MakePerson(Short);
  EXPECT_FALSE(LandmarkFinder({}).Find(a.map, a.cluster, &why));
  EXPECT_NE(why.find("min_top_height_m"), std::string::npos) << why;
  const auto w = MakePerson(Wall);
  EXPECT_FALSE(LandmarkFinder({}).Find(w.map, w.cluster, &why));
  EXPECT_NE(why.find("max_width_m"), std::string::npos) << why;
}

TEST(Landmarks, IgnoresAStrayCellAboveTheHead) {
  auto b = MakePerson(SilhouetteWidth);
  // One noise cell 20 cm above the head.
  const int r = static_cast<int>((1.95 - b.map.min_height) / b.map.cell);
  b.map.at(r, 100) = 2.0F;
  b.cluster.cells.push_back(r * b.map.cols + 100);
  b.cluster.max_row = r;
  const auto lm = LandmarkFinder({}).Find(b.map, b.cluster);
  ASSERT_TRUE(lm);
  EXPECT_NEAR(lm->top_height, 1.75, 0.011);
}

TEST(LandmarkOptions, Validation) {
  LandmarkOptions o;
  o.neck_search_to_m = 0.05;
  EXPECT_THROW(o.Validate(), OptionError);
}

}  // namespace
}  // namespace stand_in_line::perception
