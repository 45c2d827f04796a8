#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "stand_in_line/sim/world.h"

namespace stand_in_line::sim {
namespace {

constexpr double kTol = 0.005;  // [m] ray accuracy the detector needs (5 cm) with margin

PersonSpec Person(double x, double y, double facing, HeadType head = HeadType::kPlain) {
  PersonSpec p;
  p.x = x;
  p.y = y;
  p.facing = facing;
  p.height_m = 1.75;
  p.girth = 1.0;
  p.head = head;
  return p;
}

std::optional<RayHit> Horizontal(const World& world, const Eigen::Vector3d& from,
                                 const Eigen::Vector3d& direction) {
  return world.RayCast(from, from + 20.0 * direction);
}

TEST(World, RayHitsTorsoFrontAtTheEllipseDepth) {
  World world;
  world.AddPerson(Person(2.0, 0.0, M_PI));  // facing the robot
  const auto hit = Horizontal(world, {0.0, 0.0, 1.25}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x(), 2.0 - 0.12, kTol);  // front-to-back semi-axis 0.12 m
  EXPECT_NEAR(hit->distance, 2.0 - 0.12, kTol);
  EXPECT_EQ(hit->material, Material::kCloth);
  EXPECT_EQ(hit->person, 0);
  EXPECT_NEAR(hit->normal.x(), -1.0, 1e-3);
}

TEST(World, RayHitsTorsoSideAtTheShoulderSemiAxis) {
  World world;
  world.AddPerson(Person(2.0, 0.0, M_PI));
  const auto hit = Horizontal(world, {2.0, -3.0, 1.25}, Eigen::Vector3d::UnitY());
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.y(), -0.21, kTol);  // across semi-axis 0.21 m
  EXPECT_EQ(hit->material, Material::kCloth);
}

TEST(World, MovedPersonIsHitAtTheNewPose) {
  World world;
  world.AddPerson(Person(2.0, 0.0, M_PI));
  world.AddPerson(Person(4.0, 3.0, 0.0));
  world.SetPersonPose(0, 3.0, 1.0, M_PI / 2.0);  // now side-on: across axis along x
  EXPECT_FALSE(Horizontal(world, {0.0, 0.0, 1.25}, Eigen::Vector3d::UnitX()));
  const auto hit = Horizontal(world, {0.0, 1.0, 1.25}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x(), 3.0 - 0.21, kTol);
  EXPECT_EQ(hit->person, 0);
  const auto other = Horizontal(world, {0.0, 3.0, 1.25}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(other);
  EXPECT_EQ(other->person, 1);
  EXPECT_NEAR(other->point.x(), 4.0 - 0.12, kTol);
}

TEST(World, HeadJutsForwardOfTheTorso) {
  const BodyModel body = BuildBody(Person(0, 0, 0));
  EXPECT_GT(body.landmarks.head_center.x(), 0.03);
  // Seen along +x at the head centre: the face of someone facing the robot is nearer than the
  // back of the head of someone facing away, by twice the forward offset.
  const double z = body.landmarks.head_center.z();
  World towards;
  towards.AddPerson(Person(2.0, 0.0, M_PI));
  World away;
  away.AddPerson(Person(2.0, 0.0, 0.0));
  const auto face = Horizontal(towards, {0.0, 0.0, z}, Eigen::Vector3d::UnitX());
  const auto back = Horizontal(away, {0.0, 0.0, z}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(face && back);
  EXPECT_EQ(face->material, Material::kSkin);
  EXPECT_EQ(back->material, Material::kHair);
  EXPECT_NEAR(face->point.x(), 2.0 - 0.05 - 0.10, kTol);
  EXPECT_NEAR(back->point.x(), 2.0 + 0.05 - 0.108, kTol);
}

// Width of a person facing +x at height z, measured by rays from both sides along y.
double WidthAt(const World& world, double z) {
  double widest = 0.0;
  for (double x = -0.3; x <= 0.3; x += 0.005) {
    const auto left = Horizontal(world, {x, 3.0, z}, -Eigen::Vector3d::UnitY());
    const auto right = Horizontal(world, {x, -3.0, z}, Eigen::Vector3d::UnitY());
    if (left && right && left->person == 0)
      widest = std::max(widest, left->point.y() - right->point.y());
  }
  return widest;
}

TEST(World, NeckIsTheNarrowestPartBelowTheHead) {
  World world;
  world.AddPerson(Person(0.0, 0.0, 0.0));
  const BodyLandmarks& lm = world.Body(0).landmarks;
  const double neck = WidthAt(world, lm.neck_m - 0.01);
  EXPECT_NEAR(neck, 2 * 0.055, kTol);
  EXPECT_GT(WidthAt(world, lm.head_center.z()), neck + 0.05);
  EXPECT_GT(WidthAt(world, lm.chest_m), neck + 0.2);
  EXPECT_GT(WidthAt(world, lm.shoulder_m - 0.005), neck + 0.1);
  EXPECT_NEAR(lm.chest_m, lm.neck_m - 0.20, 1e-12);
}

TEST(World, MaterialsAndIndices) {
  World world;
  world.AddPerson(Person(2.0, 0.0, M_PI, HeadType::kHat));
  world.AddBox({Eigen::Vector3d(5.0, 0.0, 1.0), Eigen::Vector3d(0.2, 4.0, 2.0), 0.0});
  const BodyLandmarks& lm = world.Body(0).landmarks;
  // The hat brim sticks out 0.15 m around the head centre.
  const auto brim =
      Horizontal(world, {0.0, 0.0, lm.head_center.z() + 0.034}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(brim);
  EXPECT_EQ(brim->material, Material::kHat);
  EXPECT_NEAR(brim->point.x(), 2.0 - 0.05 - 0.15, kTol);
  const auto neck = Horizontal(world, {0.0, 0.0, lm.neck_m - 0.02}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(neck);
  EXPECT_EQ(neck->material, Material::kSkin);
  const auto box = Horizontal(world, {0.0, 1.0, 1.0}, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(box);
  EXPECT_EQ(box->material, Material::kBox);
  EXPECT_EQ(box->person, -1);
  EXPECT_NEAR(box->point.x(), 4.9, kTol);
  const auto floor = world.RayCast({1.0, 1.0, 1.0}, {1.0, 1.0, -1.0});
  ASSERT_TRUE(floor);
  EXPECT_EQ(floor->material, Material::kFloor);
  EXPECT_NEAR(floor->point.z(), 0.0, 1e-4);
  EXPECT_NEAR(floor->normal.z(), 1.0, 1e-6);
  // A slanted ray to the floor ends on the plane exactly (the renderer's floor texture then
  // needs only one lattice plane).
  const auto slanted = world.RayCast({-0.89, -2.89, 1.4}, {2.85, -5.91, -0.37});
  ASSERT_TRUE(slanted);
  EXPECT_EQ(slanted->material, Material::kFloor);
  EXPECT_EQ(slanted->point.z(), 0.0);
  // Above everyone: nothing.
  EXPECT_FALSE(Horizontal(world, {0.0, 0.0, 2.5}, Eigen::Vector3d::UnitX()));
}

TEST(World, TruthDescribesThePeople) {
  World world;
  world.AddPerson(Person(2.0, 0.5, 3.0 * M_PI / 2.0));
  world.AddPerson(Person(3.0, -0.5, M_PI, HeadType::kHat));
  const auto truth = world.Truth();
  ASSERT_EQ(truth.size(), 2U);
  EXPECT_DOUBLE_EQ(truth[0].x, 2.0);
  EXPECT_DOUBLE_EQ(truth[0].y, 0.5);
  EXPECT_NEAR(truth[0].facing, -M_PI / 2.0, 1e-12);
  EXPECT_NEAR(truth[1].facing, M_PI, 1e-12);
  EXPECT_NEAR(truth[0].head_height, 1.75, 1e-3);  // plain head: the scalp top is the stature
  EXPECT_GT(truth[1].head_height, 1.75 + 0.01);   // the hat crown rises above it
  EXPECT_NEAR(truth[0].chest_height, world.Body(0).landmarks.neck_m - 0.20, 1e-12);
  EXPECT_EQ(truth[0].points, 0);
  // The head top is where a vertical ray first meets the person.
  const auto top = world.RayCast({2.0 + 0.0, 0.5 - 0.05, 3.0}, {2.0, 0.5 - 0.05, 0.0});
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->point.z(), truth[0].head_height, kTol);
}

TEST(World, CloneCastsTheSameRays) {
  World world;
  world.AddPerson(Person(2.0, 0.0, M_PI));
  world.SetPersonPose(0, 2.5, 0.2, 2.0);
  const auto copy = world.Clone();
  for (double z = 0.2; z < 1.8; z += 0.1) {
    const auto a = Horizontal(world, {0.0, 0.2, z}, Eigen::Vector3d::UnitX());
    const auto b = Horizontal(*copy, {0.0, 0.2, z}, Eigen::Vector3d::UnitX());
    ASSERT_EQ(a.has_value(), b.has_value());
    if (a) {
      EXPECT_DOUBLE_EQ(a->distance, b->distance);
    }
  }
}

}  // namespace
}  // namespace stand_in_line::sim
