// The scenario generator: the same seed gives the same files; every generated scenario loads
// through the loaders, puts nobody in a wall, in furniture or in another person, fits its lines
// on the free floor and lets the robot reach its servers; the documented variety is drawn; the
// reachability check refuses a start walled in; one generated scenario of each task runs end to
// end.

#include "stand_in_line/sim/generator.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "stand_in_line/sim/trial.h"

namespace stand_in_line::sim {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using navigation::CellState;

const std::string kSource = SIL_SOURCE_DIR;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("generator_" + name);
  fs::remove_all(dir);
  return dir;
}

// [m] from p to the nearest cell that is not free (walls, furniture, unknown), brute force.
double WallDistance(const navigation::OccupancyMap& map, const Vector2d& p, double within) {
  const Eigen::Vector2i c = map.WorldToCell(p);
  const int r = static_cast<int>(std::ceil(within / map.Resolution())) + 1;
  double best = within;
  for (int j = c.y() - r; j <= c.y() + r; ++j) {
    for (int i = c.x() - r; i <= c.x() + r; ++i) {
      if (map.State(i, j) == CellState::kFree) continue;
      const Vector2d q = map.CellCenter(i, j);
      // The cell's edge: its centre less half a cell along the larger axis.
      best = std::min(best, std::max(0.0, (q - p).norm() - 0.5 * map.Resolution()));
    }
  }
  return best;
}

TEST(Generator, SameSeedSameFilesOtherSeedOtherFiles) {
  for (const Task task : {Task::kLine, Task::kCoffee}) {
    const GeneratedScenario a = Generate(42, task);
    const GeneratedScenario b = Generate(42, task);
    EXPECT_EQ(a.scenario_yaml, b.scenario_yaml);
    EXPECT_EQ(a.site_yaml, b.site_yaml);
    EXPECT_EQ(a.map_yaml, b.map_yaml);
    ASSERT_EQ(a.map_image.size(), b.map_image.size());
    EXPECT_EQ(cv::countNonZero(a.map_image != b.map_image), 0);
    const GeneratedScenario c = Generate(43, task);
    EXPECT_NE(a.scenario_yaml, c.scenario_yaml);
  }
  EXPECT_NE(Generate(42, Task::kLine).scenario_yaml, Generate(42, Task::kCoffee).scenario_yaml);
  // Written twice, the files are byte for byte the same.
  const fs::path d1 = TempDir("same1"), d2 = TempDir("same2");
  WriteGenerated(Generate(7, Task::kCoffee), d1.string());
  WriteGenerated(Generate(7, Task::kCoffee), d2.string());
  for (const char* name : {"map.pgm", "map.yaml", "site.yaml", "scenario.yaml"}) {
    EXPECT_EQ(fs::file_size(d1 / name), fs::file_size(d2 / name)) << name;
    std::ifstream f1(d1 / name, std::ios::binary), f2(d2 / name, std::ios::binary);
    const std::string s1((std::istreambuf_iterator<char>(f1)), std::istreambuf_iterator<char>());
    const std::string s2((std::istreambuf_iterator<char>(f2)), std::istreambuf_iterator<char>());
    EXPECT_EQ(s1, s2) << name;
  }
}

// Every generated scenario of seeds 1..N, checked by the loaders and, independently of
// Scenario::Check, on its map: people on free floor clear of walls and furniture and apart,
// the robot's base clear of walls, nobody on the robot's start, the servers reachable.
TEST(Generator, EveryScenarioLoadsAndPutsEveryoneOnFreeFloor) {
  const PlacementRules rules;
  int people = 0, scenarios = 0;
  for (const Task task : {Task::kLine, Task::kCoffee}) {
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
      const GeneratedScenario g = Generate(seed, task);
      const fs::path dir = TempDir("all");
      Scenario sc;
      ASSERT_NO_THROW(sc = Scenario::Load(WriteGenerated(g, dir.string()))) << g.description;
      ++scenarios;
      const std::string what = "seed " + std::to_string(seed) + ": " + g.description;
      EXPECT_EQ(sc.task, task);
      EXPECT_EQ(sc.seed, seed);
      EXPECT_EQ(Unreachable(sc), "") << what;
      // Everyone standing at time 0.
      std::vector<Vector2d> at;
      for (const int i : sc.Lines()) {
        const ServicePointSpec& sp = sc.service_points[i];
        for (int k = 0; k < sp.people_in_line; ++k) {
          at.push_back(PointAlongLine(sp, k * rules.initial_spacing_m));
        }
      }
      for (const Pose2& b : sc.bystanders) at.emplace_back(b.x, b.y);
      for (size_t a = 0; a < at.size(); ++a) {
        ++people;
        EXPECT_EQ(sc.map.StateAt(at[a]), CellState::kFree) << what;
        // A torso is at least 0.1 m across each way from its centre.
        EXPECT_GE(WallDistance(sc.map, at[a], 0.5), 0.1) << what << " person " << a;
        for (size_t b = a + 1; b < at.size(); ++b) {
          EXPECT_GE((at[a] - at[b]).norm(), 0.5) << what << " people " << a << ", " << b;
        }
        EXPECT_GE((at[a] - Vector2d(sc.robot_start.x, sc.robot_start.y)).norm(), 0.6) << what;
      }
      EXPECT_GE(WallDistance(sc.map, {sc.robot_start.x, sc.robot_start.y}, 1.0),
                rules.robot_radius_m)
          << what;
      for (const ServicePointSpec& sp : sc.service_points) {
        EXPECT_EQ(sc.map.StateAt({sp.pose.x, sp.pose.y}), CellState::kFree) << what;
      }
      // The site file the robot's nodes read names the same points.
      const robot::Site site = robot::Site::Load((dir / "site.yaml").string());
      ASSERT_EQ(site.service_points.size(), sc.service_points.size());
      for (size_t k = 0; k < site.service_points.size(); ++k) {
        EXPECT_EQ(site.service_points[k].name, sc.service_points[k].name);
        EXPECT_NEAR(site.service_points[k].pose.x, sc.service_points[k].pose.x, 1e-9);
        EXPECT_EQ(site.service_points[k].feeds, sc.service_points[k].feeds);
      }
      if (task == Task::kCoffee) {
        EXPECT_EQ(g.summary["robot"]["where"], "in the room") << what;
      }
    }
  }
  EXPECT_EQ(scenarios, 120);
  EXPECT_GT(people, 300);
}

// Over 200 seeds the generator draws what its distributions promise.
TEST(Generator, DrawsTheDocumentedVariety) {
  std::set<std::string> shapes, walls, layouts, vias, bystanders, starts, lighting;
  int bent = 0, followed = 0, backwards = 0, arrivals = 0, empty_lines = 0, long_lines = 0;
  double smallest = 1e9, largest = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const nlohmann::ordered_json s = Generate(seed, Task::kLine).summary;
    shapes.insert(s["site"]["shape"].get<std::string>().substr(0, 8));
    walls.insert(s["site"]["counter_wall"]);
    layouts.insert(s["site"]["layout"]);
    if (!s["site"]["room"].is_null()) {
      const std::string via = s["site"]["room"]["via"];
      vias.insert(via.find("turn") != std::string::npos
                      ? "turn"
                      : via.substr(0, 10));  // "a corridor"/"a door"
    }
    followed += s["site"]["line_follows_furniture"].get<bool>() ? 1 : 0;
    for (const auto& l : s["people"]["lines"]) {
      bent += l["bent"].get<bool>() ? 1 : 0;
      backwards += static_cast<int>(l["backwards"].size());
      empty_lines += l["people"] == 0 ? 1 : 0;
      long_lines += l["people"] == 8 ? 1 : 0;
    }
    for (const auto& b : s["people"]["bystanders"]) bystanders.insert(b);
    arrivals += s["people"]["arrivals_per_min"].get<double>() > 0 ? 1 : 0;
    starts.insert(s["robot"]["where"]);
    lighting.insert(s["lighting"]);
    smallest = std::min(smallest, s["site"]["hall_m"][0].get<double>());
    largest = std::max(largest, s["site"]["hall_m"][0].get<double>());
  }
  EXPECT_EQ(shapes, (std::set<std::string>{"L-shaped", "rectangl"}));
  EXPECT_EQ(walls, (std::set<std::string>{"east", "north", "south", "west"}));
  EXPECT_EQ(layouts.size(), 3U);
  EXPECT_EQ(vias, (std::set<std::string>{"a corridor", "a door", "turn"}));
  EXPECT_EQ(bystanders, (std::set<std::string>{"anywhere", "on the way", "beside the viewing spot",
                                               "beside a doorway"}));
  EXPECT_EQ(starts, (std::set<std::string>{"near the line", "across the hall", "in the room"}));
  EXPECT_EQ(lighting, (std::set<std::string>{"normal", "harsh"}));
  EXPECT_GT(bent, 5);
  EXPECT_GT(followed, 1);
  EXPECT_GT(backwards, 10);
  EXPECT_GT(arrivals, 60);
  EXPECT_GT(empty_lines, 5);
  EXPECT_GT(long_lines, 5);
  EXPECT_LT(smallest, 10.0);
  EXPECT_GT(largest, 30.0);
}

// A start walled in is refused, naming what cannot be reached; so is a line's end behind its
// own people.
TEST(Generator, UnreachableNamesWhatTheRobotCannotReach) {
  Scenario sc = Scenario::Load(WriteGenerated(Generate(3, Task::kLine), TempDir("wall").string()));
  ASSERT_EQ(Unreachable(sc), "");
  const Vector2d s(sc.robot_start.x, sc.robot_start.y);
  for (double a = 0; a < 2 * M_PI; a += 0.01) {
    const Eigen::Vector2i c = sc.map.WorldToCell(s + 0.9 * Vector2d(std::cos(a), std::sin(a)));
    if (sc.map.InBounds(c.x(), c.y())) sc.map.Set(c.x(), c.y(), CellState::kOccupied);
  }
  const std::string why = Unreachable(sc);
  EXPECT_NE(why.find("cannot reach service point"), std::string::npos) << why;
}

TEST(Generator, UnreachableSeesThePeopleInTheWay) {
  // The foyer's kiosk with a ring of bystanders round the robot's start: the servers are
  // reachable on the map, the line's end is not.
  std::string yaml =
      "map: data/maps/foyer.yaml\n"
      "service_points:\n"
      "  - {name: kiosk, pose: [34.9, 4.5, 0.0], line_direction: 3.14159265, people_in_line: 2}\n"
      "robot: {start: [24.0, 3.5, 0.0]}\n"
      "bystanders:\n";
  for (int k = 0; k < 10; ++k) {
    const double a = k * M_PI / 5;
    yaml += "  - [" + std::to_string(24.0 + 0.9 * std::cos(a)) + ", " +
            std::to_string(3.5 + 0.9 * std::sin(a)) + ", 0.0]\n";
  }
  const Scenario sc = Scenario::FromString(yaml, "ring.yaml", kSource);
  const std::string why = Unreachable(sc);
  EXPECT_NE(why.find("cannot reach the end of line 'kiosk'"), std::string::npos) << why;
  EXPECT_NE(why.find("past the people"), std::string::npos) << why;
}

// One generated scenario of each task through the whole loop (rendered stereo, detection, the
// behaviour, motion): seeds whose runs succeed today. Line 8 starts in a room 26 m from the
// counter, down a corridor that turns (the approach is planned); coffee 6 crosses a corridor.
TEST(Generator, OneGeneratedScenarioOfEachTaskRunsEndToEnd) {
  const TrialConfig config = TrialConfig::Load(kSource);
  for (const auto& [task, seed] : {std::pair<Task, std::uint64_t>{Task::kLine, 8},
                                   std::pair<Task, std::uint64_t>{Task::kCoffee, 6}}) {
    const GeneratedScenario g = Generate(seed, task);
    const Scenario sc = Scenario::Load(WriteGenerated(g, TempDir("run").string()));
    Trial trial(sc, config, sc.seed);
    const TrialResult r = trial.Run();
    EXPECT_TRUE(r.success) << g.description << ": " << r.reason;
    EXPECT_EQ(r.robot_collisions, 0);
    if (task == Task::kCoffee) {
      EXPECT_TRUE(r.delivered) << r.reason;
    }
  }
}

}  // namespace
}  // namespace stand_in_line::sim
