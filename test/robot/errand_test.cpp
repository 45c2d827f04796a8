// The errand (robot/errand.h): the behaviour's output as one decision — its state's full name,
// whether the robot stands in line and where, a leg or a short goal, the camera it needs, and
// no people handed to the errand while it is away from the line.

#include "stand_in_line/robot/errand.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace stand_in_line::robot {
namespace {

const std::string kSource = SIL_SOURCE_DIR;

const RobotConfig& Config() {
  static const RobotConfig config = RobotConfig::Load(kSource);
  return config;
}

behavior::StandInLineTask Kiosk() {
  behavior::StandInLineTask task;
  behavior::ServicePoint sp;
  sp.point = {34.9, 4.5};
  sp.direction = M_PI;
  sp.side = 1;
  task.services.push_back(sp);
  return task;
}

ErrandInput At(double t, const Pose2& robot) {
  ErrandInput in;
  in.sensing.time = t;
  in.sensing.robot = robot;
  return in;
}

TEST(Errand, TheLineTaskIsAlwaysAtTheLineAndLooksThroughTheStereoPair) {
  Errand errand(Errand::Kind::kLine, Config(), Kiosk());
  EXPECT_TRUE(errand.AtLine());
  EXPECT_EQ(errand.Camera(), behavior::CoffeeCamera::kStereo);
  const ErrandDecision d = errand.Step(At(0.0, {31.0, 6.2, 0.0}));
  EXPECT_EQ(d.state, "approach");
  ASSERT_TRUE(d.goal.has_value());  // the view pose, a short goal
  EXPECT_FALSE(d.leg);
  EXPECT_FALSE(d.in_line);
  EXPECT_EQ(d.place, -1);
  ASSERT_TRUE(d.line_state.has_value());
  EXPECT_EQ(*d.line_state, behavior::LineState::kApproach);
  EXPECT_FALSE(d.coffee_state.has_value());
  EXPECT_EQ(d.table_step, 0);
}

// With the site's map, a far view pose is a planned leg, a near one with a clear way is not;
// localization runs during a far approach and holds near the line.
TEST(Errand, WithTheMapAFarApproachIsPlannedAndLocalizes) {
  static const navigation::OccupancyMap map =
      navigation::OccupancyMap::Load(kSource + "/data/maps/foyer.yaml");
  {
    Errand errand(Errand::Kind::kLine, Config(), Kiosk(), &map);
    const Pose2 far{20.0, 2.0, 0.0};  // 15 m west of the kiosk, past the pillar
    const ErrandDecision d = errand.Step(At(0.0, far));
    ASSERT_EQ(d.state, "approach");
    EXPECT_TRUE(d.leg);
    EXPECT_FALSE(errand.HoldsLocalization(far));
    EXPECT_FALSE(errand.HoldsLocalization({31.0, 4.5, 0.0}));  // the whole approach localizes
  }
  {
    RobotConfig near_hold = Config();
    near_hold.loop.localize_beyond_m = 4.5;
    Errand errand(Errand::Kind::kLine, near_hold, Kiosk(), &map);
    ASSERT_EQ(errand.Step(At(0.0, {20.0, 2.0, 0.0})).state, "approach");
    EXPECT_FALSE(errand.HoldsLocalization({20.0, 2.0, 0.0}));
    EXPECT_TRUE(errand.HoldsLocalization({31.0, 4.5, 0.0}));  // 3.9 m from the kiosk
  }
  {
    // Starting next to its view pose with a clear way: driven directly (the view pose is the
    // same from anywhere on the robot's side of the line).
    Errand probe(Errand::Kind::kLine, Config(), Kiosk(), &map);
    const ErrandDecision first = probe.Step(At(0.0, {31.0, 6.2, 0.0}));
    ASSERT_TRUE(first.goal.has_value());
    Errand errand(Errand::Kind::kLine, Config(), Kiosk(), &map);
    const Pose2 near{first.goal->x - 0.8, first.goal->y + 0.3, 0.0};
    const ErrandDecision d = errand.Step(At(0.0, near));
    ASSERT_TRUE(d.goal.has_value());
    EXPECT_LT(std::hypot(d.goal->x - first.goal->x, d.goal->y - first.goal->y), 0.05);
    EXPECT_FALSE(d.leg);
  }
  // Without the map (the paper's Xavier, or a node without ~site) nothing is planned.
  Errand bare(Errand::Kind::kLine, Config(), Kiosk());
  EXPECT_FALSE(bare.Step(At(0.0, {20.0, 2.0, 0.0})).leg);
}

// Taking the head stays a direct goal even from beyond direct_goal_max_m: its goal, the point of
// service, is where a person may step at any moment.
TEST(Errand, TakingTheHeadIsNeverALeg) {
  static const navigation::OccupancyMap map =
      navigation::OccupancyMap::Load(kSource + "/data/maps/foyer.yaml");
  Errand errand(Errand::Kind::kLine, Config(), Kiosk(), &map);
  ErrandDecision d = errand.Step(At(0.0, {31.0, 6.2, 0.0}));
  ASSERT_EQ(d.state, "approach");
  ASSERT_TRUE(d.goal.has_value());
  const Pose2 view = *d.goal;
  double t = 0;
  for (int i = 0; i < 600 && d.state != "take_head"; ++i) {
    t += 0.1;
    ErrandInput in = At(t, view);
    in.sensing.fresh_detection = true;  // nobody seen at the point of service
    in.sensing.detection_time = t;
    d = errand.Step(in);
  }
  ASSERT_EQ(d.state, "take_head");
  // 3 m from the point of service, a leg had the goal been routed (farther than 1.5 m).
  const Pose2 away{view.x - 3.0, view.y, view.yaw};
  ASSERT_GT(std::hypot(34.9 - away.x, 4.5 - away.y), Config().loop.direct_goal_max_m);
  d = errand.Step(At(t + 0.1, away));
  ASSERT_EQ(d.state, "take_head");
  ASSERT_TRUE(d.goal.has_value());
  EXPECT_FALSE(d.leg);
}

// The approach's time-out grows with the distance to its view pose (config/behavior.yaml:
// approach_s 120 + approach_s_per_m 10).
TEST(Errand, AFarApproachHasTimeForItsDistance) {
  Errand errand(Errand::Kind::kLine, Config(), Kiosk());
  const Pose2 far{10.0, 4.5, 0.0};  // ~25 m from the view pose beside the kiosk
  ErrandDecision d = errand.Step(At(0.0, far));
  ASSERT_EQ(d.state, "approach");
  d = errand.Step(At(300.0, far));  // past 120 s, within 120 + 10 x 25
  EXPECT_FALSE(d.failed) << d.reason;
  d = errand.Step(At(400.0, far));
  EXPECT_TRUE(d.failed);
  EXPECT_NE(d.reason.find("approach: time-out after 3"), std::string::npos) << d.reason;
}

TEST(Errand, TheCoffeeErrandNavigatesALegAwayFromTheLineAndSeesNobodyThere) {
  Errand errand(Errand::Kind::kCoffee, Config(), Kiosk());
  EXPECT_FALSE(errand.AtLine());  // waiting for the order
  EXPECT_EQ(errand.Camera(), behavior::CoffeeCamera::kNone);
  ErrandInput in = At(0.0, {4.0, 16.5, 0.0});
  in.order = behavior::Order{{4.0, 16.5, 0.0}, "coffee"};
  ErrandDecision d = errand.Step(in);
  EXPECT_EQ(d.state, "navigate_to_counter");
  EXPECT_EQ(d.table_step, 2);
  // People reported on the leg are not the errand's business: it navigates the leg.
  in = At(0.1, {4.0, 16.5, 0.0});
  perception::DetectedPerson p;
  p.x = 5.0;
  p.y = 16.5;
  in.sensing.people = {p};
  in.sensing.fresh_detection = true;
  d = errand.Step(in);
  EXPECT_EQ(d.state, "navigate_to_counter");
  ASSERT_TRUE(d.goal.has_value());
  EXPECT_TRUE(d.leg);
  EXPECT_TRUE(errand.Line().line().empty());
  // Arrived at the view pose: standing in line, with the line's state in the name.
  in = At(0.2, *d.goal);
  in.navigation_arrived = true;
  d = errand.Step(in);
  EXPECT_EQ(d.state.rfind("stand_in_line", 0), 0u) << d.state;
  EXPECT_TRUE(errand.AtLine());
  EXPECT_EQ(errand.Camera(), behavior::CoffeeCamera::kStereo);
  d = errand.Step(At(0.3, in.sensing.robot));
  EXPECT_EQ(d.state.rfind("stand_in_line/", 0), 0u) << d.state;
  ASSERT_TRUE(d.line_state.has_value());
  EXPECT_FALSE(d.leg);
  EXPECT_EQ(d.table_step, 3);
}

// Sensing lost (no robot pose): the robot stops, the errand names what is missing, and it ends
// failed after the loop's sensing_timeout_s instead of waiting for ever; a pose that returns in
// time resumes it where it was.
TEST(Errand, WithoutARobotPoseTheErrandStopsAndEndsAfterTheSensingTimeout) {
  const double timeout = Config().loop.sensing_timeout_s;
  Errand errand(Errand::Kind::kCoffee, Config(), Kiosk());
  ErrandInput in = At(0.0, {4.0, 16.5, 0.0});
  in.order = behavior::Order{{4.0, 16.5, 0.0}, "coffee"};
  ASSERT_EQ(errand.Step(in).state, "navigate_to_counter");
  // A short loss: stopped, not failed; the errand resumes.
  ErrandDecision d = errand.StepUnsensed(1.0, "no robot pose", "is navigation running?");
  EXPECT_FALSE(d.failed);
  ASSERT_TRUE(d.velocity.has_value());
  EXPECT_EQ(d.velocity->v, 0.0);
  EXPECT_EQ(d.state, "navigate_to_counter");
  EXPECT_EQ(d.why, "no robot pose");
  d = errand.Step(At(1.0 + 0.5 * timeout, {4.0, 16.5, 0.0}));
  EXPECT_EQ(d.state, "navigate_to_counter");
  EXPECT_FALSE(d.failed);
  // A long one ends it, naming the missing piece; it stays ended.
  const double lost = 2.0 + 0.5 * timeout;
  for (double t = lost; t < lost + timeout - 0.05; t += 0.1) {
    ASSERT_FALSE(errand.StepUnsensed(t, "no robot pose", "is navigation running?").failed) << t;
  }
  d = errand.StepUnsensed(lost + timeout, "no robot pose", "is navigation running?");
  EXPECT_TRUE(d.failed);
  EXPECT_EQ(d.reason, "no robot pose for " + std::to_string(static_cast<int>(timeout)) +
                          " s: is navigation running?");
  EXPECT_TRUE(errand.Step(At(lost + timeout + 1.0, {4.0, 16.5, 0.0})).failed);
}

// The behaviour's own time-outs run while sensing fails: a state whose time-out is shorter than
// the sensing time-out ends the line task with that state's time-out, naming the cause.
TEST(Errand, TheStatesTimeOutRunsWithoutSensing) {
  RobotConfig config = Config();
  config.loop.sensing_timeout_s = 1000.0;
  config.line.timeouts.approach_s = 3.0;
  config.line.timeouts.approach_s_per_m = 0.0;  // no time for the distance on top
  Errand errand(Errand::Kind::kLine, config, Kiosk());
  ASSERT_EQ(errand.Step(At(0.0, {31.0, 6.2, 0.0})).state, "approach");
  ErrandDecision d;
  for (double t = 0.1; t <= 3.0; t += 0.1) {
    d = errand.StepUnsensed(t, "no robot pose (map -> base_link)");
    ASSERT_FALSE(d.failed) << t;
  }
  d = errand.StepUnsensed(3.2, "no robot pose (map -> base_link)");
  EXPECT_TRUE(d.failed);
  EXPECT_NE(d.reason.find("approach: time-out after 3 s"), std::string::npos) << d.reason;
  EXPECT_NE(d.reason.find("no robot pose (map -> base_link)"), std::string::npos) << d.reason;
  // The coffee errand's inner line states too.
  RobotConfig coffee = Config();
  coffee.loop.sensing_timeout_s = 1000.0;
  coffee.coffee.timeouts.navigate_to_counter_s = 2.0;
  Errand errand2(Errand::Kind::kCoffee, coffee, Kiosk());
  ErrandInput in = At(0.0, {4.0, 16.5, 0.0});
  in.order = behavior::Order{{4.0, 16.5, 0.0}, "coffee"};
  errand2.Step(in);
  EXPECT_FALSE(errand2.StepUnsensed(1.9, "no robot pose").failed);
  d = errand2.StepUnsensed(2.1, "no robot pose");
  EXPECT_TRUE(d.failed);
  EXPECT_NE(d.reason.find("navigate_to_counter: time-out after 2 s (while: no robot pose)"),
            std::string::npos)
      << d.reason;
}

// The detections stop while the line behaviour looks (stereo_vision gone or restarting): the
// robot stops and the look's clock is held, so the look resumes when they come back and its
// time-out counts only the time it had them; away for the sensing time-out, they end the errand.
TEST(Errand, WithoutDetectionsTheLookWaitsWithItsClockHeld) {
  RobotConfig config = Config();
  config.loop.sensing_timeout_s = 30.0;
  const double look = config.line.timeouts.look_s;
  Errand errand(Errand::Kind::kLine, config, Kiosk());
  EXPECT_FALSE(errand.WaitsForDetection());  // one line: it starts approaching it
  const Pose2 view = errand.Line().ApproachPose();
  errand.Step(At(0.0, view));  // there: it looks from here on
  ASSERT_EQ(errand.Step(At(0.1, view)).state, "look");
  EXPECT_TRUE(errand.WaitsForDetection());
  ASSERT_EQ(errand.Step(At(1.0, view)).state, "look");
  // 4 * look_s without detections: stopped, waiting, not timed out.
  ErrandDecision d;
  for (double t = 1.1; t < 1.0 + 4 * look; t += 0.1) {
    d = errand.StepWithoutDetections(t, "no people message", "is stereo_vision running?");
    ASSERT_FALSE(d.failed) << t << ": " << d.reason;
  }
  ASSERT_TRUE(d.velocity.has_value());
  EXPECT_EQ(d.velocity->v, 0.0);
  EXPECT_EQ(d.state, "look");
  EXPECT_EQ(d.why, "no people message");
  // Back: the look goes on, with the time it had left (entered at 0 or 0.1, held from 1.1 to
  // t0).
  const double t0 = 1.0 + 4 * look;
  d = errand.Step(At(t0, view));
  EXPECT_EQ(d.state, "look");
  EXPECT_FALSE(d.failed) << d.reason;
  const double held = t0 - 1.1;
  EXPECT_FALSE(errand.Step(At(held + look - 0.3, view)).failed);
  d = errand.Step(At(held + look + 0.3, view));
  EXPECT_TRUE(d.failed);
  EXPECT_NE(d.reason.find("look: time-out after"), std::string::npos) << d.reason;

  // Gone for good: the sensing time-out ends the errand, naming what is missing.
  Errand gone(Errand::Kind::kLine, Config(), Kiosk());
  gone.Step(At(0.0, view));
  gone.Step(At(0.1, view));
  const double timeout = Config().loop.sensing_timeout_s;
  for (double t = 0.2; t < 0.2 + timeout - 0.05; t += 0.1) {
    ASSERT_FALSE(
        gone.StepWithoutDetections(t, "no people message", "is stereo_vision running?").failed)
        << t;
  }
  d = gone.StepWithoutDetections(0.2 + timeout, "no people message", "is stereo_vision running?");
  EXPECT_TRUE(d.failed);
  EXPECT_EQ(d.reason, "no people message for " + std::to_string(static_cast<int>(timeout)) +
                          " s: is stereo_vision running?");
  EXPECT_TRUE(gone.Step(At(0.3 + timeout, view)).failed);
}

// The coffee errand's look (standing in line) holds its clock the same way, and the errand's own
// state with it.
TEST(Errand, TheCoffeeErrandsLookWaitsForDetectionsToo) {
  RobotConfig config = Config();
  config.loop.sensing_timeout_s = 30.0;
  const double look = config.line.timeouts.look_s;
  Errand errand(Errand::Kind::kCoffee, config, Kiosk());
  ErrandInput in = At(0.0, {4.0, 16.5, 0.0});
  in.order = behavior::Order{{4.0, 16.5, 0.0}, "coffee"};
  ASSERT_EQ(errand.Step(in).state, "navigate_to_counter");
  EXPECT_FALSE(errand.WaitsForDetection());
  const Pose2 view = errand.Line().ApproachPose();
  double t = 1.0;
  ErrandDecision d;
  for (; t < 3.0 && d.state != "stand_in_line/look"; t += 0.1) {
    ErrandInput a = At(t, view);
    a.navigation_arrived = true;
    d = errand.Step(a);
  }
  ASSERT_EQ(d.state, "stand_in_line/look");
  EXPECT_TRUE(errand.WaitsForDetection());
  const double held_from = t;
  for (; t < held_from + 3 * look; t += 0.1) {
    d = errand.StepWithoutDetections(t, "no people message", "is stereo_vision running?");
    ASSERT_FALSE(d.failed) << t << ": " << d.reason;
    EXPECT_EQ(d.state, "stand_in_line/look");
  }
  d = errand.Step(At(t, view));
  EXPECT_EQ(d.state, "stand_in_line/look");
  EXPECT_FALSE(d.failed) << d.reason;
  d = errand.Step(At(t + look + 0.3, view));
  EXPECT_TRUE(d.failed);
  EXPECT_NE(d.reason.find("look: time-out after"), std::string::npos) << d.reason;
}

}  // namespace
}  // namespace stand_in_line::robot
