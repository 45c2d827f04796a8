#include "stand_in_line/navigation/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stand_in_line::navigation {
namespace {

constexpr double kRes = 0.05;
constexpr double kRadius = 0.305;
constexpr double kDt = 0.1;  // [s] 10 Hz

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};

// A 6 m x 4 m room with a wall at x = 3 m and doorways (1.2 m) at y in [0.4, 1.6] (lower) and,
// when `two_doors`, [2.4, 3.6] (upper).
OccupancyMap TwoRooms(bool two_doors) {
  OccupancyMap map(120, 80, kRes, Eigen::Vector3d::Zero(), CellState::kFree);
  for (int i = 0; i < 120; ++i) {
    map.Set(i, 0, CellState::kOccupied);
    map.Set(i, 79, CellState::kOccupied);
  }
  for (int j = 0; j < 80; ++j) {
    map.Set(0, j, CellState::kOccupied);
    map.Set(119, j, CellState::kOccupied);
    const bool door = (j >= 8 && j < 32) || (two_doors && j >= 48 && j < 72);
    if (!door) map.Set(60, j, CellState::kOccupied);
  }
  return map;
}

double Cast(const OccupancyMap& map, const std::vector<Circle>& people, const Eigen::Vector2d& from,
            const Eigen::Vector2d& dir, double max_range) {
  double range = max_range;
  for (double s = 0; s < max_range; s += 0.02) {
    if (map.StateAt(from + s * dir) == CellState::kOccupied) {
      range = s;
      break;
    }
  }
  for (const Circle& c : people) {
    const Eigen::Vector2d oc = from - c.centre;
    const double b = oc.dot(dir), q = oc.squaredNorm() - c.radius * c.radius;
    if (b * b - q < 0) continue;
    const double t = -b - std::sqrt(b * b - q);
    if (t > 0) range = std::min(range, t);
  }
  return range;
}

// Laser strip and sonar ring as in the other navigation tests (3 rays per sonar cone here).
RangeReadings Sense(const OccupancyMap& map, const std::vector<Circle>& people, const Pose2& pose) {
  RangeReadings r;
  const Eigen::Vector2d laser_local(0.3, 0.0);
  const Eigen::Vector2d laser = TransformPoint(pose, laser_local);
  for (int b = 0; b < 61; ++b) {
    const double a = -M_PI / 12 + b * (M_PI / 6) / 60;
    const double range =
        Cast(map, people, laser, {std::cos(pose.yaw + a), std::sin(pose.yaw + a)}, 4.0);
    if (range < 4.0) {
      r.laser.emplace_back(laser_local + range * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  for (int k = 0; k < 24; ++k) {
    const double bearing = WrapAngle(k * M_PI / 12);
    const Eigen::Vector2d mount =
        TransformPoint(pose, kRadius * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)));
    double nearest = 6.5;
    for (int ray = -1; ray <= 1; ++ray) {
      const double a = pose.yaw + bearing + ray * (M_PI / 12);
      nearest = std::min(nearest, Cast(map, people, mount, {std::cos(a), std::sin(a)}, 6.5));
    }
    r.sonar.push_back({bearing, nearest >= 6.5 ? 6.5 : nearest + kRadius});
  }
  return r;
}

struct NavRun {
  bool arrived = false, failed = false;
  double time = 0;
  Pose2 pose;
  double min_gap_people = std::numeric_limits<double>::infinity();      // [m] rim to body
  double min_wall_clearance = std::numeric_limits<double>::infinity();  // [m] centre to wall
  double max_y = -1e9;
  std::string failure;
};

// Navigator -> BaseControl -> a base ramping at 0.5 m/s^2; the true pose is the estimate.
// `estimate_offset`: the navigator's estimate is the truth shifted by this (a localization error).
// Until `guard_down_until` [s] base control holds the base (as while it restarts without fresh
// readings): every translation is refused and reported blocked.
NavRun Navigate(const OccupancyMap& map, const std::vector<Circle>& people, Pose2 pose,
                const Pose2& goal, NavigatorOptions options, double limit,
                const Eigen::Vector2d& estimate_offset = Eigen::Vector2d::Zero(),
                double guard_down_until = 0.0) {
  Navigator nav(map, GridPlannerOptions{}, PathFollowerOptions{}, options);
  BaseControl guard{BaseControlOptions{}};
  GridPlannerOptions bare;  // clearance to walls only, for the measurement
  bare.inflation_margin_m = 0;
  GridPlanner walls(map, bare);
  NavRun run;
  EXPECT_TRUE(nav.SetGoal(goal, true, pose, 0.0).Ok());
  double v = 0;
  bool blocked = false;
  for (double t = 0; t < limit; t += kDt) {
    NavigatorInput in;
    in.time = t;
    in.pose = {pose.x + estimate_offset.x(), pose.y + estimate_offset.y(), pose.yaw};
    in.readings = Sense(map, people, pose);
    in.base_blocked = blocked;
    const NavigatorOutput out = nav.Step(in);
    if (out.arrived) run.arrived = true;
    if (out.failed) {
      run.failed = true;
      run.failure = out.message;
    }
    if (out.arrived || out.failed) {
      run.time = t;
      break;
    }
    BaseControlOutput safe = guard.Step(t, out.velocity, in.readings, t, false);
    if (t < guard_down_until) {
      safe.blocked = safe.blocked || out.velocity.v != 0.0;
      safe.velocity = {};
    }
    blocked = safe.blocked;
    for (int k = 0; k < 10; ++k) {
      const double dt = kDt / 10;
      v += std::clamp(safe.velocity.v - v, -0.5 * dt, 0.5 * dt);
      pose = Compose(pose, {v * dt, 0.0, safe.velocity.w * dt});
      for (const Circle& c : people) {
        run.min_gap_people =
            std::min(run.min_gap_people, (c.centre - Xy(pose)).norm() - c.radius - kRadius);
      }
      run.min_wall_clearance = std::min(run.min_wall_clearance, walls.Clearance(Xy(pose)));
      run.max_y = std::max(run.max_y, pose.y);
    }
  }
  run.pose = pose;
  return run;
}

TEST(Navigator, ReplansAroundAPersonStandingInTheDoorway) {
  const OccupancyMap map = TwoRooms(true);
  const std::vector<Circle> person = {{{3.0, 1.0}, 0.2}};  // in the lower doorway, not on the map
  const Pose2 goal{5.0, 1.0, 0.0};
  const NavRun run = Navigate(map, person, {1.0, 1.0, 0.0}, goal, NavigatorOptions{}, 200.0);
  ASSERT_TRUE(run.arrived) << run.failure;
  EXPECT_LT(std::hypot(run.pose.x - goal.x, run.pose.y - goal.y), 0.1);
  EXPECT_GT(run.max_y, 2.4);                   // went through the upper doorway
  EXPECT_GT(run.min_gap_people, 0.05);         // never touched the person
  EXPECT_GT(run.min_wall_clearance, kRadius);  // nor a wall
}

TEST(Navigator, PassesAPersonStandingByTheCorridorWall) {
  // A 1.8 m corridor (coffee_corridor's) with a person by its north wall, half in the robot's
  // lane along the middle: the way round them is 1.1 m wide. Off-axis sonar echoes of that
  // person, once placed on the transducers' axes, blocked every re-plan.
  OccupancyMap map(180, 36, kRes, Eigen::Vector3d::Zero(), CellState::kFree);
  for (int i = 0; i < 180; ++i) {
    map.Set(i, 0, CellState::kOccupied);
    map.Set(i, 35, CellState::kOccupied);
  }
  for (int j = 0; j < 36; ++j) {
    map.Set(0, j, CellState::kOccupied);
    map.Set(179, j, CellState::kOccupied);
  }
  const std::vector<Circle> person = {{{4.5, 1.3}, 0.2}};
  const Pose2 goal{8.0, 0.9, 0.0};
  const NavRun run = Navigate(map, person, {1.0, 0.9, 0.0}, goal, NavigatorOptions{}, 200.0);
  ASSERT_TRUE(run.arrived) << run.failure;
  EXPECT_LT(run.time, 80.0);  // 7 m at 0.2 m/s is 35 s: no long stand-off
  EXPECT_GT(run.min_gap_people, 0.05);
}

TEST(Navigator, StraightThroughWhenNobodyIsInTheWay) {
  const OccupancyMap map = TwoRooms(true);
  const NavRun run = Navigate(map, {}, {1.0, 1.0, 0.0}, {5.0, 1.0, 0.0}, NavigatorOptions{}, 100);
  ASSERT_TRUE(run.arrived);
  EXPECT_LT(run.max_y, 1.3);  // through the lower doorway
  EXPECT_LT(run.time, 4.0 / 0.2 + 8.0);
  EXPECT_GT(run.min_wall_clearance, kRadius + 0.05);
}

TEST(Navigator, FailsWhenTheOnlyDoorwayStaysBlocked) {
  const OccupancyMap map = TwoRooms(false);
  const std::vector<Circle> person = {{{3.0, 1.0}, 0.2}};
  NavigatorOptions options;
  options.give_up_s = 15.0;
  const NavRun run = Navigate(map, person, {1.0, 1.0, 0.0}, {5.0, 1.0, 0.0}, options, 200.0);
  EXPECT_FALSE(run.arrived);
  ASSERT_TRUE(run.failed);
  EXPECT_NE(run.failure.find("without a path"), std::string::npos) << run.failure;
  EXPECT_GT(run.min_gap_people, 0.05);
}

// A 0.95 m doorway (the generated sites' doors are 0.9-1.6 m): the jambs the laser and the sonar
// see beside the way are the map's own walls, neither blocking the way nor marked to narrow it.
OccupancyMap NarrowDoor() {
  OccupancyMap map = TwoRooms(false);
  for (int j = 1; j < 79; ++j) {
    const bool door = j >= 20 && j < 39;  // y in [1.0, 1.95)
    map.Set(60, j, door ? CellState::kFree : CellState::kOccupied);
  }
  return map;
}

TEST(Navigator, ThroughANarrowDoorwayWhoseJambsTheMapExplains) {
  const OccupancyMap map = NarrowDoor();
  const Pose2 goal{5.0, 1.5, 0.0};
  // The estimate 8 cm off the truth, as MCL keeps it.
  const Eigen::Vector2d error(0.0, 0.08);
  const NavRun run = Navigate(map, {}, {1.0, 0.8, 0.0}, goal, NavigatorOptions{}, 200.0, error);
  ASSERT_TRUE(run.arrived) << run.failure;
  EXPECT_LT(run.time, 60.0);
  // Taken for obstacles, the jambs close it.
  NavigatorOptions blind;
  blind.map_explained_m = 0.0;
  blind.give_up_s = 20.0;
  const NavRun closed = Navigate(map, {}, {1.0, 0.8, 0.0}, goal, blind, 200.0, error);
  EXPECT_FALSE(closed.arrived && closed.time < run.time + 5.0)
      << "the narrow door is as easy without the map's explanation: the test no longer tests it";
}

// Base control held the base (as while it restarts without fresh readings), and the re-plans made
// meanwhile found the doorway shut by returns they took for obstacles (here the jambs, with the
// map's explanation off). Once base control lets the base go, nothing lies on the path: the robot
// goes on along it rather than waiting out give_up_s for a new one.
TEST(Navigator, GoesOnAlongItsPathWhenTheWayClearsThoughNoNewPathIsFound) {
  const OccupancyMap map = NarrowDoor();
  const Pose2 goal{5.0, 1.5, 0.0};
  NavigatorOptions blind;
  blind.map_explained_m = 0.0;  // every jamb return is marked: each re-plan fails
  blind.give_up_s = 60.0;
  const Pose2 start{2.0, 1.45, 0.0};  // 0.5 m before the doorway, on its centre line
  const NavRun held = Navigate(map, {}, start, goal, blind, 200.0, Eigen::Vector2d::Zero(), 10.0);
  ASSERT_TRUE(held.arrived) << held.failure;
  EXPECT_LT(held.time, 40.0);
  // A person standing in the doorway is still a block: no going on into them, and the goal fails
  // give_up_s after the block began, resumes and all.
  NavigatorOptions patient;
  patient.give_up_s = 20.0;
  const std::vector<Circle> person = {{{3.0, 1.45}, 0.2}};
  const NavRun blocked =
      Navigate(map, person, start, goal, patient, 200.0, Eigen::Vector2d::Zero(), 10.0);
  EXPECT_FALSE(blocked.arrived);
  ASSERT_TRUE(blocked.failed);
  EXPECT_LT(blocked.time, 35.0) << "the give-up clock started over";
  EXPECT_GT(blocked.min_gap_people, 0.05);
}

// Base control stops the base where every re-plan finds a way (as between two people either side
// of a doorway whom the plan passes and the guard does not: generated coffee site seed 42
// re-planned the same 20.3 m path every 2.2 s for 400 s until the errand's time-out). New paths
// into the same block are no way on: the goal fails give_up_s after the block began, naming the new
// paths.
TEST(Navigator, FailsWhenEveryNewPathLeadsIntoTheSameBlock) {
  const OccupancyMap map = TwoRooms(true);
  NavigatorOptions options;
  options.give_up_s = 20.0;
  const NavRun run = Navigate(map, {}, {1.0, 1.0, 0.0}, {5.0, 1.0, 0.0}, options, 200.0,
                              Eigen::Vector2d::Zero(), 1e9);
  EXPECT_FALSE(run.arrived);
  ASSERT_TRUE(run.failed) << "the new paths started the give-up clock over";
  EXPECT_LT(run.time, 25.0);
  EXPECT_NE(run.failure.find("led into the same block (base control stopped"), std::string::npos)
      << run.failure;
  // Held for less than give_up_s, the robot goes on along a new path and arrives.
  const NavRun held = Navigate(map, {}, {1.0, 1.0, 0.0}, {5.0, 1.0, 0.0}, options, 200.0,
                               Eigen::Vector2d::Zero(), 15.0);
  EXPECT_TRUE(held.arrived) << held.failure;
}

TEST(Navigator, SetGoalFailsForAnUnreachableGoal) {
  const OccupancyMap map = TwoRooms(false);
  Navigator nav(map, GridPlannerOptions{}, PathFollowerOptions{}, NavigatorOptions{});
  const Plan& plan = nav.SetGoal({50.0, 1.0, 0.0}, false, {1.0, 1.0, 0.0}, 0.0);
  EXPECT_FALSE(plan.Ok());
  EXPECT_EQ(nav.State(), NavState::kFailed);
}

TEST(NavigationOptions, TheShippedConfigLoads) {
  const NavigationOptions o =
      NavigationOptions::LoadFile(std::string(SIL_SOURCE_DIR) + "/config/navigation.yaml");
  EXPECT_DOUBLE_EQ(o.base_control.max_v, 0.2);  // paper §5
  EXPECT_DOUBLE_EQ(o.follower.max_v, 0.2);
  EXPECT_DOUBLE_EQ(o.planner.robot_radius_m, 0.305);
  EXPECT_EQ(o.particle_filter.particles, ParticleFilterOptions{}.particles);
  auto typo = OptionReader::FromString("planner:\n  robot_radius: 0.3\n", "navigation.yaml");
  EXPECT_THROW(NavigationOptions::Load(typo), OptionError);
  auto section = OptionReader::FromString("planer: {}\n", "navigation.yaml");
  EXPECT_THROW(NavigationOptions::Load(section), OptionError);
}

}  // namespace
}  // namespace stand_in_line::navigation
