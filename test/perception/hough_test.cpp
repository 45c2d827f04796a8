#include "stand_in_line/perception/hough.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace stand_in_line::perception {
namespace {

const Eigen::Vector2d kCamera(0.0, 0.0);

// The part of an ellipse (semi-axes a, b, centre c, major axis at theta) that the camera sees,
// sampled densely, as stereo would give it.
std::vector<Eigen::Vector2d> VisibleArc(const Eigen::Vector2d& c, double theta, double a, double b,
                                        double noise = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise > 0.0 ? noise : 1e-12);
  std::vector<Eigen::Vector2d> points;
  const Eigen::Rotation2Dd rot(theta);
  for (int k = 0; k < 360; k += 3) {
    const double t = k * M_PI / 180.0;
    const Eigen::Vector2d local(a * std::cos(t), b * std::sin(t));
    const Eigen::Vector2d normal_local(std::cos(t) / a, std::sin(t) / b);
    const Eigen::Vector2d p = c + rot * local;
    const Eigen::Vector2d normal = rot * normal_local;
    if (normal.dot(kCamera - p) <= 0.0) continue;  // on the far side
    const Eigen::Vector2d ray = p.normalized();
    points.emplace_back(p + ray * (noise > 0.0 ? n(rng) : 0.0));  // depth noise along the ray
  }
  return points;
}

TEST(Hough, KnownEllipseArcGivesItsPlaneAndCentre) {
  HoughOptions o;
  const HoughFitter fitter(o);
  for (int plane : {0, 2, 5, 9}) {
    const double theta = plane * M_PI / 12.0;
    const Eigen::Vector2d centre(2.5, -0.4);
    const auto points = VisibleArc(centre, theta, o.ellipse_a_m, o.ellipse_b_m);
    ASSERT_GT(points.size(), 20U);
    const auto fit = fitter.FitEllipse(points, kCamera);
    ASSERT_TRUE(fit);
    EXPECT_EQ(fit->plane, plane);
    EXPECT_LT((fit->centre - centre).norm(), 0.015) << "plane " << plane;
    EXPECT_NEAR(std::remainder(fit->theta - theta, M_PI), 0.0, 4.0 * M_PI / 180.0);
  }
}

TEST(Hough, InterpolatesBetweenPlanes) {
  HoughOptions o;
  const HoughFitter fitter(o);
  const double theta = 37.0 * M_PI / 180.0;  // between the 30 and 45 deg planes
  const auto points = VisibleArc({2.0, 0.5}, theta, o.ellipse_a_m, o.ellipse_b_m);
  const auto fit = fitter.FitEllipse(points, kCamera);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(std::remainder(fit->theta - theta, M_PI), 0.0, 5.0 * M_PI / 180.0);
}

TEST(Hough, NoisyArcStillFitsWithinTwoCentimetres) {
  HoughOptions o;
  const HoughFitter fitter(o);
  const Eigen::Vector2d centre(3.0, 0.2);
  const auto points = VisibleArc(centre, M_PI / 2, o.ellipse_a_m, o.ellipse_b_m, 0.015, 5);
  const auto fit = fitter.FitEllipse(points, kCamera);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->centre - centre).norm(), 0.02);
}

// Without the tangent cut, the front-most data also vote for a body in front of the data (the
// camera would see through it); with the cut those votes vanish.
TEST(Hough, TangentCutExcludesEllipsesInFrontOfTheData) {
  HoughOptions o;
  const Eigen::Vector2d centre(2.0, 0.0);
  // Facing the camera: major axis across the view (along y).
  const auto points = VisibleArc(centre, M_PI / 2, o.ellipse_a_m, o.ellipse_b_m);
  // The mirror centre in front: the front-most point is at x = 2 - b, so an ellipse centred at
  // 2 - 2b has that point on its far (hidden) side.
  const Eigen::Vector2d in_front(2.0 - 2.0 * o.ellipse_b_m, 0.0);
  const int plane = 6;  // 90 deg
  const auto value_at = [&](const HoughPlane& h, const Eigen::Vector2d& p) {
    const int ix = static_cast<int>(std::lround((p.x() - h.origin.x()) / h.cell));
    const int iy = static_cast<int>(std::lround((p.y() - h.origin.y()) / h.cell));
    float best = 0.0F;  // max over the 3x3 neighbourhood
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) best = std::max(best, h.at(ix + dx, iy + dy));
    }
    return best;
  };
  o.visible_arc_only = false;
  const auto uncut = HoughFitter(o).EllipsePlanes(points, kCamera)[plane];
  o.visible_arc_only = true;
  const auto cut = HoughFitter(o).EllipsePlanes(points, kCamera)[plane];
  const float peak_cut = value_at(cut, centre);
  ASSERT_GT(peak_cut, 0.0F);
  EXPECT_GT(value_at(uncut, in_front), 0.3F * value_at(uncut, centre));
  EXPECT_LT(value_at(cut, in_front), 0.05F * peak_cut);
  // And the fit lies behind its data.
  const auto fit = HoughFitter(o).FitEllipse(points, kCamera);
  ASSERT_TRUE(fit);
  double nearest = 1e9;
  for (const auto& p : points) nearest = std::min(nearest, p.norm());
  EXPECT_GT(fit->centre.norm(), nearest + 0.5 * o.ellipse_b_m);
}

TEST(Hough, HeadCircle) {
  HoughOptions o;
  const Eigen::Vector2d centre(1.8, -0.6);
  const auto points = VisibleArc(centre, 0.0, o.head_radius_m, o.head_radius_m, 0.005, 2);
  const auto fit = HoughFitter(o).FitCircle(points, kCamera);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->centre - centre).norm(), 0.012);
}

TEST(Hough, TooFewPointsGiveNoFit) {
  const HoughFitter fitter{HoughOptions{}};
  EXPECT_FALSE(fitter.FitEllipse({{1, 0}, {1, 0.01}}, kCamera));
  EXPECT_FALSE(fitter.FitCircle({}, kCamera));
}

TEST(HoughOptions, ValidationNamesTheKey) {
  HoughOptions o;
  o.ellipse_b_m = 0.5;  // larger than a
  try {
    o.Validate();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("hough.ellipse_b_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace stand_in_line::perception
