#include "stand_in_line/navigation/navigator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace stand_in_line::navigation {
namespace {

constexpr const char* kSection = "navigator";
constexpr double kPathSampleStep = 0.05;  // [m] along the path when checking it for returns
constexpr double kProgressM = 0.3;  // [m] a block met again before this much progress: the same

}  // namespace

const char* ToString(NavState state) {
  switch (state) {
    case NavState::kIdle:
      return "idle";
    case NavState::kFollowing:
      return "following";
    case NavState::kBlocked:
      return "blocked";
    case NavState::kArrived:
      return "arrived";
    case NavState::kFailed:
      return "failed";
  }
  return "?";
}

NavigatorOptions NavigatorOptions::Load(OptionReader& reader) {
  NavigatorOptions o;
  reader.Get("blocked_wait_s", &o.blocked_wait_s);
  reader.Get("replan_interval_s", &o.replan_interval_s);
  reader.Get("give_up_s", &o.give_up_s);
  reader.Get("obstacle_range_m", &o.obstacle_range_m);
  reader.Get("obstacle_memory_s", &o.obstacle_memory_s);
  reader.Get("blocked_lookahead_m", &o.blocked_lookahead_m);
  reader.Get("blocked_clearance_m", &o.blocked_clearance_m);
  reader.Get("sonar_max_range_m", &o.sonar_max_range_m);
  reader.Get("map_explained_m", &o.map_explained_m);
  reader.Get("sonar_half_cone_rad", &o.sonar_half_cone_rad);
  reader.Finish();
  o.Validate();
  return o;
}

void NavigatorOptions::Validate() const {
  RequireNonNegative(blocked_wait_s, kSection, "blocked_wait_s");
  RequirePositive(replan_interval_s, kSection, "replan_interval_s");
  RequirePositive(give_up_s, kSection, "give_up_s");
  RequireNonNegative(obstacle_range_m, kSection, "obstacle_range_m");
  RequireNonNegative(obstacle_memory_s, kSection, "obstacle_memory_s");
  RequireNonNegative(blocked_lookahead_m, kSection, "blocked_lookahead_m");
  RequireNonNegative(blocked_clearance_m, kSection, "blocked_clearance_m");
  RequirePositive(sonar_max_range_m, kSection, "sonar_max_range_m");
  RequireInRange(map_explained_m, 0.0, 2.0, kSection, "map_explained_m");
  RequireInRange(sonar_half_cone_rad, 0.0, 1.0, kSection, "sonar_half_cone_rad");
}

NavigationOptions NavigationOptions::Load(OptionReader& reader) {
  NavigationOptions o;
  auto pf = reader.Child("particle_filter");
  o.particle_filter = ParticleFilterOptions::Load(pf);
  auto planner = reader.Child("planner");
  o.planner = GridPlannerOptions::Load(planner);
  auto follower = reader.Child("follower");
  o.follower = PathFollowerOptions::Load(follower);
  auto base = reader.Child("base_control");
  o.base_control = BaseControlOptions::Load(base);
  auto navigator = reader.Child("navigator");
  o.navigator = NavigatorOptions::Load(navigator);
  reader.Finish();
  return o;
}

void NavigationOptions::Validate() const {
  particle_filter.Validate();
  planner.Validate();
  follower.Validate();
  base_control.Validate();
  navigator.Validate();
}

NavigationOptions NavigationOptions::LoadFile(const std::string& path) {
  OptionReader reader = OptionReader::FromFile(path);
  return Load(reader);
}

Navigator::Navigator(const OccupancyMap& map, GridPlannerOptions planner,
                     PathFollowerOptions follower, NavigatorOptions options)
    : options_(options), planner_(map, planner), follower_(follower) {
  options_.Validate();
}

const Plan& Navigator::SetGoal(const Pose2& goal, bool align, const Pose2& pose, double time) {
  goal_ = goal;
  align_ = align;
  replans_ = 0;
  replans_found_ = 0;
  resumed_at_.reset();
  seen_.clear();
  planner_.ClearObstacles();
  plan_ = planner_.MakePlan(Xy(pose), Xy(goal));
  last_replan_ = time;
  if (plan_.Ok()) {
    follower_.SetPath(plan_.path, align ? std::optional<double>(goal.yaw) : std::nullopt);
    state_ = NavState::kFollowing;
  } else {
    follower_.Clear();
    state_ = NavState::kFailed;
  }
  return plan_;
}

void Navigator::Cancel() {
  follower_.Clear();
  state_ = NavState::kIdle;
}

std::vector<Eigen::Vector2d> Navigator::ReadingsInMap(const NavigatorInput& input,
                                                      double range) const {
  std::vector<Eigen::Vector2d> points;
  const auto keep = [&](const Eigen::Vector2d& local) {
    const Eigen::Vector2d p = TransformPoint(input.pose, local);
    if (planner_.MapClearance(p) >= options_.map_explained_m) points.push_back(p);
  };
  for (const Eigen::Vector2d& p : input.readings.laser) {
    if (p.allFinite() && p.norm() <= range) keep(p);
  }
  // A sonar's echo may come from anywhere in its 30 deg cone, but is placed on its axis: a person
  // beside the path, echoing off-axis into the forward transducers, would be put on the path and
  // block every re-plan in a corridor. Only echoes no longer than both neighbours' (the
  // transducer that faces the object most squarely) are used.
  const std::vector<SonarReading>& ring = input.readings.sonar;
  const std::size_t n = ring.size();
  for (std::size_t k = 0; k < n; ++k) {
    const SonarReading& s = ring[k];
    if (!std::isfinite(s.range) || s.range >= options_.sonar_max_range_m || s.range > range) {
      continue;
    }
    if (n >= 3) {
      const double before = ring[(k + n - 1) % n].range, after = ring[(k + 1) % n].range;
      constexpr double kSlack = 0.05;  // [m] sonar noise
      if ((std::isfinite(before) && s.range > before + kSlack) ||
          (std::isfinite(after) && s.range > after + kSlack)) {
        continue;
      }
    }
    // The echo came from somewhere on its cone's arc: when the map has a wall or a piece of
    // furniture on that arc, the map explains it (a door jamb beside the way, not a person on it).
    bool explained = false;
    for (int a = -2; a <= 2 && !explained; ++a) {
      const double b = s.bearing + a * 0.5 * options_.sonar_half_cone_rad;
      const Eigen::Vector2d q =
          TransformPoint(input.pose, {s.range * std::cos(b), s.range * std::sin(b)});
      explained = planner_.MapClearance(q) < options_.map_explained_m;
    }
    if (!explained) keep({s.range * std::cos(s.bearing), s.range * std::sin(s.bearing)});
  }
  return points;
}

bool Navigator::WayBlocked(const NavigatorInput& input) const {
  const std::vector<Eigen::Vector2d>& path = follower_.Path();
  if (path.size() < 2) return false;
  const double reach = planner_.Options().robot_radius_m + options_.blocked_clearance_m;
  const std::vector<Eigen::Vector2d> points =
      ReadingsInMap(input, options_.blocked_lookahead_m + reach + 0.5);
  if (points.empty()) return false;
  // Samples of the path from the robot's segment, up to blocked_lookahead_m past the robot.
  const Eigen::Vector2d robot = Xy(input.pose);
  double budget = options_.blocked_lookahead_m;
  bool started = false;
  for (std::size_t k = follower_.Segment(); k + 1 < path.size() && budget > 0; ++k) {
    const Eigen::Vector2d d = path[k + 1] - path[k];
    const double len = d.norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / kPathSampleStep)));
    for (int s = 0; s <= steps && budget > 0; ++s) {
      const Eigen::Vector2d q = path[k] + d * (static_cast<double>(s) / steps);
      // Start where the path is nearest ahead of the robot (behind it does not matter).
      if (!started) {
        const Eigen::Vector2d heading(std::cos(input.pose.yaw), std::sin(input.pose.yaw));
        if ((q - robot).dot(heading) < 0 && (q - robot).norm() > 0.05) continue;
        started = true;
      } else {
        budget -= len / steps;
      }
      for (const Eigen::Vector2d& p : points) {
        if ((p - q).norm() < reach) return true;
      }
    }
  }
  return false;
}

bool Navigator::Replan(const NavigatorInput& input, NavigatorOutput* out) {
  seen_.erase(std::remove_if(
                  seen_.begin(), seen_.end(),
                  [&](const Seen& s) { return input.time - s.time > options_.obstacle_memory_s; }),
              seen_.end());
  for (const Eigen::Vector2d& p : ReadingsInMap(input, options_.obstacle_range_m)) {
    seen_.push_back({p, input.time});
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(seen_.size());
  for (const Seen& s : seen_) points.push_back(s.point);
  planner_.ClearObstacles();
  planner_.AddObstacles(points);
  last_replan_ = input.time;
  ++replans_;
  out->replanned = true;
  Plan plan = planner_.MakePlan(Xy(input.pose), Xy(goal_));
  if (!plan.Ok()) {
    out->message = "re-plan " + std::to_string(replans_) + " failed: " + plan.message;
    return false;
  }
  plan_ = std::move(plan);
  follower_.SetPath(plan_.path, align_ ? std::optional<double>(goal_.yaw) : std::nullopt);
  std::ostringstream msg;
  msg.precision(3);
  msg << "re-planned around " << points.size() << " seen obstacle points: " << plan_.length_m
      << " m";
  out->message = msg.str();
  return true;
}

NavigatorOutput Navigator::Step(const NavigatorInput& input) {
  NavigatorOutput out;
  switch (state_) {
    case NavState::kIdle:
    case NavState::kArrived:
    case NavState::kFailed:
      break;
    case NavState::kFollowing: {
      const FollowCommand cmd = follower_.Step(input.pose);
      if (cmd.reached) {
        state_ = NavState::kArrived;
        out.arrived = true;
        break;
      }
      // Turning in place (or aligning at the goal) never needs the way ahead to be clear.
      const bool translating = cmd.velocity.v != 0.0;
      if (translating && (input.base_blocked || WayBlocked(input))) {
        state_ = NavState::kBlocked;
        blocked_since_ = input.time;
        if (!resumed_at_ || (Xy(input.pose) - *resumed_at_).norm() >= kProgressM) {
          block_began_ = input.time;
          replans_found_ = 0;
        }
        resumed_at_.reset();
        block_reason_ = input.base_blocked ? "base control stopped for an obstacle"
                                           : "a return lies on the path ahead";
        out.message = block_reason_;
        break;
      }
      out.velocity = cmd.velocity;
      break;
    }
    case NavState::kBlocked: {
      if (input.time - block_began_ >= options_.give_up_s) {
        state_ = NavState::kFailed;
        out.failed = true;
        std::ostringstream msg;
        msg.precision(3);
        msg << "blocked for " << options_.give_up_s << " s ";
        if (replans_found_ > 0) {
          msg << "without getting " << kProgressM << " m on at (" << input.pose.x << ", "
              << input.pose.y << "): " << replans_found_ << " new path(s) led into the same block ("
              << block_reason_ << ")";
        } else {
          msg << "without a path";
        }
        out.message = msg.str();
        break;
      }
      const bool waited = input.time - blocked_since_ >= options_.blocked_wait_s;
      const bool retry = input.time - last_replan_ >= options_.replan_interval_s;
      if (!waited || !retry) break;
      if (Replan(input, &out)) {
        // A new path that meets a block again before the robot got kProgressM on is the same
        // block, as when it goes on along the old one: otherwise a base control that stops the
        // robot where the plan sees a way (two people either side of a doorway, closer than the
        // guard passes) re-plans the same path every replan_interval_s and never gives up.
        state_ = NavState::kFollowing;
        resumed_at_ = Xy(input.pose);
        ++replans_found_;
      } else if (!input.base_blocked && !WayBlocked(input)) {
        // No way around what the robot remembers, yet nothing lies on the path ahead now.
        state_ = NavState::kFollowing;
        resumed_at_ = Xy(input.pose);
        out.message += "; the way ahead is clear: going on along the current path";
      }
      break;
    }
  }
  out.state = state_;
  return out;
}

}  // namespace stand_in_line::navigation
