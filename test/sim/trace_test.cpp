// The trace picture: it records the robot's estimate and every person (walkers too), and draws a
// legend and a scale bar of the stated length on sites of different sizes.

#include "stand_in_line/sim/trace.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "stand_in_line/sim/trial.h"

namespace stand_in_line::sim {
namespace {

const std::string kSource = SIL_SOURCE_DIR;

const TrialConfig& Config() {
  static const TrialConfig config = TrialConfig::Load(kSource);
  return config;
}

// A line of two at the foyer's kiosk served in 2-3 s, an arrival at 1 s walking up from the
// west, the robot driving east for a few seconds.
Trial::ScriptCommand East(const Trial&) {
  Trial::ScriptCommand c;
  c.velocity = Velocity{0.15, 0.05};
  return c;
}

Scenario Foyer() {
  return Scenario::FromString(
      "map: data/maps/foyer.yaml\nservice_points:\n"
      "  - {name: kiosk, pose: [34.9, 4.5, 0.0], line_direction: 3.14159265, people_in_line: 2,"
      " service_time_s: [2, 3]}\n"
      "arrivals: {times_s: [1], from: [27.5, 3.5]}\n"
      "bystanders: [[30.0, 2.0, 0.0]]\n"
      "robot: {start: [28.0, 6.0, 0.0]}\ntask: line\ntime_limit_s: 12\nseed: 1\n",
      "trace_test.yaml", kSource);
}

TEST(Trace, RecordsTheEstimateAndEveryPersonByRole) {
  Trial trial(Foyer(), Config(), 1);
  trial.RecordTrace(0.5);
  trial.script = East;
  trial.Run();
  const std::vector<TraceFrame>& frames = trial.Trace();
  ASSERT_GE(frames.size(), 20u);
  bool differs = false, joining = false, served = false, bystander = false;
  for (const TraceFrame& f : frames) {
    const double e = std::hypot(f.estimate.x - f.robot.x, f.estimate.y - f.robot.y);
    EXPECT_LT(e, 0.5) << f.time;
    differs = differs || e > 1e-4;  // odometry noise: the estimate is not the truth
    for (const auto& p : f.people) {
      joining = joining || p.role == TraceFrame::Person::Role::kJoining;
      served = served || p.role == TraceFrame::Person::Role::kServed;
      bystander = bystander || p.role == TraceFrame::Person::Role::kBystander;
      EXPECT_GE(p.id, 0);
    }
  }
  EXPECT_TRUE(differs);
  EXPECT_TRUE(joining);  // the arrival walking up
  EXPECT_TRUE(served);   // the served head walking away
  EXPECT_TRUE(bystander);
  const Pose2 last = trial.loop().EstimateAt(trial.simulation().Odometry());
  EXPECT_DOUBLE_EQ(frames.back().estimate.x, last.x);
  EXPECT_DOUBLE_EQ(frames.back().estimate.y, last.y);
}

// Pixels of `image` inside `area` within 40 of `bgr` in every channel (anti-aliased lines).
int Count(const cv::Mat& image, const cv::Rect& area, const cv::Vec3b& bgr) {
  int n = 0;
  for (int r = area.y; r < area.y + area.height; ++r) {
    for (int c = area.x; c < area.x + area.width; ++c) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      bool near = true;
      for (int k = 0; k < 3; ++k) near = near && std::abs(p[k] - bgr[k]) <= 40;
      n += near ? 1 : 0;
    }
  }
  return n;
}

void ExpectLegendAndScale(const cv::Mat& image, const TraceLayout& l) {
  ASSERT_FALSE(l.legend.empty());
  ASSERT_EQ(l.legend.x, l.map.x + l.map.width);
  // The legend has the swatches of the estimate (magenta), the wall and a person in line.
  EXPECT_GT(Count(image, l.legend, {200, 0, 200}), 15);
  EXPECT_GT(Count(image, l.legend, {70, 70, 70}), 300);
  EXPECT_GT(Count(image, l.legend, {200, 90, 20}), 10);
  // The scale bar: black along its stated length, white just past its end.
  const int length = static_cast<int>(std::lround(l.scale_m * l.pixels_per_m));
  ASSERT_GT(length, 20);
  for (int x = l.scale_start.x; x <= l.scale_start.x + length; ++x) {
    EXPECT_EQ(image.at<cv::Vec3b>(l.scale_start.y, x), cv::Vec3b(0, 0, 0)) << x;
  }
  EXPECT_EQ(image.at<cv::Vec3b>(l.scale_start.y, l.scale_start.x + length + 4),
            cv::Vec3b(255, 255, 255));
}

TEST(Trace, FitsALargeSiteWithADetailLegendAndScale) {
  Trial trial(Foyer(), Config(), 1);
  trial.RecordTrace(0.5);
  trial.script = East;
  trial.Run();
  TraceLayout layout;
  const cv::Mat image = DrawTrace(Foyer(), trial.Trace(), 0.305, "foyer", 60.0, 1600, &layout);
  // The foyer is 40 m x 22 m: its view fits 3/4 of 1600 px, a detail follows below.
  EXPECT_LE(layout.map.width, 1200 + 1);
  // Its known cells span ~39 m east-west (with the 0.5 m margins), not the 60 px/m asked for.
  EXPECT_GT(layout.pixels_per_m, 1200.0 / 41.0);
  EXPECT_LT(layout.pixels_per_m, 1200.0 / 38.0);
  EXPECT_FALSE(layout.detail.empty());
  EXPECT_GT(layout.detail_pixels_per_m, layout.pixels_per_m);
  EXPECT_EQ(layout.scale_m, 5.0);
  EXPECT_LE(image.rows, 28 + 1200 + 26 + 800 + 1);
  ExpectLegendAndScale(image, layout);
}

TEST(Trace, FitsASmallSiteWithAOneMetreScale) {
  // A 6 m x 4 m room (a wall all round), written as a map_server map.
  const std::string dir = ::testing::TempDir() + "/trace_small";
  std::filesystem::create_directories(dir);
  {
    std::ofstream pgm(dir + "/room.pgm", std::ios::binary);
    const int w = 120, h = 80;
    pgm << "P5\n" << w << " " << h << "\n255\n";
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const bool wall = r < 4 || c < 4 || r >= h - 4 || c >= w - 4;
        pgm.put(static_cast<char>(wall ? 0 : 254));
      }
    }
    std::ofstream(dir + "/room.yaml")
        << "image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"
           "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  }
  const Scenario scenario = Scenario::FromString(
      "map: " + dir +
          "/room.yaml\nservice_points:\n"
          "  - {name: desk, pose: [5.0, 2.0, 0.0], line_direction: 3.14159265, people_in_line: 1,"
          " service_time_s: [100, 100]}\n"
          "robot: {start: [1.0, 2.0, 0.0]}\ntask: line\ntime_limit_s: 3\nseed: 1\n",
      "small.yaml", kSource);
  Trial trial(scenario, Config(), 1);
  trial.RecordTrace(0.5);
  trial.script = East;
  trial.Run();
  TraceLayout layout;
  const cv::Mat image = DrawTrace(scenario, trial.Trace(), 0.305, "room", 60.0, 1600, &layout);
  EXPECT_DOUBLE_EQ(layout.pixels_per_m, 60.0);  // small enough for the full scale
  EXPECT_TRUE(layout.detail.empty());           // all of it happened in the room
  EXPECT_EQ(layout.scale_m, 1.0);  // 5 m would take more than half of the 7 m wide view
  EXPECT_EQ(image.cols, layout.map.width + layout.legend.width);
  ExpectLegendAndScale(image, layout);
}

}  // namespace
}  // namespace stand_in_line::sim
