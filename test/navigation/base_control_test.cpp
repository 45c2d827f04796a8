#include "stand_in_line/navigation/base_control.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace stand_in_line::navigation {
namespace {

constexpr double kRadius = 0.305;      // [m] the robot (paper §4: 24-inch base)
constexpr double kPersonRadius = 0.2;  // [m] a person's body seen at leg/hip height, generous
constexpr double kAccel = 0.5;         // [m/s^2] the base's ramp (sim::BaseMotionOptions)
constexpr double kControlDt = 0.1;     // [s] 10 Hz control
constexpr double kPhysicsDt = 0.01;    // [s]

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};

// Range from `from` along unit `dir` to the nearest circle, or max_range.
double Cast(const std::vector<Circle>& people, const Eigen::Vector2d& from,
            const Eigen::Vector2d& dir, double max_range) {
  double range = max_range;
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

// Xavier's laser strip (at (0.3, 0), 61 beams over 30 deg, 4 m) and sonar ring (24 on the rim,
// 30 deg cones of 5 rays, 6.5 m, range from the base_link origin), noise-free, seeing only people.
RangeReadings Sense(const std::vector<Circle>& people, const Pose2& pose) {
  RangeReadings r;
  const Eigen::Vector2d laser_local(0.3, 0.0);
  const Eigen::Vector2d laser = TransformPoint(pose, laser_local);
  for (int b = 0; b < 61; ++b) {
    const double a = -M_PI / 12 + b * (M_PI / 6) / 60;
    const double range = Cast(people, laser, {std::cos(pose.yaw + a), std::sin(pose.yaw + a)}, 4.0);
    if (range < 4.0)
      r.laser.emplace_back(laser_local + range * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  for (int k = 0; k < 24; ++k) {
    const double bearing = WrapAngle(k * M_PI / 12);
    const Eigen::Vector2d mount =
        TransformPoint(pose, kRadius * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)));
    double nearest = 6.5;
    for (int ray = -2; ray <= 2; ++ray) {
      const double a = pose.yaw + bearing + ray * (M_PI / 24);
      nearest = std::min(nearest, Cast(people, mount, {std::cos(a), std::sin(a)}, 6.5));
    }
    r.sonar.push_back({bearing, nearest >= 6.5 ? 6.5 : nearest + kRadius});
  }
  return r;
}

// Gap [m] between the robot's rim and the nearest person's body.
double Gap(const std::vector<Circle>& people, const Pose2& pose) {
  double gap = std::numeric_limits<double>::infinity();
  for (const Circle& c : people) {
    gap = std::min(gap, (c.centre - Xy(pose)).norm() - c.radius - kRadius);
  }
  return gap;
}

// A base that ramps its velocity towards the command at kAccel and follows exact arcs.
struct Kinematics {
  Pose2 pose;
  double v = 0, w = 0;
  void Step(const Velocity& command, double dt) {
    const double dv = std::clamp(command.v - v, -kAccel * dt, kAccel * dt);
    v += dv;
    w = command.w;
    pose = Compose(pose, std::abs(w) < 1e-9 ? Pose2{v * dt, 0, 0}
                                            : Pose2{v / w * std::sin(w * dt),
                                                    v / w * (1 - std::cos(w * dt)), w * dt});
  }
};

struct Trace {
  double min_gap = std::numeric_limits<double>::infinity();
  double final_gap = 0;
  double final_v = 0;
  double min_v_after_start = 1e9;  // slowest speed once at full speed
  Pose2 final_pose;
};

// [m] from a point to the nearest of `walls`' surfaces: the map's walls as the circles that
// draw them.
double WallClearance(const std::vector<Circle>& walls, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Circle& c : walls) d = std::min(d, std::max(0.0, (p - c.centre).norm() - c.radius));
  return d;
}

// The robot is commanded full speed straight ahead for `duration`; `people(t)` says where the
// people are at time t. Readings are taken at each 10 Hz control step from the world 50 ms earlier
// (sensor latency).
// `walls`: the map base control is given (circles of the world that are the map's), if any.
template <typename People>
Trace Drive(BaseControl* control, People people_at, double duration, Velocity command = {0.2, 0},
            const std::vector<Circle>* walls = nullptr) {
  Kinematics base;
  Trace trace;
  std::vector<std::pair<double, Pose2>> history;
  Velocity out;
  for (double t = 0; t < duration; t += kControlDt) {
    const double sensed_at = std::max(0.0, t - 0.05);
    Pose2 sensed_pose = base.pose;
    for (const auto& [time, pose] : history) {
      if (time <= sensed_at + 1e-9) sensed_pose = pose;
    }
    const RangeReadings r = Sense(people_at(sensed_at), sensed_pose);
    BaseControl::MapClearance map;
    if (walls) {
      map = [&](const Eigen::Vector2d& p) {
        return WallClearance(*walls, TransformPoint(sensed_pose, p));
      };
    }
    out = control->Step(t, command, r, sensed_at, false, map).velocity;
    for (double s = 0; s < kControlDt - 1e-9; s += kPhysicsDt) {
      base.Step(out, kPhysicsDt);
      history.emplace_back(t + s + kPhysicsDt, base.pose);
      trace.min_gap = std::min(trace.min_gap, Gap(people_at(t + s), base.pose));
    }
    if (t > 1.0) trace.min_v_after_start = std::min(trace.min_v_after_start, base.v);
  }
  trace.final_gap = Gap(people_at(duration), base.pose);
  trace.final_v = base.v;
  trace.final_pose = base.pose;
  return trace;
}

TEST(BaseControl, StopsShortOfAPersonSteppingInFrontAtFullSpeed) {
  // At t = 1.5 s (full speed since 0.4 s) a person appears straight ahead, `gap` from the rim.
  // Stopping from 0.2 m/s takes 0.2 * 0.15 s of latency + 0.04 m of braking = 0.07 m.
  for (double gap : {0.12, 0.2, 0.3, 0.5, 0.8, 1.5}) {
    BaseControl control{BaseControlOptions{}};
    const double appear_at = 1.5;
    const double x = 0.2 * appear_at - 0.5 * 0.2 * 0.4 + kRadius + gap + kPersonRadius;
    auto people = [&](double t) {
      return t < appear_at ? std::vector<Circle>{} : std::vector<Circle>{{{x, 0.0}, kPersonRadius}};
    };
    const Trace trace = Drive(&control, people, 20.0);
    EXPECT_GT(trace.min_gap, 0.02) << "person stepping in " << gap << " m ahead";
    EXPECT_NEAR(trace.final_v, 0.0, 1e-9) << gap;
    // It stopped where it should, not far away: within a few cm of clearance + margin (0.1 m)
    // unless it appeared closer than that.
    if (gap > 0.2) {
      EXPECT_LT(trace.final_gap, 0.2) << gap;
      EXPECT_GT(trace.final_gap, 0.08) << gap;
    }
  }
}

TEST(BaseControl, StopsForAPersonWalkingAcrossIntoThePath) {
  // A person walks across at 1 m/s from 1.5 m to the left and stops on the path 0.6 m ahead of
  // where the rim will be.
  BaseControl control{BaseControlOptions{}};
  auto people = [](double t) {
    const double y = std::max(0.0, 1.5 - 1.0 * std::max(0.0, t - 1.0));
    return std::vector<Circle>{{{0.2 * 2.5 + kRadius + 0.6 + kPersonRadius, y}, kPersonRadius}};
  };
  const Trace trace = Drive(&control, people, 10.0);
  EXPECT_GT(trace.min_gap, 0.05);
  EXPECT_NEAR(trace.final_v, 0.0, 1e-9);
}

TEST(BaseControl, PassesBesideAPersonAtFullSpeed) {
  // A person 15 cm beside the swept corridor: no slowing down at all.
  BaseControl control{BaseControlOptions{}};
  auto people = [](double) {
    return std::vector<Circle>{{{2.0, kRadius + 0.15 + kPersonRadius}, kPersonRadius}};
  };
  const Trace trace = Drive(&control, people, 15.0);
  EXPECT_GT(trace.min_v_after_start, 0.2 - 1e-9);
  EXPECT_GT(trace.min_gap, 0.14);
}

// A 0.9 m doorway (the generated sites' narrowest) 1 m ahead, its jambs 0.145 m from the rim: with
// the 0.15 m clearance config/navigation.yaml keeps from people, the sonar cones' spread shuts
// it; told the map, base control keeps the walls' 5 cm from the jambs and drives through. Two
// people standing as close, on open floor the map does not explain, still shut it.
TEST(BaseControl, DrivesThroughANarrowDoorwayItsMapExplains) {
  std::vector<Circle> wall;  // the jambs (x in [1.0, 1.3]) and the wall's faces, from 5 cm discs
  for (double x = 1.0; x <= 1.3 + 1e-9; x += 0.05) {
    for (double side : {-1.0, 1.0}) wall.push_back({{x, side * 0.5}, 0.05});
  }
  for (double y = 0.55; y <= 2.0 + 1e-9; y += 0.05) {
    for (double side : {-1.0, 1.0}) wall.push_back({{1.0, side * y}, 0.05});
  }
  BaseControlOptions options;
  options.clearance_m = 0.15;
  const auto world = [&](double) { return wall; };
  BaseControl blind(options);
  const Trace shut = Drive(&blind, world, 20.0);
  EXPECT_LT(shut.final_pose.x, 1.0) << "the doorway is open without the map: not tested";
  BaseControl told(options);
  const Trace through = Drive(&told, world, 20.0, {0.2, 0.0}, &wall);
  EXPECT_GT(through.final_pose.x, 2.5);
  EXPECT_GT(through.min_gap, 0.1);  // 0.145 m to the jambs' discs
  // People are not the map's: the same gap between two of them stays shut.
  const std::vector<Circle> pair = {{{1.15, 0.45 + kPersonRadius}, kPersonRadius},
                                    {{1.15, -0.45 - kPersonRadius}, kPersonRadius}};
  const std::vector<Circle> open_floor;  // the map: nothing there
  BaseControl among(options);
  const Trace people = Drive(
      &among, [&](double) { return pair; }, 20.0, {0.2, 0.0}, &open_floor);
  EXPECT_LT(people.final_pose.x, 1.15);  // never level with them
  EXPECT_GT(people.min_gap, 0.1);
}

TEST(BaseControl, ClipsOverLimitCommands) {
  BaseControl control{BaseControlOptions{}};
  const RangeReadings nothing = Sense({}, {});
  BaseControlOutput out = control.Step(0.0, {0.5, 2.0}, nothing, 0.0, false);
  EXPECT_TRUE(out.clipped);
  EXPECT_DOUBLE_EQ(out.velocity.v, 0.2);  // paper §5: 20 cm/s
  EXPECT_DOUBLE_EQ(out.velocity.w, 0.8);
  out = control.Step(0.1, {-0.5, -2.0}, nothing, 0.1, false);
  EXPECT_DOUBLE_EQ(out.velocity.v, -0.2);
  EXPECT_DOUBLE_EQ(out.velocity.w, -0.8);
  out = control.Step(0.2, {0.1, 0.3}, nothing, 0.2, false);
  EXPECT_FALSE(out.clipped);
  EXPECT_FALSE(out.slowed);
  EXPECT_DOUBLE_EQ(out.velocity.v, 0.1);
  EXPECT_DOUBLE_EQ(out.velocity.w, 0.3);
  out = control.Step(0.3, {std::nan(""), 0.3}, nothing, 0.3, false);
  EXPECT_TRUE(out.clipped);
  EXPECT_EQ(out.velocity.v, 0.0);
}

TEST(BaseControl, StopsOnBumpAndHolds) {
  BaseControlOptions options;
  BaseControl control(options);
  const RangeReadings nothing = Sense({}, {});
  BaseControlOutput out = control.Step(1.0, {0.2, 0.5}, nothing, 1.0, true);
  EXPECT_TRUE(out.bumped);
  EXPECT_EQ(out.velocity.v, 0.0);
  EXPECT_EQ(out.velocity.w, 0.0);
  // Still held just before bump_hold_s has passed since the contact cleared ...
  out = control.Step(1.0 + options.bump_hold_s - 0.05, {0.2, 0.5}, nothing, 1.9, false);
  EXPECT_TRUE(out.bumped);
  EXPECT_EQ(out.velocity.v, 0.0);
  // ... and free after.
  out = control.Step(1.0 + options.bump_hold_s + 0.05, {0.2, 0.5}, nothing, 2.0, false);
  EXPECT_FALSE(out.bumped);
  EXPECT_DOUBLE_EQ(out.velocity.v, 0.2);
}

TEST(BaseControl, TurnsInPlaceAndBacksAwayFromSomethingClose) {
  BaseControl control{BaseControlOptions{}};
  // A person 5 cm in front of the rim.
  const std::vector<Circle> front = {{{kRadius + 0.05 + kPersonRadius, 0.0}, kPersonRadius}};
  const RangeReadings r = Sense(front, {});
  BaseControlOutput out = control.Step(0.0, {0.1, 0.0}, r, 0.0, false);
  EXPECT_TRUE(out.blocked);
  EXPECT_EQ(out.velocity.v, 0.0);
  EXPECT_NEAR(out.nearest_m, 0.05, 0.01);
  out = control.Step(0.1, {0.0, 0.5}, r, 0.1, false);  // turning in place sweeps nothing
  EXPECT_FALSE(out.blocked);
  EXPECT_DOUBLE_EQ(out.velocity.w, 0.5);
  out = control.Step(0.2, {-0.1, 0.0}, r, 0.2, false);  // backing away: nothing behind
  EXPECT_FALSE(out.blocked);
  EXPECT_DOUBLE_EQ(out.velocity.v, -0.1);
  // With someone 8 cm behind as well, backing up is refused too.
  std::vector<Circle> both = front;
  both.push_back({{-(kRadius + 0.08 + kPersonRadius), 0.0}, kPersonRadius});
  out = control.Step(0.3, {-0.1, 0.0}, Sense(both, {}), 0.3, false);
  EXPECT_TRUE(out.blocked);
  EXPECT_EQ(out.velocity.v, 0.0);
}

TEST(BaseControl, SweepsTheCommandedArc) {
  // Something ahead-left at (0.4, 0.42): clear of a straight run (0.42 > 0.305 + 0.05), 0.08 m
  // from the centre line of a left turn of radius 0.5 m.
  BaseControl control{BaseControlOptions{}};
  RangeReadings r;
  r.laser = {{0.4, 0.42}};
  const BaseControlOutput straight = control.Step(0.0, {0.2, 0.0}, r, 0.0, false);
  EXPECT_FALSE(straight.slowed);
  EXPECT_DOUBLE_EQ(straight.velocity.v, 0.2);
  const BaseControlOutput left = control.Step(0.1, {0.2, 0.4}, r, 0.1, false);  // R = 0.5 m
  EXPECT_TRUE(left.slowed);
  EXPECT_LT(left.velocity.v, 0.2);
  const BaseControlOutput right = control.Step(0.2, {0.2, -0.4}, r, 0.2, false);
  EXPECT_FALSE(right.slowed);
}

TEST(BaseControl, StaleReadingsAllowNoTranslation) {
  BaseControlOptions options;
  BaseControl control(options);
  const RangeReadings nothing = Sense({}, {});
  const BaseControlOutput out =
      control.Step(10.0, {0.2, 0.3}, nothing, 10.0 - options.readings_timeout_s - 0.1, false);
  EXPECT_TRUE(out.stale);
  EXPECT_EQ(out.velocity.v, 0.0);
  EXPECT_DOUBLE_EQ(out.velocity.w, 0.3);
}

// Fresh readings with nothing in them (an empty scan, no sonar echo) are open space, not stale.
TEST(BaseControl, FreshEmptyReadingsAreOpenSpace) {
  BaseControl control{BaseControlOptions{}};
  const BaseControlOutput out = control.Step(1.0, {0.2, 0.0}, RangeReadings{}, 1.0, false);
  EXPECT_FALSE(out.stale);
  EXPECT_FALSE(out.slowed);
  EXPECT_DOUBLE_EQ(out.velocity.v, 0.2);
  EXPECT_TRUE(std::isinf(out.nearest_m));
}

TEST(BaseControl, StoppingDistanceAndSpeedAreInverse) {
  BaseControl control{BaseControlOptions{}};
  // 0.2 m/s: 0.2 * 0.2 s reaction + 0.04 / (2 * 0.5) braking = 0.08 m.
  EXPECT_NEAR(control.StoppingDistance(0.2), 0.08, 1e-12);
  for (double v : {0.0, 0.05, 0.1, 0.2}) {
    EXPECT_NEAR(control.StoppableSpeed(control.StoppingDistance(v)), v, 1e-12);
  }
  EXPECT_EQ(control.StoppableSpeed(-0.1), 0.0);
}

TEST(BaseControlOptions, UnknownKeyAndBadValueAreErrors) {
  auto unknown = OptionReader::FromString("max_speed: 0.3\n", "base_control");
  EXPECT_THROW(BaseControlOptions::Load(unknown), OptionError);
  auto bad = OptionReader::FromString("decel_v: 0\n", "base_control");
  EXPECT_THROW(BaseControlOptions::Load(bad), OptionError);
}

}  // namespace
}  // namespace stand_in_line::navigation
