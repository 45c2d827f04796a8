#include "stand_in_line/perception/smoothing.h"

#include <gtest/gtest.h>

namespace stand_in_line::perception {
namespace {

DistanceMap Blank(int rows, int cols) {
  DistanceMap m;
  m.rows = rows;
  m.cols = cols;
  m.depth.assign(static_cast<size_t>(rows) * cols, 0.0F);
  return m;
}

TEST(Smoothing, FillsASingleCellHole) {
  auto m = Blank(5, 5);
  for (auto& d : m.depth) d = 2.0F;
  m.at(2, 2) = 0.0F;
  const auto out = Smoother({}).Smooth(m);
  EXPECT_NEAR(out.at(2, 2), 2.0F, 1e-6);
}

TEST(Smoothing, AveragesNoiseOnASurface) {
  auto m = Blank(3, 3);
  for (auto& d : m.depth) d = 2.0F;
  m.at(1, 1) = 2.09F;  // within 10 cm: smoothed towards its neighbours
  const auto out = Smoother({}).Smooth(m);
  EXPECT_NEAR(out.at(1, 1), (8 * 2.0F + 2.09F) / 9.0F, 1e-5);
}

TEST(Smoothing, KeepsEdgesBetweenPeopleAtDifferentDepths) {
  // Left half at 2.0 m, right half at 2.3 m (a person in front of another).
  auto m = Blank(5, 6);
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 6; ++c) m.at(r, c) = c < 3 ? 2.0F : 2.3F;
  }
  m.at(2, 3) = 0.0F;  // a hole at the edge: its left-right pair straddles the gap
  const auto out = Smoother({}).Smooth(m);
  EXPECT_FLOAT_EQ(out.at(2, 2), 2.0F);
  EXPECT_FLOAT_EQ(out.at(1, 3), 2.3F);
  // Filled only from pairs on the same surface (up-down), never averaged across.
  EXPECT_NEAR(out.at(2, 3), 2.3F, 1e-6);
}

TEST(Smoothing, DoesNotUseNeighboursBeyondMaxRange) {
  auto m = Blank(3, 3);
  for (auto& d : m.depth) d = 4.05F;  // beyond 4 m
  m.at(1, 1) = 3.98F;
  const auto out = Smoother({}).Smooth(m);
  EXPECT_FLOAT_EQ(out.at(1, 1), 3.98F);
  EXPECT_FLOAT_EQ(out.at(0, 0), 4.05F);  // cells beyond the range keep their depth
  auto hole = Blank(3, 3);
  for (auto& d : hole.depth) d = 4.5F;
  hole.at(1, 1) = 0.0F;
  EXPECT_FLOAT_EQ(Smoother({}).Smooth(hole).at(1, 1), 0.0F);
}

TEST(Smoothing, LeavesLargeEmptyAreasEmpty) {
  auto m = Blank(7, 7);
  m.at(0, 0) = 2.0F;
  const auto out = Smoother({}).Smooth(m);
  EXPECT_EQ(out.Occupied(), 1U);
}

TEST(SmoothingOptions, Validation) {
  SmoothingOptions o;
  o.max_gap_m = -1;
  EXPECT_THROW(o.Validate(), OptionError);
  auto r = OptionReader::FromString("max_range_m: 4\nmax_gap: 0.1\n", "p.yaml: smoothing");
  EXPECT_THROW(SmoothingOptions::Load(r), OptionError);
}

}  // namespace
}  // namespace stand_in_line::perception
