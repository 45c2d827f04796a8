#include "stand_in_line/navigation/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace stand_in_line::navigation {
namespace {

constexpr double kRes = 0.05;  // [m/cell]

// A corridor 15 m x 1.8 m (free x in [0, 15], y in [0, 1.8]) in solid walls, with door recesses
// (1 m wide, 0.3 m deep) at irregular places so that the position along it is observable.
OccupancyMap Corridor() {
  const Eigen::Vector3d origin(-0.5, -0.6, 0.0);
  OccupancyMap map(320, 60, kRes, origin, CellState::kOccupied);
  auto carve = [&](double x0, double x1, double y0, double y1) {
    for (int j = 0; j < map.Height(); ++j) {
      for (int i = 0; i < map.Width(); ++i) {
        const Eigen::Vector2d c = map.CellCenter(i, j);
        if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1) {
          map.Set(i, j, CellState::kFree);
        }
      }
    }
  };
  carve(0.0, 15.0, 0.0, 1.8);
  for (double x : {3.0, 8.0, 11.5}) carve(x, x + 1.0, 1.7, 2.1);  // recesses on the left wall
  for (double x : {6.5, 12.6}) carve(x, x + 1.0, -0.3, 0.1);      // ... and on the right
  return map;
}

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};

// The range [m] along a ray from `from` in direction `dir` (unit) to the first occupied cell or
// person, up to max_range (returned when nothing is hit).
double CastRay(const OccupancyMap& map, const std::vector<Circle>& people,
               const Eigen::Vector2d& from, const Eigen::Vector2d& dir, double max_range) {
  double range = max_range;
  for (double s = 0; s < max_range; s += 0.01) {
    if (map.StateAt(from + s * dir) == CellState::kOccupied) {
      range = s;
      break;
    }
  }
  for (const Circle& c : people) {
    const Eigen::Vector2d oc = from - c.centre;
    const double b = oc.dot(dir), q = oc.squaredNorm() - c.radius * c.radius;
    const double disc = b * b - q;
    if (disc < 0) continue;
    const double t = -b - std::sqrt(disc);
    if (t > 0) range = std::min(range, t);
  }
  return range;
}

// Xavier's range sensors by ray casting (urdf/xavier.urdf, xavier_sensors.yaml): the laser strip
// at (0.3, 0) in base_link, 61 beams over 30 deg, 4 m, 5 mm noise; 24 sonars on the 0.305 m rim,
// 15 deg apart, the nearest of 5 rays across a 30 deg cone, 6.5 m, 2 cm noise.
RangeReadings Sense(const OccupancyMap& map, const std::vector<Circle>& people, const Pose2& pose,
                    std::mt19937* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  RangeReadings r;
  const Eigen::Vector2d laser_local(0.3, 0.0);
  const Eigen::Vector2d laser = TransformPoint(pose, laser_local);
  for (int b = 0; b < 61; ++b) {
    const double a = -M_PI / 12 + b * (M_PI / 6) / 60;
    const Eigen::Vector2d dir(std::cos(pose.yaw + a), std::sin(pose.yaw + a));
    const double range = CastRay(map, people, laser, dir, 4.0);
    if (range >= 4.0) continue;
    const double noisy = range + 0.005 * n01(*rng);
    r.laser.emplace_back(laser_local + noisy * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  for (int k = 0; k < 24; ++k) {
    const double bearing = WrapAngle(k * M_PI / 12);
    const Eigen::Vector2d mount =
        TransformPoint(pose, 0.305 * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)));
    double nearest = 6.5;
    for (int ray = -2; ray <= 2; ++ray) {
      const double a = pose.yaw + bearing + ray * (M_PI / 24);
      nearest = std::min(nearest, CastRay(map, people, mount, {std::cos(a), std::sin(a)}, 6.5));
    }
    // Range from the base_link origin (SonarReading).
    const double range = nearest >= 6.5 ? 6.5 : nearest + 0.305 + 0.02 * n01(*rng);
    r.sonar.push_back({bearing, range});
  }
  return r;
}

// Drives the robot along the corridor and back with noisy odometry, running the filter at every
// 5 cm of travel; records the estimate's errors.
struct RunResult {
  std::vector<double> position_error;  // [m] per update
  std::vector<double> yaw_error;       // [rad]
  std::vector<double> sigma_xy;        // [m] sqrt(var x + var y) of the estimate
  double odometry_error = 0;           // [m] dead reckoning at the end
};

RunResult DriveCorridor(ParticleFilter* filter, const OccupancyMap& map,
                        const std::vector<Circle>& people, const Pose2& start, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  // The path: east to x = 13, a half turn in place, west to x = 2.
  std::vector<std::pair<double, double>> moves;  // (distance, turn) per step
  for (int k = 0; k < 230; ++k) moves.emplace_back(0.05, 0.0);
  for (int k = 0; k < 20; ++k) moves.emplace_back(0.0, M_PI / 20);
  for (int k = 0; k < 220; ++k) moves.emplace_back(0.05, 0.0);

  RunResult out;
  Pose2 truth = start, odom = start;
  for (const auto& [d, a] : moves) {
    truth = Compose(truth, {d, 0.0, a});
    // Odometry noise as sim::BaseMotionOptions' defaults (2 % per sqrt(m), 3 % per sqrt(rad))
    // plus a heading drift while driving (1 deg per sqrt(m)) that the simulator lacks.
    const double dn = d + 0.02 * std::sqrt(d) * n01(rng);
    const double an =
        a + 0.03 * std::sqrt(std::abs(a)) * n01(rng) + 0.0175 * std::sqrt(d) * n01(rng);
    const Pose2 odom_prev = odom;
    odom = Compose(odom, {dn, 0.0, an});
    filter->Predict(odom_prev, odom);
    filter->Update(Sense(map, people, truth, &rng));
    const PoseEstimate e = filter->Estimate();
    out.position_error.push_back(std::hypot(e.pose.x - truth.x, e.pose.y - truth.y));
    out.yaw_error.push_back(std::abs(WrapAngle(e.pose.yaw - truth.yaw)));
    out.sigma_xy.push_back(std::sqrt(e.covariance(0, 0) + e.covariance(1, 1)));
  }
  out.odometry_error = std::hypot(odom.x - truth.x, odom.y - truth.y);
  return out;
}

double MaxFrom(const std::vector<double>& v, std::size_t from) {
  return *std::max_element(v.begin() + static_cast<long>(from), v.end());
}
double MeanFrom(const std::vector<double>& v, std::size_t from) {
  double s = 0;
  for (std::size_t k = from; k < v.size(); ++k) s += v[k];
  return s / static_cast<double>(v.size() - from);
}

TEST(ParticleFilter, ConvergesFromASpreadStartAndStaysConverged) {
  const OccupancyMap map = Corridor();
  const Pose2 start{1.5, 0.9, 0.0};
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    ParticleFilterOptions options;
    options.seed = seed;
    ParticleFilter filter(map, options);
    // The believed start is 0.4 m and 0.15 rad off, with a spread that covers the truth.
    filter.Initialize({1.9, 0.7, 0.15}, Eigen::Vector3d(0.5, 0.3, 0.2));
    const double initial_sigma =
        std::sqrt(filter.Estimate().covariance(0, 0) + filter.Estimate().covariance(1, 1));
    const RunResult r = DriveCorridor(&filter, map, {}, start, 100 + seed);
    // Converged within 2 m of travel (40 updates) ...
    EXPECT_LT(r.position_error[40], 0.15) << "seed " << seed;
    // ... and stays so over the remaining 21 m, the half turn included.
    EXPECT_LT(MaxFrom(r.position_error, 40), 0.2) << "seed " << seed;
    EXPECT_LT(MeanFrom(r.position_error, 40), 0.08) << "seed " << seed;
    EXPECT_LT(MaxFrom(r.yaw_error, 40), 0.1) << "seed " << seed;
    EXPECT_LT(r.position_error.back(), 0.15) << "seed " << seed;
    // The covariance shrinks from the spread and tells the truth about the error: within
    // 3 sigma + 5 cm on at least 95 % of the updates.
    EXPECT_GT(initial_sigma, 0.4);
    EXPECT_LT(MaxFrom(r.sigma_xy, 40), 0.25) << "seed " << seed;
    int consistent = 0;
    for (std::size_t k = 40; k < r.position_error.size(); ++k) {
      consistent += r.position_error[k] <= 3 * r.sigma_xy[k] + 0.05;
    }
    EXPECT_GE(consistent, 0.95 * static_cast<double>(r.position_error.size() - 40))
        << "seed " << seed;
  }
}

// A map of `width` x `height` cells (origin (-0.5, -0.5)) whose cells are free where
// `free(cell centre)` holds, occupied elsewhere.
template <typename Free>
OccupancyMap FreeWhere(int width, int height, const Free& free) {
  OccupancyMap map(width, height, kRes, Eigen::Vector3d(-0.5, -0.5, 0.0), CellState::kOccupied);
  for (int j = 0; j < map.Height(); ++j) {
    for (int i = 0; i < map.Width(); ++i) {
      if (free(map.CellCenter(i, j))) map.Set(i, j, CellState::kFree);
    }
  }
  return map;
}

// A room 8 m x 6 m (free x in [0, 8], y in [0, 6]) with what makes a place recognizable: a
// pillar, a box against the north wall and an alcove in the east wall.
OccupancyMap Room() {
  return FreeWhere(180, 140, [](const Eigen::Vector2d& c) {
    const bool room = c.x() > 0 && c.x() < 8 && c.y() > 0 && c.y() < 6;
    const bool alcove = c.x() >= 8 && c.x() < 8.8 && c.y() > 1.0 && c.y() < 2.2;
    const bool pillar = std::hypot(c.x() - 5.0, c.y() - 2.0) < 0.3;
    const bool box = c.x() > 1.0 && c.x() < 2.2 && c.y() > 5.2;
    return (room || alcove) && !pillar && !box;
  });
}

// Global localization (amcl's global_localization): a filter started at a wrong pose (4 m off,
// facing the other way) is lost; spread uniformly over the free floor it finds the robot again
// as it drives and turns, and the set returns to the tracking size.
TEST(ParticleFilter, GlobalLocalizationRecoversFromAWrongStart) {
  const OccupancyMap map = Room();
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    ParticleFilterOptions options;
    options.seed = seed;
    ParticleFilter filter(map, options);
    filter.Initialize({6.0, 4.5, M_PI}, Eigen::Vector3d(0.1, 0.1, 0.05));
    std::mt19937 rng(200 + seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    Pose2 truth{1.5, 1.2, 0.0}, odom{0.0, 0.0, 0.0};
    auto step = [&](double d, double a) {
      truth = Compose(truth, {d, 0.0, a});
      const Pose2 prev = odom;
      odom = Compose(odom, {d + 0.02 * std::sqrt(d) * n01(rng), 0.0,
                            a + 0.03 * std::sqrt(std::abs(a)) * n01(rng)});
      filter.Predict(prev, odom);
      filter.Update(Sense(map, {}, truth, &rng));
    };
    auto error = [&] {
      const Pose2 e = filter.Estimate().pose;
      return std::hypot(e.x - truth.x, e.y - truth.y);
    };
    for (int k = 0; k < 20; ++k) step(0.05, 0.0);  // 1 m east
    ASSERT_GT(error(), 2.0) << "seed " << seed << ": the wrong start should leave it lost";

    filter.InitializeUniform();
    ASSERT_EQ(static_cast<int>(filter.Particles().size()), options.global_particles);
    double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
    for (const Particle& p : filter.Particles()) {
      EXPECT_EQ(map.StateAt({p.pose.x, p.pose.y}), CellState::kFree);
      min_x = std::min(min_x, p.pose.x);
      max_x = std::max(max_x, p.pose.x);
      min_y = std::min(min_y, p.pose.y);
      max_y = std::max(max_y, p.pose.y);
    }
    EXPECT_LT(min_x, 0.3);  // over the whole room
    EXPECT_GT(max_x, 7.7);
    EXPECT_LT(min_y, 0.3);
    EXPECT_GT(max_y, 5.7);

    // A turn in place to look around, then 2.5 m east, a quarter turn and 2.5 m north.
    for (int k = 0; k < 40; ++k) step(0.0, M_PI / 20);
    for (int k = 0; k < 50; ++k) step(0.05, 0.0);
    for (int k = 0; k < 10; ++k) step(0.0, M_PI / 20);
    for (int k = 0; k < 50; ++k) step(0.05, 0.0);
    EXPECT_LT(error(), 0.2) << "seed " << seed;
    EXPECT_LT(std::abs(WrapAngle(filter.Estimate().pose.yaw - truth.yaw)), 0.1) << "seed " << seed;
    EXPECT_EQ(static_cast<int>(filter.Particles().size()), options.particles) << "seed " << seed;
  }
}

TEST(ParticleFilter, PeopleNotOnTheMapDoNotBreakTracking) {
  const OccupancyMap map = Corridor();
  // Three people standing in the corridor (the robot passes beside them; 0.2 m body radius).
  const std::vector<Circle> people = {{{5.0, 1.35}, 0.2}, {{7.5, 0.45}, 0.2}, {{10.0, 1.4}, 0.2}};
  ParticleFilter filter(map, ParticleFilterOptions{});
  filter.Initialize({1.5, 0.9, 0.0}, Eigen::Vector3d(0.1, 0.1, 0.05));
  const RunResult r = DriveCorridor(&filter, map, people, {1.5, 0.9, 0.0}, 7);
  EXPECT_LT(MaxFrom(r.position_error, 0), 0.2);
  EXPECT_LT(MeanFrom(r.position_error, 0), 0.08);
  EXPECT_LT(MaxFrom(r.yaw_error, 0), 0.1);
}

TEST(ParticleFilter, SonarEchoesOffPeopleAreSkippedLikeTheLasers) {
  const OccupancyMap map = Corridor();
  // Two people beside the robot, between it and the walls, out of the forward laser strip.
  const std::vector<Circle> people = {{{3.0, 1.45}, 0.2}, {{3.0, 0.3}, 0.2}};
  std::mt19937 rng(3);
  const RangeReadings with = Sense(map, people, {3.0, 0.9, 0.0}, &rng);
  const RangeReadings without = Sense(map, {}, {3.0, 0.9, 0.0}, &rng);
  ASSERT_EQ(with.laser.size(), without.laser.size());  // the laser does not see them
  ParticleFilterOptions options;
  options.sonar_beams = 24;
  ParticleFilter a(map, options), b(map, options);
  a.Initialize({3.0, 0.9, 0.0}, Eigen::Vector3d(0.05, 0.05, 0.02));
  b.Initialize({3.0, 0.9, 0.0}, Eigen::Vector3d(0.05, 0.05, 0.02));
  const UpdateResult ra = a.Update(with), rb = b.Update(without);
  EXPECT_EQ(ra.sonar_used, 24);
  // The echoes off the people land far from any wall for every particle: left out.
  EXPECT_GE(ra.skipped, rb.skipped + 2);
}

// A hall (20 m x 14 m): driving along its south wall, 2 m from it, the only wall the sonar ring
// reaches (6.5 m) is that one, and the laser strip sees nothing.
OccupancyMap Hall() {
  return FreeWhere(420, 300, [](const Eigen::Vector2d& c) {
    return c.x() > 0 && c.x() < 20 && c.y() > 0 && c.y() < 14;
  });
}

// A sonar echo is the nearest wall anywhere in the 30 deg cone (Sense casts it so): off the
// wall's normal it is shorter than along the axis. Scored on the axis, every oblique echo says
// "nearer the wall" and the estimate slides towards it while the odometry (exact here) holds;
// scored at its best point across the cone it stays.
TEST(ParticleFilter, SonarEchoesAreScoredAcrossTheirCone) {
  const OccupancyMap map = Hall();
  auto drift = [&](int arc_points, std::uint32_t seed) {
    ParticleFilterOptions options;
    options.sonar_arc_points = arc_points;
    options.sonar_beams = 24;
    options.seed = seed;
    ParticleFilter filter(map, options);
    Pose2 truth{3.0, 2.0, 0.0}, odom{0.0, 0.0, 0.0};
    filter.Initialize(truth, Eigen::Vector3d(0.05, 0.05, 0.02));
    std::mt19937 rng(30 + seed);
    double worst = 0;
    for (int k = 0; k < 200; ++k) {  // 10 m east
      truth = Compose(truth, {0.05, 0.0, 0.0});
      const Pose2 prev = odom;
      odom = Compose(odom, {0.05, 0.0, 0.0});
      filter.Predict(prev, odom);
      filter.Update(Sense(map, {}, truth, &rng));
      const Pose2 e = filter.Estimate().pose;
      worst = std::max(worst, std::abs(e.y - truth.y));
    }
    return worst;
  };
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const double cone = drift(5, seed), axis = drift(1, seed);
    std::printf(
        "seed %u: largest error across the hall %.3f m across the cone, %.3f m on the axis\n", seed,
        cone, axis);
    EXPECT_LT(cone, 0.08) << "seed " << seed << "; on the axis: " << axis;
    EXPECT_GT(axis, 0.12) << "seed " << seed << ": the axis model should slide towards the wall";
  }
}

TEST(ParticleFilter, SameSeedSameEstimates) {
  const OccupancyMap map = Corridor();
  auto estimate = [&](std::uint32_t seed) {
    ParticleFilterOptions options;
    options.seed = seed;
    ParticleFilter filter(map, options);
    filter.Initialize({2.0, 0.9, 0.0}, Eigen::Vector3d(0.3, 0.2, 0.1));
    std::mt19937 rng(5);
    filter.Predict({0, 0, 0}, {0.1, 0.0, 0.02});
    filter.Update(Sense(map, {}, {2.1, 0.9, 0.02}, &rng));
    return filter.Estimate().pose;
  };
  const Pose2 a = estimate(4), b = estimate(4), c = estimate(5);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.yaw, b.yaw);
  EXPECT_NE(a.x, c.x);
}

TEST(ParticleFilter, SkipsUpdatesWithoutMotion) {
  const OccupancyMap map = Corridor();
  ParticleFilter filter(map, ParticleFilterOptions{});
  filter.Initialize({2.0, 0.9, 0.0}, Eigen::Vector3d(0.2, 0.2, 0.1));
  std::mt19937 rng(1);
  const RangeReadings r = Sense(map, {}, {2.0, 0.9, 0.0}, &rng);
  const UpdateResult first = filter.Update(r);
  EXPECT_TRUE(first.applied);  // the first one always
  EXPECT_GT(first.laser_used, 0);
  EXPECT_LE(first.laser_used, ParticleFilterOptions{}.laser_beams);
  EXPECT_EQ(first.sonar_used, ParticleFilterOptions{}.sonar_beams);
  EXPECT_FALSE(filter.Update(r).applied);  // standing still
  EXPECT_TRUE(filter.Update(r, true).applied);
  filter.Predict({0, 0, 0}, {0.06, 0, 0});
  EXPECT_TRUE(filter.Update(r).applied);
}

// Nothing in range (an empty scan, no sonar echoes) is a reading too: it changes nothing and
// breaks nothing.
TEST(ParticleFilter, AnEmptyScanAndNoSonarLeaveTheEstimate) {
  const OccupancyMap map = Corridor();
  ParticleFilter filter(map, ParticleFilterOptions{});
  filter.Initialize({2.0, 0.9, 0.0}, Eigen::Vector3d(0.2, 0.2, 0.1));
  const PoseEstimate before = filter.Estimate();
  const UpdateResult empty = filter.Update(RangeReadings{}, true);
  EXPECT_EQ(empty.laser_used, 0);
  EXPECT_EQ(empty.sonar_used, 0);
  const PoseEstimate after = filter.Estimate();
  EXPECT_NEAR(after.pose.x, before.pose.x, 0.05);
  EXPECT_NEAR(after.pose.y, before.pose.y, 0.05);
  EXPECT_TRUE(std::isfinite(after.covariance(0, 0)));
  // Every sonar at its maximum range (no echo) is not a return either.
  std::vector<SonarReading> silent;
  for (int k = 0; k < 24; ++k) silent.push_back({k * M_PI / 12, 6.5});
  const UpdateResult quiet = filter.Update({}, silent, true);
  EXPECT_EQ(quiet.laser_used, 0);
  EXPECT_TRUE(std::isfinite(filter.Estimate().pose.x));
}

TEST(ParticleFilter, PredictFollowsOdometryAndSpreads) {
  const OccupancyMap map = Corridor();
  ParticleFilter filter(map, ParticleFilterOptions{});
  filter.Initialize({2.0, 0.9, M_PI / 2});
  // 1 m forward in odometry whose frame is rotated against the map: the particles move along
  // their own heading (+y), not odometry's +x.
  Pose2 odom{5.0, 5.0, 0.0};
  for (int k = 0; k < 20; ++k) {
    const Pose2 next = Compose(odom, {0.05, 0.0, 0.0});
    filter.Predict(odom, next);
    odom = next;
  }
  const PoseEstimate e = filter.Estimate();
  EXPECT_NEAR(e.pose.x, 2.0, 0.03);
  EXPECT_NEAR(e.pose.y, 1.9, 0.03);
  EXPECT_NEAR(e.pose.yaw, M_PI / 2, 0.03);
  EXPECT_GT(e.covariance(1, 1), 0.0005);  // spread along the motion
  // Backing up 0.5 m is a negative translation, not a half turn and back.
  const Pose2 back = Compose(odom, {-0.5, 0.0, 0.0});
  filter.Predict(odom, back);
  const PoseEstimate b = filter.Estimate();
  EXPECT_NEAR(b.pose.y, 1.4, 0.05);
  EXPECT_NEAR(b.pose.yaw, M_PI / 2, 0.05);
}

TEST(ParticleFilter, EstimateUsesTheCircularMeanOfYaw) {
  const OccupancyMap map = Corridor();
  ParticleFilterOptions options;
  options.particles = 2000;
  ParticleFilter filter(map, options);
  // Around yaw = pi: half the particles have yaw near +pi, half near -pi.
  filter.Initialize({2.0, 0.9, M_PI}, Eigen::Vector3d(0.0, 0.0, 0.1));
  const PoseEstimate e = filter.Estimate();
  EXPECT_NEAR(std::abs(e.pose.yaw), M_PI, 0.02);
  EXPECT_NEAR(std::sqrt(e.covariance(2, 2)), 0.1, 0.01);
}

TEST(ParticleFilter, LikelihoodFieldIsTheDistanceToTheNearestWall) {
  const OccupancyMap map = Corridor();
  ParticleFilter filter(map, ParticleFilterOptions{});
  // Mid-corridor, away from recesses: 0.9 m to either wall's cell centres (+/- half a cell).
  EXPECT_NEAR(filter.FieldDistance({1.5, 0.9}), 0.9 + 0.5 * kRes, kRes);
  EXPECT_NEAR(filter.FieldDistance({1.5, 0.3}), 0.3 + 0.5 * kRes, kRes);
  // Inside the (thick) wall: the distance to its surface, the cells just below y = 0.
  EXPECT_EQ(filter.FieldDistance({1.5, -0.02}), 0.0);
  // (-0.29 is in the cell centred at -0.275: 0.25 m below the surface cells' centres.)
  EXPECT_NEAR(filter.FieldDistance({1.5, -0.29}), 0.25, 1e-4);
  EXPECT_EQ(filter.FieldDistance({100.0, 0.0}), ParticleFilterOptions{}.max_field_distance_m);
}

TEST(ParticleFilterOptions, UnknownKeyAndBadValueAreErrors) {
  auto unknown = OptionReader::FromString("particle: 100\n", "particle_filter");
  EXPECT_THROW(ParticleFilterOptions::Load(unknown), OptionError);
  auto bad = OptionReader::FromString("laser_sigma_m: 0\n", "particle_filter");
  EXPECT_THROW(ParticleFilterOptions::Load(bad), OptionError);
  auto good = OptionReader::FromString("particles: 100\nseed: 3\n", "particle_filter");
  const ParticleFilterOptions o = ParticleFilterOptions::Load(good);
  EXPECT_EQ(o.particles, 100);
  EXPECT_EQ(o.seed, 3u);
}

}  // namespace
}  // namespace stand_in_line::navigation
