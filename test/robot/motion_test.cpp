// The motion layer (robot/motion.h): velocities pass, short goals are driven directly, legs are
// planned and followed, and a leg's goal that moves by more than 5 cm or 0.05 rad is a new leg.

#include "stand_in_line/robot/motion.h"

#include <string>

#include <gtest/gtest.h>

namespace stand_in_line::robot {
namespace {

const std::string kSource = SIL_SOURCE_DIR;

Motion MakeMotion() {
  static const navigation::OccupancyMap map =
      navigation::OccupancyMap::Load(kSource + "/data/maps/foyer.yaml");
  return Motion(map, navigation::NavigationOptions{}, navigation::GoToGoalOptions{});
}

TEST(Motion, GoalMovedBeyondFiveCentimetresOrTheTurnTolerance) {
  const Pose2 g{30.0, 6.0, 0.0};
  EXPECT_TRUE(GoalMoved(std::nullopt, g));
  EXPECT_FALSE(GoalMoved(g, Pose2{30.04, 6.0, 0.0}));
  EXPECT_TRUE(GoalMoved(g, Pose2{30.06, 6.0, 0.0}));
  EXPECT_FALSE(GoalMoved(g, Pose2{30.0, 6.0, 0.04}));
  EXPECT_TRUE(GoalMoved(g, Pose2{30.0, 6.0, 0.06}));
  EXPECT_FALSE(GoalMoved(Pose2{0, 0, M_PI - 0.01}, Pose2{0, 0, -M_PI + 0.01}));  // wraps
}

TEST(Motion, AVelocityPassesAndAShortGoalIsDrivenDirectly) {
  Motion m = MakeMotion();
  const Pose2 pose{31.0, 6.2, 0.0};
  MotionOutput out = m.Step(0.0, pose, {}, false, {std::nullopt, Velocity{0.1, -0.2}, false});
  EXPECT_DOUBLE_EQ(out.velocity.v, 0.1);
  EXPECT_DOUBLE_EQ(out.velocity.w, -0.2);
  out = m.Step(0.1, pose, {}, false, {Pose2{32.0, 6.2, 0.0}, std::nullopt, false});
  EXPECT_GT(out.velocity.v, 0.0);  // straight ahead
  EXPECT_FALSE(out.arrived);
  EXPECT_TRUE(out.log.empty());
  out = m.Step(0.2, pose, {}, false, {pose, std::nullopt, false});
  EXPECT_TRUE(out.arrived);
  EXPECT_FALSE(m.Leg().has_value());
}

TEST(Motion, ALegIsPlannedOnceAndDroppedWhenTheRequestIsNoLeg) {
  Motion m = MakeMotion();
  const Pose2 pose{31.0, 6.2, 0.0};
  const Pose2 goal{33.0, 6.2, 0.0};
  MotionOutput out = m.Step(0.0, pose, {}, false, {goal, std::nullopt, true});
  ASSERT_EQ(out.log.size(), 1u);
  EXPECT_EQ(out.log[0].rfind("navigation: planned 2.0 m to (33.00, 6.20)", 0), 0u) << out.log[0];
  EXPECT_GT(out.velocity.v + std::abs(out.velocity.w), 0.0);
  // The same goal, moved by 2 cm: no new plan.
  out = m.Step(0.1, pose, {}, false, {Pose2{33.02, 6.2, 0.0}, std::nullopt, true});
  EXPECT_TRUE(out.log.empty());
  ASSERT_TRUE(m.Leg().has_value());
  EXPECT_DOUBLE_EQ(m.Leg()->x, 33.0);
  // Moved by 30 cm: planned anew.
  out = m.Step(0.2, pose, {}, false, {Pose2{33.3, 6.2, 0.0}, std::nullopt, true});
  ASSERT_EQ(out.log.size(), 1u);
  // A short goal next: the leg is cancelled.
  m.Step(0.3, pose, {}, false, {goal, std::nullopt, false});
  EXPECT_FALSE(m.Leg().has_value());
  EXPECT_EQ(m.navigator().State(), navigation::NavState::kIdle);
}

TEST(Motion, ALegIntoAWallFailsAndSaysSoOnce) {
  Motion m = MakeMotion();
  const Pose2 pose{31.0, 6.2, 0.0};
  MotionOutput out = m.Step(0.0, pose, {}, false, {Pose2{0.0, 0.0, 0.0}, std::nullopt, true});
  EXPECT_TRUE(m.LegFailed());
  int failures = 0;
  for (const std::string& line : out.log) failures += line.rfind("navigation: failed", 0) == 0;
  out = m.Step(0.1, pose, {}, false, {Pose2{0.0, 0.0, 0.0}, std::nullopt, true});
  for (const std::string& line : out.log) failures += line.rfind("navigation: failed", 0) == 0;
  EXPECT_EQ(failures, 1);
  EXPECT_DOUBLE_EQ(out.velocity.v, 0.0);
}

// The router on the foyer map (data/maps/README.md): the foyer [14, 38] x [0, 7] with a pillar at
// [19.7, 20.3] x [3.2, 3.8]; the corridor turn and the foyer doorway at x 28.4-29.8, y = 7.0-7.2.
ShortGoalRouter MakeRouter() {
  static const navigation::OccupancyMap map =
      navigation::OccupancyMap::Load(kSource + "/data/maps/foyer.yaml");
  return ShortGoalRouter(map, 0.305, 1.5, 0.3);
}

TEST(ShortGoalRouter, NearAndClearIsDirectFarOrBehindAnObstacleIsPlanned) {
  ShortGoalRouter r = MakeRouter();
  // 1 m across open floor: direct.
  EXPECT_FALSE(r.Planned({30.0, 4.0, 0.0}, {31.0, 4.0, 0.0}, false, false));
  // 5 m across open floor: planned.
  EXPECT_TRUE(r.Planned({24.0, 4.0, 0.0}, {29.0, 4.0, 0.0}, false, false));
  // 1.2 m, but through the pillar: planned.
  EXPECT_TRUE(r.Planned({19.4, 3.5, 0.0}, {20.6, 3.5, 0.0}, false, false));
  EXPECT_FALSE(r.StraightClear({19.4, 3.5, 0.0}, {20.6, 3.5, 0.0}));
  EXPECT_TRUE(r.StraightClear({19.4, 2.5, 0.0}, {20.6, 2.5, 0.0}));
  // From the corridor through the doorway's wall beside it, 1.2 m: planned.
  EXPECT_TRUE(r.Planned({28.0, 7.6, 0.0}, {28.0, 6.4, 0.0}, false, false));
}

TEST(ShortGoalRouter, APlannedGoalIsHandedOverForGoodOnArrivalFailureOrNearness) {
  ShortGoalRouter r = MakeRouter();
  const Pose2 goal{29.0, 4.0, 0.0};
  ASSERT_TRUE(r.Planned({24.0, 4.0, 0.0}, goal, false, false));
  EXPECT_TRUE(r.Planned({26.0, 4.0, 0.0}, goal, false, false));   // on its way: still a leg
  EXPECT_FALSE(r.Planned({26.5, 4.0, 0.0}, goal, true, false));   // the leg arrived
  EXPECT_FALSE(r.Planned({24.0, 4.0, 0.0}, goal, false, false));  // the same goal stays direct
  // A new goal (moved by more than 5 cm) is decided anew; the leg failing hands it over.
  const Pose2 other{29.0, 5.0, 0.0};
  ASSERT_TRUE(r.Planned({24.0, 4.0, 0.0}, other, false, false));
  EXPECT_FALSE(r.Planned({25.0, 4.0, 0.0}, other, false, true));
  // Within the hand-over distance of a new goal: direct from the start.
  ShortGoalRouter q = MakeRouter();
  ASSERT_TRUE(q.Planned({24.0, 4.0, 0.0}, goal, false, false));
  EXPECT_FALSE(q.Planned({28.75, 4.0, 0.0}, goal, false, false));
}

}  // namespace
}  // namespace stand_in_line::robot
