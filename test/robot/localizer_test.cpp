// The robot's localization (robot/localizer.h): MCL, dead reckoning, and the hold of standing in
// line (the estimate carried on by odometry from where the filter left it).

#include "stand_in_line/robot/localizer.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stand_in_line::robot {
namespace {

const std::string kSource = SIL_SOURCE_DIR;

const navigation::OccupancyMap& Foyer() {
  static const navigation::OccupancyMap map =
      navigation::OccupancyMap::Load(kSource + "/data/maps/foyer.yaml");
  return map;
}

navigation::ParticleFilterOptions FewParticles() {
  navigation::ParticleFilterOptions o;
  o.particles = 200;
  o.seed = 3;
  return o;
}

const Eigen::Vector3d kSpread(0.1, 0.1, 0.05);

TEST(Localizer, WithoutTheFilterTheEstimateIsTheOdometry) {
  Localizer l(Foyer(), FewParticles(), false, kSpread);
  l.Initialize({31.0, 6.2, 0.0}, kSpread);
  l.Update({31.0, 6.2, 0.0}, nullptr, false);
  l.Update({31.5, 6.3, 0.2}, nullptr, false);
  EXPECT_DOUBLE_EQ(l.Estimate().x, 31.5);
  EXPECT_DOUBLE_EQ(l.EstimateAt({32.0, 6.0, 0.1}).x, 32.0);
  EXPECT_TRUE(l.Covariance().isZero());
}

TEST(Localizer, TheFilterFollowsOdometryAroundItsStart) {
  Localizer l(Foyer(), FewParticles(), true, kSpread);
  l.Initialize({31.0, 6.2, 0.0}, kSpread);
  l.Update({0.0, 0.0, 0.0}, nullptr, false);
  l.Update({1.0, 0.0, 0.0}, nullptr, false);  // one metre forward in the odom frame
  EXPECT_NEAR(l.Estimate().x, 32.0, 0.15);
  EXPECT_NEAR(l.Estimate().y, 6.2, 0.15);
  EXPECT_GT(l.Covariance()(0, 0), 0.0);
}

TEST(Localizer, HeldItDeadReckonsFromWhereTheFilterLeftIt) {
  Localizer l(Foyer(), FewParticles(), true, kSpread);
  l.Initialize({31.0, 6.2, 0.0}, kSpread);
  l.Update({0.0, 0.0, 0.0}, nullptr, false);
  const Pose2 before = l.Estimate();
  l.Update({0.0, 0.0, 0.0}, nullptr, true);
  EXPECT_TRUE(l.Held());
  // Odometry turns a quarter and drives 0.5 m: the held estimate does the same from the anchor.
  l.Update({0.0, 0.5, M_PI / 2}, nullptr, true);
  const Pose2 held = l.Estimate();
  const Pose2 expected = Compose(before, Pose2{0.0, 0.5, M_PI / 2});
  EXPECT_NEAR(held.x, expected.x, 1e-12);
  EXPECT_NEAR(held.y, expected.y, 1e-12);
  EXPECT_NEAR(held.yaw, expected.yaw, 1e-12);
  // Carried on to a later reading without another update.
  const Pose2 later = l.EstimateAt({0.0, 1.0, M_PI / 2});
  EXPECT_NEAR(std::hypot(later.x - held.x, later.y - held.y), 0.5, 1e-12);
  // Released: the filter restarts around the held estimate.
  l.Update({0.0, 0.5, M_PI / 2}, nullptr, false);
  EXPECT_FALSE(l.Held());
  EXPECT_NEAR(l.Estimate().x, held.x, 0.15);
  EXPECT_NEAR(l.Estimate().y, held.y, 0.15);
}

TEST(Localizer, AnInitialPoseWhileHeldMovesTheAnchor) {
  Localizer l(Foyer(), FewParticles(), true, kSpread);
  l.Initialize({31.0, 6.2, 0.0}, kSpread);
  l.Update({0.0, 0.0, 0.0}, nullptr, true);
  l.Initialize({20.0, 5.0, M_PI}, kSpread);
  EXPECT_DOUBLE_EQ(l.Estimate().x, 20.0);
  l.Update({1.0, 0.0, 0.0}, nullptr, true);  // forward is west now
  EXPECT_NEAR(l.Estimate().x, 19.0, 1e-12);
  EXPECT_NEAR(l.Estimate().y, 5.0, 1e-12);
}

TEST(Localizer, GlobalLocalizationSpreadsOverTheFloorAndWaitsForTheHoldToEnd) {
  const navigation::ParticleFilterOptions options = FewParticles();
  Localizer l(Foyer(), options, true, kSpread);
  l.Initialize({31.0, 6.2, 0.0}, kSpread);
  l.Update({0.0, 0.0, 0.0}, nullptr, false);
  l.InitializeUniform();
  ASSERT_EQ(static_cast<int>(l.Filter()->Particles().size()), options.global_particles);
  // Over the whole foyer, not around the old estimate.
  const Eigen::Matrix3d spread = l.Covariance();
  EXPECT_GT(std::sqrt(spread(0, 0) + spread(1, 1)), 5.0);

  // In line (held): the estimate stays on odometry; the spread comes when the hold ends.
  Localizer held(Foyer(), options, true, kSpread);
  held.Initialize({31.0, 6.2, 0.0}, kSpread);
  held.Update({0.0, 0.0, 0.0}, nullptr, true);
  held.InitializeUniform();
  held.Update({0.1, 0.0, 0.0}, nullptr, true);
  EXPECT_NEAR(held.Estimate().x, held.EstimateAt({0.1, 0.0, 0.0}).x, 1e-12);
  EXPECT_LT(std::abs(held.Estimate().x - 31.1), 0.3);
  held.Update({0.1, 0.0, 0.0}, nullptr, false);
  EXPECT_EQ(static_cast<int>(held.Filter()->Particles().size()), options.global_particles);
  // A pose given afterwards (initialpose) wins over a pending spread.
  Localizer given(Foyer(), options, true, kSpread);
  given.Update({0.0, 0.0, 0.0}, nullptr, true);
  given.InitializeUniform();
  given.Initialize({31.0, 6.2, 0.0}, kSpread);
  given.Update({0.0, 0.0, 0.0}, nullptr, false);
  EXPECT_EQ(static_cast<int>(given.Filter()->Particles().size()), options.particles);
}

// One corrupt reading (x = 1e300) is refused; the estimate stays finite and where it was, and the
// odometry that follows moves it on.
TEST(OdometryGate, RefusesWhatTheBaseCannotDoAndKeepsTheEstimate) {
  OdometryGate gate;
  Localizer l(Foyer(), FewParticles(), true, kSpread);
  l.Initialize({31.0, 6.2, 0.0}, kSpread);
  std::string why;
  const auto feed = [&](const Pose2& odometry, double t) {
    const OdometryGate::Verdict v = gate.Check(odometry, t, &why);
    if (v == OdometryGate::Verdict::kReanchor) l.Reanchor(odometry);
    if (v != OdometryGate::Verdict::kRefuse) l.Update(odometry, nullptr, false);
    return v;
  };
  EXPECT_EQ(feed({0.0, 0.0, 0.0}, 0.0), OdometryGate::Verdict::kAccept);
  EXPECT_EQ(feed({0.02, 0.0, 0.0}, 0.1), OdometryGate::Verdict::kAccept);
  const double nan = std::nan("");
  const std::vector<Pose2> bad = {{1e300, 0.0, 0.0}, {0.0, -1e300, 0.0}, {nan, 0.0, 0.0},
                                  {0.0, 0.0, nan},   {5.0, 0.0, 0.0},    {0.02, 0.0, 2.0},
                                  {0.02, 0.5, 0.0}};
  for (const Pose2& p : bad) {
    EXPECT_EQ(feed(p, 0.2), OdometryGate::Verdict::kRefuse) << p.x << " " << p.y << " " << p.yaw;
    EXPECT_FALSE(why.empty());
  }
  EXPECT_EQ(gate.Check({0.0, 0.0, 0.0}, nan, &why), OdometryGate::Verdict::kRefuse);
  EXPECT_TRUE(std::isfinite(l.Estimate().x));
  EXPECT_NEAR(l.Estimate().x, 31.02, 0.15);
  // What the base can do in the time between two readings is taken (1 m/s here).
  EXPECT_EQ(feed({0.52, 0.0, 0.0}, 0.7), OdometryGate::Verdict::kAccept);
  EXPECT_NEAR(l.Estimate().x, 31.52, 0.15);
  // The refused readings did not count as where the base was.
  EXPECT_EQ(feed({0.55, 0.0, 0.05}, 0.8), OdometryGate::Verdict::kAccept);
}

// An odometry source that restarts at another origin and stays there is taken, after
// reanchor_after readings, as a reset: the estimate does not move with the jump.
TEST(OdometryGate, ARestartedSourceIsReanchoredWithoutMovingTheEstimate) {
  OdometryGateOptions o;
  o.reanchor_after = 5;
  OdometryGate gate(o);
  Localizer l(Foyer(), FewParticles(), true, kSpread);
  l.Initialize({31.0, 6.2, 0.0}, kSpread);
  std::string why;
  ASSERT_EQ(gate.Check({10.0, 10.0, 0.0}, 0.0, &why), OdometryGate::Verdict::kAccept);
  l.Update({10.0, 10.0, 0.0}, nullptr, false);
  for (int k = 1; k < 5; ++k) {
    EXPECT_EQ(gate.Check({0.0, 0.0, 0.0}, 0.1 * k, &why), OdometryGate::Verdict::kRefuse);
  }
  ASSERT_EQ(gate.Check({0.0, 0.0, 0.0}, 0.5, &why), OdometryGate::Verdict::kReanchor);
  l.Reanchor({0.0, 0.0, 0.0});
  l.Update({0.0, 0.0, 0.0}, nullptr, false);
  EXPECT_NEAR(l.Estimate().x, 31.0, 0.15);
  EXPECT_NEAR(l.Estimate().y, 6.2, 0.15);
  EXPECT_EQ(gate.Check({0.1, 0.0, 0.0}, 0.6, &why), OdometryGate::Verdict::kAccept);
  l.Update({0.1, 0.0, 0.0}, nullptr, false);
  EXPECT_NEAR(l.Estimate().x, 31.1, 0.15);
  // Readings that jump about (each far from the last) never re-anchor.
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(gate.Check({100.0 * (k % 2 == 0 ? 1 : -1), 0.0, 0.0}, 0.7 + 0.1 * k, &why),
              OdometryGate::Verdict::kRefuse);
  }
  EXPECT_THROW(OdometryGate(OdometryGateOptions{0.0, 1.0, 0.05, 0.1, 10}), std::invalid_argument);
}

}  // namespace
}  // namespace stand_in_line::robot
