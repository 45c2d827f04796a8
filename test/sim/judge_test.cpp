// The judge's figures on scripted runs at the foyer's kiosk (data/maps/README.md: the served
// customer stands at (34.9, 4.5) facing +x, the line extends west): whose a contact is (the robot
// driving into a standing person; a person turning into the standing robot), the clearance to
// the one ahead apart from that to a bystander, and the localization error's percentile.

#include "stand_in_line/sim/judge.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "stand_in_line/sim/trial.h"

namespace stand_in_line::sim {
namespace {

const std::string kSource = SIL_SOURCE_DIR;
constexpr double kServiceX = 34.9, kServiceY = 4.5;

const TrialConfig& Config() {
  static const TrialConfig config = TrialConfig::Load(kSource);
  return config;
}

// The robot's guard (base control) relaxed so that a script can drive the rim up to a person:
// it blocks nothing nearer than the rim itself. The simulated base still refuses a step that
// would touch (sim::Base).
const TrialConfig& Unguarded() {
  static const TrialConfig config = [] {
    TrialConfig c = Config();
    c.robot.navigation.base_control.clearance_m = 0.0;
    c.robot.navigation.base_control.stop_margin_m = 0.0;
    return c;
  }();
  return config;
}

// A kiosk line of `people` served for 1000 s, optional bystanders, the robot at `start`.
Scenario Kiosk(int people, const std::string& bystanders, const std::string& start,
               double time_limit, const std::string& extra = "") {
  std::ostringstream y;
  y << "map: data/maps/foyer.yaml\n"
    << "service_points:\n"
    << "  - {name: kiosk, pose: [" << kServiceX << ", " << kServiceY << ", 0.0],\n"
    << "     line_direction: 3.14159265, people_in_line: " << people
    << ", service_time_s: [1000, 1000]}\n"
    << (bystanders.empty() ? "" : "bystanders: " + bystanders + "\n") << "robot: {start: " << start
    << "}\ntask: line\ntime_limit_s: " << time_limit << "\nseed: 1\n"
    << extra;
  return Scenario::FromString(y.str(), "judge_test.yaml", kSource);
}

std::string LogOf(const TrialResult& r) {
  std::ostringstream s;
  for (const auto& [t, text] : r.log) s << "  " << t << " s: " << text << "\n";
  return s.str();
}

// Turn towards (x, y) and drive at `v` when facing it (ground truth).
Velocity Towards(const Pose2& p, double x, double y, double v) {
  const double e = std::remainder(std::atan2(y - p.y, x - p.x) - p.yaw, 2.0 * M_PI);
  return {std::abs(e) < 0.2 ? v : 0.0, std::clamp(1.5 * e, -0.8, 0.8)};
}

// Where the bystander of the contact tests stands; the robot comes from the west along y = 4.5.
constexpr double kByX = 33.0, kByY = 4.5;

TEST(Judge, RobotDrivingIntoAStandingPersonIsTheRobotsCollision) {
  const Scenario scenario = Kiosk(0, "[[33.0, 4.5, -1.5708]]", "[31.5, 4.5, 0.0]", 60);
  Trial trial(scenario, Unguarded(), 1);
  trial.script = [](const Trial& t) {
    Trial::ScriptCommand c;
    c.velocity = Towards(t.simulation().TruePose(), kByX, kByY, 0.2);
    return c;
  };
  const TrialResult r = trial.Run();
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.collisions, 1) << LogOf(r);
  EXPECT_EQ(r.robot_collisions, 1);
  EXPECT_EQ(r.person_collisions, 0);
  EXPECT_NE(r.reason.find("collision with a person"), std::string::npos) << r.reason;
  EXPECT_LT(r.time_s, 20.0);  // it ended at the contact
  EXPECT_LT(r.min_clearance_m, 0.02);
  EXPECT_LT(r.min_clearance_others_m, 0.02);  // not in line: everybody counts
  EXPECT_EQ(r.min_clearance_ahead_m, -1);     // never in line
}

TEST(Judge, PersonTurningIntoTheStandingRobotIsThePersonsAndNoFailure) {
  // The robot creeps up to 1-2 cm from a bystander and stands; the bystander turns often (2 Hz,
  // up to 90 deg), so a hip or a hand swings into the robot's rim (the base is 0.80 m tall: the
  // shoulders swing over it).
  TrialConfig config = Unguarded();
  config.crowd.bystander_turn_rate_hz = 2.0;
  config.crowd.bystander_turn_max_deg = 90.0;
  // Facing the robot (west, yaw pi): the chest, the body's narrow side, is nearest.
  // Arms hanging: the hands, at the base's top, are the widest at that height.
  const Scenario scenario = Kiosk(0, "[[33.0, 4.5, 3.14159]]", "[31.5, 4.5, 0.0]", 40,
                                  "people: {arms: [hanging], bags: [none]}\n");
  Trial trial(scenario, config, 1);
  bool stopped = false;
  trial.script = [&stopped](const Trial& t) {
    const double clearance = t.simulation().PersonClearance();
    if (clearance < 0.02) stopped = true;
    Trial::ScriptCommand c;
    c.velocity = Velocity{};
    if (!stopped) {
      c.velocity = Towards(t.simulation().TruePose(), kByX, kByY,
                           std::clamp(0.6 * (clearance - 0.01), 0.0, 0.2));
    }
    return c;
  };
  const TrialResult r = trial.Run();
  ASSERT_TRUE(stopped) << LogOf(r);
  EXPECT_GE(r.person_collisions, 1) << LogOf(r);
  EXPECT_EQ(r.robot_collisions, 0) << LogOf(r);
  EXPECT_EQ(r.collisions, r.person_collisions);
  // The trial went on to its time limit: the contact was not the robot's failure.
  EXPECT_NE(r.reason.find("time limit"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.time_s, 40.0, 0.2);
  bool logged = false;
  for (const auto& [t, text] : r.log)
    logged = logged || text == "a person walked into the standing robot";
  EXPECT_TRUE(logged) << LogOf(r);
}

// The robot joins a line of one behind the head (at the service pose) 1.1 m back and stands
// there; `bystanders` optional.
TrialResult JoinBehindTheHead(const std::string& bystanders) {
  const Scenario scenario = Kiosk(1, bystanders, "[31.0, 4.5, 0.0]", 40);
  Trial trial(scenario, Config(), 1);
  const double x = kServiceX - 1.1;
  trial.script = [x](const Trial& t) {
    const Pose2 p = t.simulation().TruePose();
    const double d = std::hypot(x - p.x, kServiceY - p.y);
    Trial::ScriptCommand c;
    c.velocity = d > 0.03 ? Towards(p, x, kServiceY, std::min(0.2, 0.8 * d)) : Velocity{};
    c.in_line = t.Entered() || d < 0.05;
    return c;
  };
  return trial.Run();
}

TEST(Judge, ClearanceToTheOneAheadIsApartFromTheClearanceToOthers) {
  // Nobody else: the one ahead (approached from behind, then ahead in line) is never "other".
  const TrialResult alone = JoinBehindTheHead("");
  ASSERT_EQ(alone.place_at_entry, 1) << LogOf(alone);
  EXPECT_EQ(alone.collisions, 0);
  // 1.1 m between centres, less the base's radius (0.305 m) and the person's half depth.
  EXPECT_GT(alone.min_clearance_ahead_m, 0.45);
  EXPECT_LT(alone.min_clearance_ahead_m, 0.8);
  EXPECT_DOUBLE_EQ(alone.min_clearance_others_m, 1.0);  // the cap: nobody else within 1 m
  EXPECT_NEAR(alone.min_clearance_m, alone.min_clearance_ahead_m, 1e-9);

  // A bystander 0.9 m south of where the robot stands: the nearer one, and the only "other".
  const TrialResult r = JoinBehindTheHead("[[33.8, 3.6, 1.5708]]");
  ASSERT_EQ(r.place_at_entry, 1) << LogOf(r);
  EXPECT_GT(r.min_clearance_others_m, 0.2);
  EXPECT_LT(r.min_clearance_others_m, r.min_clearance_ahead_m - 0.05);
  EXPECT_NEAR(r.min_clearance_ahead_m, alone.min_clearance_ahead_m, 0.05);
  EXPECT_NEAR(r.min_clearance_m, r.min_clearance_others_m, 1e-9);
}

TEST(Judge, LocalizationErrorPercentileMeanAndMax) {
  const Scenario scenario = Kiosk(0, "", "[31.0, 4.5, 0.0]", 40);
  const TrialConfig& c = Config();
  Simulation sim(scenario, *c.model, c.simulation, c.crowd, c.base, c.robot.space, 1);
  TrialResult r;
  Judge judge(scenario, c.simulation.serve_distance_m, c.robot.space, sim.TruePose(), &r);
  // Errors 0.01, 0.02, ..., 1.00 m, shuffled in order.
  for (int k = 0; k < 100; ++k) {
    const int i = (k * 37) % 100 + 1;
    judge.Localization(Pose2{31.0 + 0.006 * i, 4.5 + 0.008 * i, 0.0}, Pose2{31.0, 4.5, 0.0});
  }
  judge.Finish(sim, true, "done", "Scripted");
  EXPECT_NEAR(r.localization_error_p95_m, 0.95, 1e-9);
  EXPECT_NEAR(r.localization_error_max_m, 1.0, 1e-9);
  EXPECT_NEAR(r.localization_error_mean_m, 0.505, 1e-9);
  const auto j = r.ToJson();
  for (const char* key : {"robot_collisions", "person_collisions", "min_clearance_others_m",
                          "min_clearance_ahead_m", "localization_error_p95_m"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

}  // namespace
}  // namespace stand_in_line::sim
