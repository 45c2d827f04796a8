#include "stand_in_line/sim/judge.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "stand_in_line/common/format.h"

namespace stand_in_line::sim {
namespace {

// [m] a person counts as having joined the line once this close to their place in it.
constexpr double kJoinedWithin = 0.3;
// [m] the coffee is delivered when the robot is back this close to where it was ordered.
constexpr double kDeliveredWithin = 1.0;
// [m] a contact: the base's rim within Base::kContactMargin (+1 mm for ray round-off).
constexpr double kContact = Base::kContactMargin + 1e-3;

std::string Fixed(double v, int digits = 1) { return FormatFixed(v, digits); }

// [m] the base moved this far in a control cycle: it was translating.
constexpr double kMoved = 1e-4;
// [m/s] a translational velocity (had, commanded) at rest.
constexpr double kAtRest = 1e-3;

// World person indices of the robot's neighbours (-1: none).
struct Neighbours {
  int ahead = -1, behind = -1;
};

// Directly ahead of and behind the robot while it stands in line (it has entered, is in the
// simulation's line and not at a server); before it enters, the last person of `line` while
// the robot is beyond them along the line (it comes up behind them to join) as `ahead`.
Neighbours NeighboursOf(const Simulation& s, bool entered, int line) {
  Neighbours n;
  if (entered) {
    if (!s.RobotLine() || s.RobotServer()) return n;
    const int l = *s.RobotLine();
    const std::vector<int> order = s.crowd(l).LineOrder();
    const int place = s.RobotPlace(), size = static_cast<int>(order.size());
    if (place > 0 && place <= size) n.ahead = s.WorldIndex(l, order[place - 1]);
    if (place >= 0 && place < size) n.behind = s.WorldIndex(l, order[place]);
    return n;
  }
  if (line < 0 || line >= s.NumLines() || !s.IsLine(line)) return n;
  const Crowd& crowd = s.crowd(line);
  const std::vector<int> order = crowd.LineOrder();
  if (order.empty()) return n;
  const Pose2 last = crowd.Pose(order.back()), robot = s.TruePose();
  if (crowd.ArcLength({robot.x, robot.y}) > crowd.ArcLength({last.x, last.y})) {
    n.ahead = s.WorldIndex(line, order.back());
  }
  return n;
}

}  // namespace

nlohmann::ordered_json TrialResult::ToJson() const {
  nlohmann::ordered_json j;
  j["seed"] = seed;
  j["success"] = success;
  j["reason"] = reason;
  j["time_s"] = time_s;
  j["collisions"] = collisions;
  j["robot_collisions"] = robot_collisions;
  j["person_collisions"] = person_collisions;
  j["line_cuts"] = line_cuts;
  j["min_clearance_m"] = min_clearance_m;
  j["min_clearance_others_m"] = min_clearance_others_m;
  j["min_clearance_ahead_m"] = min_clearance_ahead_m;
  j["spacing_error_m"] = spacing_error_m;
  j["place_at_entry"] = place_at_entry;
  j["served_before"] = served_before;
  j["arrivals"] = arrivals;
  j["distance_m"] = distance_m;
  j["odometry_error_m"] = odometry_error_m;
  j["localization_error_mean_m"] = localization_error_mean_m;
  j["localization_error_p95_m"] = localization_error_p95_m;
  j["localization_error_max_m"] = localization_error_max_m;
  j["localization_error_at_counter_m"] = localization_error_at_counter_m;
  j["replans"] = replans;
  j["guard_stops"] = guard_stops;
  j["delivered"] = delivered;
  j["final_state"] = final_state;
  nlohmann::ordered_json states = nlohmann::ordered_json::object();
  for (const auto& [name, t] : state_times) states[name] = t;
  j["state_times_s"] = states;
  return j;
}

Judge::Judge(const Scenario& scenario, double serve_distance_m, social::PersonalSpace space,
             const Pose2& start, TrialResult* result)
    : scenario_(&scenario),
      serve_distance_m_(serve_distance_m),
      space_(std::move(space)),
      result_(result),
      last_pose_(start) {}

void Judge::Localization(const Pose2& estimate, const Pose2& truth) {
  const double err = std::hypot(estimate.x - truth.x, estimate.y - truth.y);
  loc_errors_.push_back(err);
  result_->localization_error_max_m = std::max(result_->localization_error_max_m, err);
}

std::optional<std::string> Judge::Observe(Simulation* sim, bool in_line, int line,
                                          const Pose2& estimate, const Velocity& command,
                                          std::vector<std::string>* log) {
  const Simulation& s = *sim;
  const Pose2 pose = s.TruePose();
  const double step = std::hypot(pose.x - last_pose_.x, pose.y - last_pose_.y);
  result_->distance_m += step;
  last_pose_ = pose;
  // The base translated this cycle: it moved, or had or was commanded a translational velocity
  // (a step refused for a contact moves nothing and zeroes the velocity, but not what it had
  // before nor the command). Turning in place does not count: the base is a cylinder about its
  // turning axis, its rim comes no closer to anybody.
  const double v_now = s.BaseVelocity().v;
  const bool moving = step > kMoved || std::abs(v_before_) > kAtRest ||
                      std::abs(command.v) > kAtRest || std::abs(v_now) > kAtRest;
  v_before_ = v_now;

  const double clearance = s.PersonClearance();
  result_->min_clearance_m = std::min(result_->min_clearance_m, clearance);
  const Neighbours n = NeighboursOf(s, entered_, line);
  if (n.ahead < 0 && n.behind < 0) {
    result_->min_clearance_others_m = std::min(result_->min_clearance_others_m, clearance);
  } else {
    result_->min_clearance_others_m =
        std::min(result_->min_clearance_others_m,
                 s.PersonClearance([&n](int p) { return p != n.ahead && p != n.behind; }));
  }
  if (entered_ && n.ahead >= 0) {
    const double ahead = s.PersonClearance([&n](int p) { return p == n.ahead; });
    result_->min_clearance_ahead_m = result_->min_clearance_ahead_m < 0
                                         ? ahead
                                         : std::min(result_->min_clearance_ahead_m, ahead);
  }

  // A contact that begins while the robot translates is the robot's, one that begins while it
  // stands (or only turns) the person's; the robot driving against someone already touching it
  // is its own as well.
  const bool contact = clearance < kContact || (s.Bumped() && clearance < 0.02);
  const bool robot_contact = contact && moving;
  std::optional<std::string> failure;
  if (robot_contact && !robot_contact_) {
    ++result_->collisions;
    ++result_->robot_collisions;
    failure = "collision with a person at t = " + Fixed(s.Time()) + " s (the robot was moving)";
  } else if (contact && !in_contact_) {
    ++result_->collisions;
    ++result_->person_collisions;
    log->push_back("a person walked into the standing robot");
  }
  in_contact_ = contact;
  robot_contact_ = robot_contact;
  if (failure) return failure;

  if (in_line && !entered_) {
    entered_ = true;
    const Crowd& crowd = s.crowd(line);
    const double robot_s = crowd.ArcLength({pose.x, pose.y});
    int place = 0, cuts = 0;
    for (int m : crowd.LineOrder()) {
      const Pose2 p = crowd.Pose(m);
      const Pose2 spot = crowd.Spot(m);
      const bool joined =
          crowd.IsBeingServed(m) || std::hypot(p.x - spot.x, p.y - spot.y) < kJoinedWithin;
      if (!joined) continue;
      if (crowd.ArcLength({p.x, p.y}) < robot_s) {
        ++place;
      } else {
        ++cuts;
      }
    }
    result_->place_at_entry = place;
    result_->line_cuts = cuts;
    log->push_back("enters line " + scenario_->service_points[line].name + " with " +
                   std::to_string(place) + " people ahead");
    sim->SetRobotInLine(line, place);
    if (cuts > 0) {
      return "line cut: entered ahead of " + std::to_string(cuts) + " people already in line";
    }
  }
  if (entered_ && s.RobotLine() && s.RobotPlace() == 0 &&
      result_->localization_error_at_counter_m < 0) {
    if (s.DistanceToService(*s.RobotLine()) <= serve_distance_m_) {
      result_->localization_error_at_counter_m =
          std::hypot(estimate.x - pose.x, estimate.y - pose.y);
    }
  }
  if (entered_ && s.RobotLine()) {
    result_->served_before = result_->place_at_entry - s.RobotPlace();
    // Spacing, sampled once a second while robot and the person ahead stand still.
    if (s.Time() >= last_spacing_sample_ + 1.0) {
      last_spacing_sample_ = s.Time();
      const Crowd& crowd = s.crowd(*s.RobotLine());
      const std::vector<int> order = crowd.LineOrder();
      const int place = s.RobotPlace();
      if (place > 0 && place <= static_cast<int>(order.size())) {
        const int ahead = order[place - 1];
        const Pose2 a = crowd.Pose(ahead);
        const Pose2 spot = crowd.Spot(ahead);
        const bool settled = std::hypot(a.x - spot.x, a.y - spot.y) < 0.05;
        const Pose2 r{pose.x, pose.y, pose.yaw};
        const Velocity v = s.BaseVelocity();
        if (settled && std::abs(v.v) < 1e-3 && std::abs(v.w) < 1e-3) {
          const double gap = std::hypot(a.x - r.x, a.y - r.y);
          const double want = social::InBetweenDistance(space_, r, a);
          spacing_sum_ += std::abs(gap - want);
          ++spacing_samples_;
        }
      }
    }
  }
  return std::nullopt;
}

std::pair<bool, std::string> Judge::Done(const Simulation& sim, int line) {
  if (scenario_->task == Task::kLine) {
    const double d = sim.DistanceToService(line);
    if (!entered_) return {false, "done without ever standing in line"};
    if (sim.RobotPlace() > 0) {
      return {false, "done with " + std::to_string(sim.RobotPlace()) + " people still ahead"};
    }
    if (d > serve_distance_m_) {
      return {false, "stopped " + Fixed(d, 2) + " m from the point of service" +
                         (sim.crowd(line).NumServers() > 0 ? " (the nearest server)" : "")};
    }
    return {true, "served after " + std::to_string(result_->served_before) + " people"};
  }
  const Pose2 p = sim.TruePose();
  const Pose2& order_at = scenario_->order_at;
  const double d = std::hypot(p.x - order_at.x, p.y - order_at.y);
  result_->delivered = sim.CupInHolder() && d <= kDeliveredWithin;
  if (result_->delivered) {
    return {true,
            "delivered after " + std::to_string(result_->served_before) + " people were served"};
  }
  return {false, "came back " + Fixed(d, 2) + " m from the order place" +
                     (sim.CupInHolder() ? "" : " without a cup")};
}

void Judge::Finish(const Simulation& sim, bool success, const std::string& reason,
                   const std::string& final_state) {
  result_->success = success && result_->robot_collisions == 0 && result_->line_cuts == 0;
  result_->reason = reason;
  result_->time_s = sim.Time();
  result_->arrivals = sim.Arrivals();
  result_->final_state = final_state;
  result_->spacing_error_m = spacing_samples_ > 0 ? spacing_sum_ / spacing_samples_ : 0.0;
  const Pose2 t = sim.TruePose(), o = sim.Odometry();
  result_->odometry_error_m = std::hypot(t.x - o.x, t.y - o.y);
  if (!loc_errors_.empty()) {
    double sum = 0;
    for (const double e : loc_errors_) sum += e;
    result_->localization_error_mean_m = sum / static_cast<double>(loc_errors_.size());
    // The nearest-rank 95th percentile: the smallest error no more than 5 % of the cycles
    // exceeded.
    std::vector<double> sorted = loc_errors_;
    const auto rank =
        static_cast<std::ptrdiff_t>(std::ceil(0.95 * static_cast<double>(sorted.size())) - 1);
    std::nth_element(sorted.begin(), sorted.begin() + rank, sorted.end());
    result_->localization_error_p95_m = sorted[rank];
  }
}

}  // namespace stand_in_line::sim
