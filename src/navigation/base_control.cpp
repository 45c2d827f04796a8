#include "stand_in_line/navigation/base_control.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace stand_in_line::navigation {
namespace {

constexpr const char* kSection = "base_control";
constexpr double kSweepStep = 0.01;  // [m] of travel between checks along the arc
constexpr int kSonarSamples = 5;     // points across a sonar cone
// [m] a neighbouring sonar reading this much longer says the echo did not come from its cone.
constexpr double kCarveTolerance = 0.05;

}  // namespace

BaseControlOptions BaseControlOptions::Load(OptionReader& reader) {
  BaseControlOptions o;
  reader.Get("max_v", &o.max_v);
  reader.Get("max_w", &o.max_w);
  reader.Get("decel_v", &o.decel_v);
  reader.Get("reaction_time_s", &o.reaction_time_s);
  reader.Get("robot_radius_m", &o.robot_radius_m);
  reader.Get("clearance_m", &o.clearance_m);
  reader.Get("map_clearance_m", &o.map_clearance_m);
  reader.Get("map_explained_m", &o.map_explained_m);
  reader.Get("stop_margin_m", &o.stop_margin_m);
  reader.Get("slow_distance_m", &o.slow_distance_m);
  reader.Get("approach_v", &o.approach_v);
  reader.Get("min_v", &o.min_v);
  reader.Get("sonar_half_cone_rad", &o.sonar_half_cone_rad);
  reader.Get("sonar_max_range_m", &o.sonar_max_range_m);
  reader.Get("readings_timeout_s", &o.readings_timeout_s);
  reader.Get("bump_hold_s", &o.bump_hold_s);
  reader.Finish();
  o.Validate();
  return o;
}

void BaseControlOptions::Validate() const {
  RequireInRange(max_v, 1e-6, 2.0, kSection, "max_v");
  RequireInRange(max_w, 1e-6, 2.0 * M_PI, kSection, "max_w");
  RequirePositive(decel_v, kSection, "decel_v");
  RequireInRange(reaction_time_s, 0.0, 10.0, kSection, "reaction_time_s");
  RequireInRange(robot_radius_m, 0.0, 10.0, kSection, "robot_radius_m");
  RequireInRange(clearance_m, 0.0, 10.0, kSection, "clearance_m");
  RequireInRange(map_clearance_m, 0.0, 10.0, kSection, "map_clearance_m");
  RequireInRange(map_explained_m, 0.0, 10.0, kSection, "map_explained_m");
  RequireInRange(stop_margin_m, 0.0, 10.0, kSection, "stop_margin_m");
  RequireInRange(slow_distance_m, 0.0, 10.0, kSection, "slow_distance_m");
  RequireInRange(approach_v, 0.0, max_v, kSection, "approach_v");
  RequireInRange(min_v, 0.0, max_v, kSection, "min_v");
  RequireInRange(sonar_half_cone_rad, 0.0, M_PI / 2, kSection, "sonar_half_cone_rad");
  RequirePositive(sonar_max_range_m, kSection, "sonar_max_range_m");
  RequirePositive(readings_timeout_s, kSection, "readings_timeout_s");
  RequireNonNegative(bump_hold_s, kSection, "bump_hold_s");
}

double FreeTravel(const std::vector<Eigen::Vector2d>& points, double v, double w, double radius,
                  double clearance, double horizon, const std::vector<double>* clearances) {
  if (v == 0.0 || points.empty() || horizon <= 0) return std::max(0.0, horizon);
  const double direction = v > 0 ? 1.0 : -1.0;
  const double curvature = w / std::abs(v);  // [rad/m] of travel (heading change per metre)
  // Gaps at the start: a point blocks only while the disc gets closer to it than it is now.
  std::vector<double> start_gap(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) start_gap[k] = points[k].norm();
  const int steps = static_cast<int>(std::ceil(horizon / kSweepStep));
  for (int s = 1; s <= steps; ++s) {
    const double travel = std::min(horizon, s * kSweepStep);
    // Centre after `travel` along the arc, starting at the origin heading +x (backwards: -x).
    const double a = curvature * travel;
    Eigen::Vector2d centre;
    if (std::abs(a) < 1e-9) {
      centre = {direction * travel, 0.0};
    } else {
      const double r = direction * travel / a;
      centre = {r * std::sin(a), r * (1.0 - std::cos(a))};
    }
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double gap = (points[k] - centre).norm();
      const double reach = radius + (clearances ? (*clearances)[k] : clearance);
      if (gap < reach && gap < start_gap[k] - 1e-9) {
        return std::max(0.0, travel - kSweepStep);
      }
    }
  }
  return horizon;
}

BaseControl::BaseControl(BaseControlOptions options) : options_(options) { options_.Validate(); }

void BaseControl::SetOptions(const BaseControlOptions& options) {
  options.Validate();
  options_ = options;
}

double BaseControl::StoppingDistance(double v) const {
  const double s = std::abs(v);
  return s * options_.reaction_time_s + s * s / (2.0 * options_.decel_v);
}

double BaseControl::StoppableSpeed(double travel) const {
  if (travel <= 0) return 0.0;
  // Solve v t + v^2 / (2 a) = travel for v >= 0.
  const double a = options_.decel_v, t = options_.reaction_time_s;
  return a * (-t + std::sqrt(t * t + 2.0 * travel / a));
}

BaseControlOutput BaseControl::Step(double time, const Velocity& command,
                                    const RangeReadings& readings, double readings_time,
                                    bool bumped, const MapClearance& map) {
  const BaseControlOptions& o = options_;
  BaseControlOutput out;
  out.nearest_m = std::numeric_limits<double>::infinity();
  double v = std::isfinite(command.v) ? command.v : 0.0;
  double w = std::isfinite(command.w) ? command.w : 0.0;
  out.clipped = std::abs(v) > o.max_v || std::abs(w) > o.max_w || !std::isfinite(command.v) ||
                !std::isfinite(command.w);
  v = std::clamp(v, -o.max_v, o.max_v);
  w = std::clamp(w, -o.max_w, o.max_w);

  // The returns as points in base_link.
  // The returns as points in base_link, each with the clearance it keeps: the map's walls and
  // furniture (with a map) map_clearance_m, anything else clearance_m.
  std::vector<Eigen::Vector2d> points;
  std::vector<double> clearances;
  points.reserve(readings.laser.size() + kSonarSamples * readings.sonar.size());
  const double wall_clearance = std::min(o.map_clearance_m, o.clearance_m);
  const auto explained = [&](const Eigen::Vector2d& p) {
    return map && map(p) < o.map_explained_m;
  };
  for (const Eigen::Vector2d& p : readings.laser) {
    if (!p.allFinite()) continue;
    points.push_back(p);
    clearances.push_back(explained(p) ? wall_clearance : o.clearance_m);
  }
  const auto valid = [&](const SonarReading& s) {
    return std::isfinite(s.range) && std::isfinite(s.bearing) && s.range < o.sonar_max_range_m;
  };
  const auto arc = [&](const SonarReading& s, int k) {
    return s.bearing + o.sonar_half_cone_rad * (2.0 * k / (kSonarSamples - 1) - 1.0);
  };
  for (const SonarReading& s : readings.sonar) {
    if (!valid(s)) continue;
    // The echo came from somewhere on its cone's arc: a wall of the map on that arc explains it
    // (as the navigator decides), and all of the arc keeps the walls' clearance.
    bool wall = false;
    for (int k = 0; k < kSonarSamples && map && !wall; ++k) {
      wall = explained({s.range * std::cos(arc(s, k)), s.range * std::sin(arc(s, k))});
    }
    for (int k = 0; k < kSonarSamples; ++k) {
      const double b = arc(s, k);
      // Carving: the echo is not at bearing b if another transducer whose cone covers b heard
      // nothing that close (the ring's cones overlap: 15 deg apart, 30 deg wide).
      bool carved = false;
      for (const SonarReading& other : readings.sonar) {
        if (&other == &s || std::abs(WrapAngle(b - other.bearing)) > o.sonar_half_cone_rad)
          continue;
        if (!valid(other) || other.range > s.range + kCarveTolerance) carved = true;
      }
      if (!carved) {
        points.emplace_back(s.range * std::cos(b), s.range * std::sin(b));
        clearances.push_back(wall ? wall_clearance : o.clearance_m);
      }
    }
  }
  for (const Eigen::Vector2d& p : points) {
    out.nearest_m = std::min(out.nearest_m, std::max(0.0, p.norm() - o.robot_radius_m));
  }

  if (bumped) last_bump_time_ = time;
  if (time - last_bump_time_ < o.bump_hold_s) {
    out.bumped = true;
    return out;  // zero velocity
  }
  if (!(time - readings_time <= o.readings_timeout_s)) {
    out.stale = true;
    out.blocked = v != 0.0;
    out.velocity = {0.0, w};
    return out;
  }

  if (v != 0.0) {
    const double horizon = StoppingDistance(o.max_v) + o.stop_margin_m + o.slow_distance_m + 0.1;
    const auto allowed = [&](double speed, double turn) {
      out.free_travel_m =
          FreeTravel(points, speed, turn, o.robot_radius_m, o.clearance_m, horizon, &clearances);
      const double travel = out.free_travel_m - o.stop_margin_m;
      double limit = StoppableSpeed(travel);
      if (o.slow_distance_m > 0) {
        limit = std::min(limit, std::max(o.approach_v, o.max_v * travel / o.slow_distance_m));
      }
      return std::max(0.0, limit);
    };
    double speed = std::min(std::abs(v), allowed(v, w));
    // Slowing at the same turn rate tightens the arc: check that arc too. (Keeping the arc
    // instead, the turn rate scaled with the speed, was tried: on generated coffee seeds 1-40 it
    // delivered 16 against 18 and touched someone in 11 runs against 8.)
    if (speed < std::abs(v) && speed > 0) {
      speed = std::min(speed, allowed(std::copysign(speed, v), w));
    }
    if (speed < std::abs(v)) out.slowed = true;
    if (out.slowed && speed < o.min_v) {
      speed = 0.0;
      out.blocked = true;
    }
    v = std::copysign(speed, v);
  } else {
    out.free_travel_m = std::numeric_limits<double>::infinity();
  }
  out.velocity = {v, w};
  return out;
}

}  // namespace stand_in_line::navigation
