#include "stand_in_line/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "stand_in_line/common/format.h"
#include "stand_in_line/perception/person.h"

namespace stand_in_line::sim {
namespace {

namespace fs = std::filesystem;
using behavior::LineState;
using perception::WrapAngle;

constexpr const char* kSection = "robot";
// [m] a person counts as having joined the line once this close to their place in it.
constexpr double kJoinedWithin = 0.3;
// [m] the coffee is delivered when the robot is back this close to where it was ordered.
constexpr double kDeliveredWithin = 1.0;
// [m] a contact: the base's rim within Base::kContactMargin (+1 mm for ray round-off).
constexpr double kContact = Base::kContactMargin + 1e-3;

std::string Fixed(double v, int digits = 1) { return FormatFixed(v, digits); }

}  // namespace

RobotLoopOptions RobotLoopOptions::Load(OptionReader& reader) {
  RobotLoopOptions o;
  reader.Get("perception_period_s", &o.perception_period_s);
  reader.Get("max_detection_range_m", &o.max_detection_range_m);
  reader.Get("turn_in_place_rad", &o.turn_in_place_rad);
  reader.Get("heading_gain", &o.heading_gain);
  reader.Get("distance_gain", &o.distance_gain);
  reader.Get("localization", &o.localization);
  reader.Get("initial_spread_m", &o.initial_spread_m);
  reader.Get("initial_spread_rad", &o.initial_spread_rad);
  reader.Finish();
  o.Validate();
  return o;
}

void RobotLoopOptions::Validate() const {
  RequireInRange(perception_period_s, 0.05, 10.0, kSection, "perception_period_s");
  RequirePositive(max_detection_range_m, kSection, "max_detection_range_m");
  RequireInRange(turn_in_place_rad, 0.0, M_PI, kSection, "turn_in_place_rad");
  RequirePositive(heading_gain, kSection, "heading_gain");
  RequirePositive(distance_gain, kSection, "distance_gain");
  if (localization != "mcl" && localization != "odometry") {
    throw OptionError(std::string(kSection) + ".localization: must be mcl or odometry, got '" +
                      localization + "'");
  }
  RequireNonNegative(initial_spread_m, kSection, "initial_spread_m");
  RequireNonNegative(initial_spread_rad, kSection, "initial_spread_rad");
}

navigation::GoToGoalOptions GoToGoalOptionsOf(const RobotLoopOptions& loop) {
  navigation::GoToGoalOptions o;
  o.turn_in_place_rad = loop.turn_in_place_rad;
  o.heading_gain = loop.heading_gain;
  o.distance_gain = loop.distance_gain;
  return o;
}

behavior::StandInLineTask TaskOf(const Scenario& scenario) {
  behavior::StandInLineTask task;
  for (int i : scenario.Lines()) {
    const ServicePointSpec& sp = scenario.service_points[i];
    behavior::ServicePoint p;
    p.point = Eigen::Vector2d(sp.pose.x, sp.pose.y);
    p.direction = sp.line_direction;
    p.side = ApproachSide(scenario, i);
    const std::vector<int> servers = scenario.Servers(i);
    for (int server : servers) p.servers.push_back(scenario.service_points[server].pose);
    // The expected wait is the people in line times this: with several servers the line moves
    // up that many times as often.
    p.mean_service_s = 0.5 * (sp.service_time_min_s + sp.service_time_max_s) /
                       static_cast<double>(std::max<size_t>(1, servers.size()));
    task.services.push_back(p);
  }
  return task;
}

std::string FindPackageRoot(const std::string& start) {
  std::error_code ec;
  for (fs::path dir = fs::absolute(start.empty() ? "." : start, ec); !dir.empty();
       dir = dir.parent_path()) {
    if (fs::exists(dir / "package.xml", ec)) return dir.string();
    if (dir == dir.parent_path()) break;
  }
  return "";
}

TrialConfig TrialConfig::Load(const std::string& root) {
  const fs::path r(root);
  TrialConfig c;
  {
    OptionReader sim = OptionReader::FromFile((r / "config/sim.yaml").string());
    OptionReader s = sim.Child("simulation");
    c.simulation = SimulationOptions::Load(s);
    OptionReader crowd = sim.Child("crowd");
    c.crowd = CrowdOptions::Load(crowd);
    OptionReader base = sim.Child("base");
    c.base = BaseMotionOptions::Load(base);
    OptionReader loop = sim.Child("robot");
    c.robot_loop = RobotLoopOptions::Load(loop);
    sim.Finish();
  }
  c.perception = perception::PerceptionOptions::LoadFile((r / "config/perception.yaml").string());
  c.navigation = navigation::NavigationOptions::LoadFile((r / "config/navigation.yaml").string());
  {
    OptionReader b = OptionReader::FromFile((r / "config/behavior.yaml").string());
    OptionReader line = b.Child("stand_in_line");
    c.line = behavior::StandInLineOptions::Load(line);
    OptionReader coffee = b.Child("coffee_task");
    c.coffee = behavior::CoffeeTaskOptions::Load(coffee);
    OptionReader model = b.Child("line_model");
    c.line_model = social::LineOptions::Load(model);
    b.Finish();
  }
  c.space = social::PersonalSpace::Load((r / "data/personal_space.yaml").string());
  c.robot = std::make_shared<const RobotModel>(RobotModel::Load(
      (r / "urdf/xavier.urdf").string(), (r / "urdf/xavier_sensors.yaml").string()));
  return c;
}

nlohmann::ordered_json TrialResult::ToJson() const {
  nlohmann::ordered_json j;
  j["seed"] = seed;
  j["success"] = success;
  j["reason"] = reason;
  j["time_s"] = time_s;
  j["collisions"] = collisions;
  j["line_cuts"] = line_cuts;
  j["min_clearance_m"] = min_clearance_m;
  j["spacing_error_m"] = spacing_error_m;
  j["place_at_entry"] = place_at_entry;
  j["served_before"] = served_before;
  j["arrivals"] = arrivals;
  j["distance_m"] = distance_m;
  j["odometry_error_m"] = odometry_error_m;
  j["localization_error_mean_m"] = localization_error_mean_m;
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

Trial::Trial(const Scenario& scenario, const TrialConfig& config, std::uint64_t seed)
    : config_(&config),
      scenario_(scenario),
      base_control_(config.navigation.base_control),
      detector_(config.perception) {
  if (!config.robot) throw std::invalid_argument("Trial: the config has no robot model");
  sim_ = std::make_unique<Simulation>(scenario_, *config.robot, config.simulation, config.crowd,
                                      config.base, config.space, seed);
  lines_ = scenario_.Lines();
  if (lines_.empty()) throw std::invalid_argument("Trial: the scenario has no line to stand in");
  service_ = lines_.front();
  const behavior::StandInLineTask task = TaskOf(scenario_);
  behavior::StandInLine line(config.line, social::LineModel(config.space, config.line_model), task);
  if (scenario_.task == Task::kCoffee) {
    coffee_.emplace(config.coffee, std::move(line));
  } else {
    line_.emplace(std::move(line));
  }
  result_.seed = seed;
  last_pose_ = sim_->TruePose();
  last_odometry_ = sim_->Odometry();
  const social::Pose2& start = scenario_.robot_start;
  if (config.robot_loop.localization == "mcl") {
    navigation::ParticleFilterOptions pf = config.navigation.particle_filter;
    pf.seed = static_cast<std::uint32_t>(seed * 92821 + 7);
    filter_.emplace(scenario_.map, pf);
    filter_->Initialize(start, Eigen::Vector3d(config.robot_loop.initial_spread_m,
                                               config.robot_loop.initial_spread_m,
                                               config.robot_loop.initial_spread_rad));
  }
  navigator_.emplace(scenario_.map, config.navigation.planner, config.navigation.follower,
                     config.navigation.navigator);
}

void Trial::Localize() {
  const RobotPose o = sim_->Odometry();
  // While standing in line the laser strip and sonar see mostly legs, not the map: the filter
  // was measured to drift 0.5-0.8 m there (against 5-8 cm of dead reckoning over the few metres
  // the line takes), so the estimate is carried on by odometry from where the filter left it,
  // and the filter restarts around that pose when the errand navigates again.
  const bool line_phase = LinePhase();
  if (line_phase && !dead_reckoning_) {
    anchor_ = Estimate();
    anchor_odometry_ = o;
    dead_reckoning_ = true;
  } else if (!line_phase && dead_reckoning_) {
    const social::Pose2 here = Estimate();
    dead_reckoning_ = false;
    if (filter_) {
      filter_->Initialize(here, Eigen::Vector3d(config_->robot_loop.initial_spread_m,
                                                config_->robot_loop.initial_spread_m,
                                                config_->robot_loop.initial_spread_rad));
    }
  }
  if (filter_ && !dead_reckoning_) {
    filter_->Predict({last_odometry_.x, last_odometry_.y, last_odometry_.yaw}, {o.x, o.y, o.yaw});
    filter_->Update(sim_->Ranges());
  }
  last_odometry_ = o;
  const social::Pose2 e = Estimate();
  const RobotPose t = sim_->TruePose();
  const double err = std::hypot(e.x - t.x, e.y - t.y);
  loc_error_sum_ += err;
  ++loc_samples_;
  result_.localization_error_max_m = std::max(result_.localization_error_max_m, err);
}

social::Pose2 Trial::Estimate() const {
  if (dead_reckoning_) {
    const RobotPose o = sim_->Odometry();
    return navigation::DeadReckon(
        anchor_, {anchor_odometry_.x, anchor_odometry_.y, anchor_odometry_.yaw}, {o.x, o.y, o.yaw});
  }
  if (filter_) return filter_->Estimate().pose;
  const RobotPose o = sim_->Odometry();
  return {o.x, o.y, o.yaw};
}

Trial::~Trial() = default;

void Trial::Perceive(behavior::StandInLineInput* in) {
  std::vector<double> view = sim_->View();
  if (view != detected_view_) {
    const Simulation::StereoFrame frame = sim_->RenderStereo();
    detected_ =
        detector_.Detect(frame.images.left, frame.images.right, frame.calibration, frame.mount);
    detected_camera_offset_ = frame.camera_offset;
    detected_view_ = std::move(view);
  }
  const perception::DetectionResult& det = detected_;
  const social::Pose2 pose = Estimate();  // the robot's own estimate of where it stands
  // The detector's frame: the floor under the left camera, axes along base_link.
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double ox = detected_camera_offset_.x(), oy = detected_camera_offset_.y();
  in->people.clear();
  for (const perception::DetectedPerson& p : det.people) {
    if (std::hypot(p.x, p.y) > config_->robot_loop.max_detection_range_m) continue;
    in->people.push_back(
        perception::Transformed(p, pose.x + c * ox - s * oy, pose.y + s * ox + c * oy, pose.yaw));
  }
  in->fresh_detection = true;
  in->detection_time = sim_->Time();  // the frame's time (RenderStereo's)
  if (state_.find("look") != std::string::npos) {
    std::string seen = "detected " + std::to_string(in->people.size()) + ":";
    for (const auto& p : in->people) {
      seen += " (" + Fixed(p.x, 2) + ", " + Fixed(p.y, 2) + ", " + Fixed(p.facing * 180 / M_PI, 0) +
              " deg)";
    }
    seen += "; truth:";
    for (const SimPerson& p : sim_->People()) {
      if (p.role == SimPerson::Role::kLeft) continue;
      seen += " (" + Fixed(p.spec.x, 2) + ", " + Fixed(p.spec.y, 2) + ", " +
              Fixed(p.spec.facing * 180 / M_PI, 0) + " deg)";
    }
    Log(seen);
  }
}

behavior::StandInLineInput Trial::Sense() {
  behavior::StandInLineInput in;
  in.time = sim_->Time();
  Localize();
  in.robot = Estimate();
  in.ranges = sim_->Ranges();
  in.answer = sim_->TakeAnswer();
  in.servers_free = sim_->ServersFree(service_);
  // The camera runs at the perception period while the robot is at the line, not during the
  // errand's navigation legs; which camera, behavior::CameraFor says (while it orders and thanks
  // none is rendered: a stereo pair and its detection were 10 % of a coffee run's CPU there).
  holder_frame_ = false;
  if (script || !LinePhase()) {
    next_perception_ = sim_->Time();  // the first frame comes as soon as it is needed
  } else if (sim_->Time() + 1e-9 >= next_perception_) {
    next_perception_ += config_->robot_loop.perception_period_s;
    const behavior::CoffeeCamera camera =
        coffee_ ? behavior::CameraFor(coffee_->state()) : behavior::CoffeeCamera::kStereo;
    if (camera == behavior::CoffeeCamera::kStereo) Perceive(&in);
    holder_frame_ = camera == behavior::CoffeeCamera::kCupHolder;
  }
  return in;
}

bool Trial::LinePhase() const { return !coffee_ || AtLine(coffee_->state()); }

bool Trial::DriveTo(const social::Pose2& goal, double* v, double* w) const {
  navigation::Velocity2 command;
  const bool at =
      navigation::GoToGoal(GoToGoalOptionsOf(config_->robot_loop), Estimate(), goal, &command);
  *v = command.v;
  *w = command.w;
  return at;
}

bool Trial::Navigate(const social::Pose2& goal, double* v, double* w) {
  const social::Pose2 pose = Estimate();
  if (!nav_goal_ || std::hypot(nav_goal_->x - goal.x, nav_goal_->y - goal.y) > 0.05 ||
      std::abs(WrapAngle(nav_goal_->yaw - goal.yaw)) > 0.05) {
    nav_goal_ = goal;
    nav_failed_ = false;
    const navigation::Plan& plan = navigator_->SetGoal(goal, true, pose, sim_->Time());
    Log("navigation: planned " + Fixed(plan.length_m, 1) + " m to (" + Fixed(goal.x, 2) + ", " +
        Fixed(goal.y, 2) + ")" + (plan.message.empty() ? "" : ": " + plan.message));
  }
  navigation::NavigatorInput in;
  in.time = sim_->Time();
  in.pose = pose;
  in.readings = sim_->Ranges();
  in.base_blocked = blocked_;
  const navigation::NavigatorOutput out = navigator_->Step(in);
  if (out.replanned) {
    ++result_.replans;
    Log("navigation: re-planned" + (out.message.empty() ? "" : ": " + out.message));
  }
  if (out.failed || navigator_->State() == navigation::NavState::kFailed) {
    if (!nav_failed_) Log("navigation: failed: " + out.message);
    nav_failed_ = true;
  }
  *v = out.velocity.v;
  *w = out.velocity.w;
  return out.arrived || navigator_->State() == navigation::NavState::kArrived;
}

void Trial::Act(const std::optional<social::Pose2>& goal,
                const std::optional<behavior::Velocity>& velocity,
                const std::optional<behavior::PanTilt>& pan_tilt,
                const std::optional<std::string>& speech) {
  if (speech) {
    Log("says \"" + *speech + "\"");
    sim_->Say(*speech);
  }
  if (pan_tilt) sim_->CommandPanTilt(pan_tilt->pan, -pan_tilt->tilt);  // URDF: + = down
  double v = 0, w = 0;
  arrived_ = false;
  if (velocity) {
    v = velocity->v;
    w = velocity->w;
  } else if (goal && use_navigator_) {
    arrived_ = Navigate(*goal, &v, &w);
  } else if (goal) {
    arrived_ = DriveTo(*goal, &v, &w);
  }
  if (!use_navigator_ && nav_goal_) {
    navigator_->Cancel();
    nav_goal_.reset();
  }
  // Base control is the last guard: every command goes through it (issue 5 §2).
  const navigation::BaseControlOutput guarded =
      base_control_.Step(sim_->Time(), {v, w}, sim_->Ranges(), sim_->Time(), sim_->Bumped());
  blocked_ = guarded.blocked;
  if (guarded.blocked) ++result_.guard_stops;
  sim_->Command(guarded.velocity.v, guarded.velocity.w);
}

void Trial::AddStateTime() {
  if (state_.empty()) return;
  const double spent = sim_->Time() - state_since_;
  for (auto& [name, time] : result_.state_times) {
    if (name == state_) {
      time += spent;
      return;
    }
  }
  result_.state_times.emplace_back(state_, spent);
}

void Trial::Log(const std::string& text) { result_.log.emplace_back(sim_->Time(), text); }

void Trial::End(bool success, const std::string& reason) {
  if (ended_) return;
  ended_ = true;
  Log(std::string(success ? "success: " : "failure: ") + reason);
  result_.success = success && result_.collisions == 0 && result_.line_cuts == 0;
  result_.reason = reason;
  result_.time_s = sim_->Time();
  result_.arrivals = sim_->Arrivals();
  result_.final_state = state_;
  result_.spacing_error_m = spacing_samples_ > 0 ? spacing_sum_ / spacing_samples_ : 0.0;
  const RobotPose t = sim_->TruePose(), o = sim_->Odometry();
  result_.odometry_error_m = std::hypot(t.x - o.x, t.y - o.y);
  result_.localization_error_mean_m = loc_samples_ > 0 ? loc_error_sum_ / loc_samples_ : 0.0;
  AddStateTime();
  Record();
}

void Trial::Judge(bool in_line_state) {
  const Simulation& s = *sim_;
  const RobotPose pose = s.TruePose();
  result_.distance_m += std::hypot(pose.x - last_pose_.x, pose.y - last_pose_.y);
  last_pose_ = pose;

  const double clearance = s.PersonClearance();
  result_.min_clearance_m = std::min(result_.min_clearance_m, clearance);
  const bool contact = clearance < kContact || (s.Bumped() && clearance < 0.02);
  if (contact && !in_contact_) {
    ++result_.collisions;
    End(false, "collision with a person at t = " + Fixed(s.Time()) + " s");
    return;
  }
  in_contact_ = contact;

  if (in_line_state && !entered_) {
    entered_ = true;
    const int c = service_;  // the line the behaviour chose
    const Crowd& crowd = s.crowd(c);
    const double robot_s = crowd.ArcLength({pose.x, pose.y});
    int place = 0, cuts = 0;
    for (int m : crowd.LineOrder()) {
      const social::Pose2 p = crowd.Pose(m);
      const social::Pose2 spot = crowd.Spot(m);
      const bool joined =
          crowd.IsBeingServed(m) || std::hypot(p.x - spot.x, p.y - spot.y) < kJoinedWithin;
      if (!joined) continue;
      if (crowd.ArcLength({p.x, p.y}) < robot_s) {
        ++place;
      } else {
        ++cuts;
      }
    }
    result_.place_at_entry = place;
    result_.line_cuts = cuts;
    Log("enters line " + scenario_.service_points[c].name + " with " + std::to_string(place) +
        " people ahead");
    sim_->SetRobotInLine(c, place);
    if (cuts > 0) {
      End(false, "line cut: entered ahead of " + std::to_string(cuts) + " people already in line");
      return;
    }
  }
  if (entered_ && s.RobotLine() && s.RobotPlace() == 0 &&
      result_.localization_error_at_counter_m < 0) {
    if (s.DistanceToService(*s.RobotLine()) <= config_->simulation.serve_distance_m) {
      const social::Pose2 e = Estimate();
      result_.localization_error_at_counter_m = std::hypot(e.x - pose.x, e.y - pose.y);
    }
  }
  if (entered_ && s.RobotLine()) {
    result_.served_before = result_.place_at_entry - s.RobotPlace();
    // Spacing, sampled once a second while robot and the person ahead stand still.
    if (s.Time() >= last_spacing_sample_ + 1.0) {
      last_spacing_sample_ = s.Time();
      const Crowd& crowd = s.crowd(*s.RobotLine());
      const std::vector<int> order = crowd.LineOrder();
      const int place = s.RobotPlace();
      if (place > 0 && place <= static_cast<int>(order.size())) {
        const int ahead = order[place - 1];
        const social::Pose2 a = crowd.Pose(ahead);
        const social::Pose2 spot = crowd.Spot(ahead);
        const bool settled = std::hypot(a.x - spot.x, a.y - spot.y) < 0.05;
        const social::Pose2 r{pose.x, pose.y, pose.yaw};
        const Velocity v = s.BaseVelocity();
        if (settled && std::abs(v.v) < 1e-3 && std::abs(v.w) < 1e-3) {
          const double gap = std::hypot(a.x - r.x, a.y - r.y);
          const double want = social::InBetweenDistance(config_->space, r, a);
          spacing_sum_ += std::abs(gap - want);
          ++spacing_samples_;
        }
      }
    }
  }
}

void Trial::Record() {
  if (trace_every_ <= 0 || (sim_->Time() + 1e-9 < next_trace_ && !ended_)) return;
  next_trace_ = sim_->Time() + trace_every_;
  TraceFrame f;
  f.time = sim_->Time();
  f.robot = sim_->TruePose();
  f.state = state_;
  for (const SimPerson& p : sim_->People()) {
    if (p.role == SimPerson::Role::kLeft) continue;
    const std::vector<int> order = sim_->crowd(p.line).LineOrder();
    const bool in_line = p.role == SimPerson::Role::kInLine &&
                         std::find(order.begin(), order.end(), p.member) != order.end();
    f.people.push_back(
        {p.spec.x, p.spec.y, p.spec.facing, in_line, p.role == SimPerson::Role::kBystander});
  }
  trace_.push_back(std::move(f));
}

bool Trial::Step() {
  if (ended_) return false;
  if (sim_->Time() >= scenario_.time_limit_s) {
    std::string why =
        "time limit of " + Fixed(scenario_.time_limit_s, 0) + " s reached in " + state_;
    End(false, why);
    return false;
  }
  const behavior::StandInLineInput in = Sense();
  std::string state;
  bool in_line = false, done = false, failed = false;
  std::string reason, why;    // the outcome's reason; what the log says of a new state
  std::optional<int> server;  // the server of a line feeding several the robot goes to
  if (script) {
    const ScriptCommand c = script(*this);
    Act(c.goal, c.velocity, std::nullopt, std::nullopt);
    state = c.state;
    service_ = std::clamp(c.service, 0, sim_->NumLines() - 1);
    in_line = c.in_line;
    done = c.done;
    server = c.server;
  } else if (line_) {
    const behavior::StandInLineOutput out = line_->Step(in);
    Act(out.goal, out.velocity, out.pan_tilt, out.speech);
    state = out.state_name;
    service_ = LineIndex(out.service);
    server = out.server;
    in_line = InLineState(out.state);
    done = out.done;
    failed = out.failed;
    reason = out.reason;
    why = reason;
  } else {
    behavior::CoffeeTaskInput cin;
    cin.sensing = in;
    if (!order_given_) {
      cin.order = behavior::Order{scenario_.order_at, "coffee"};
      order_given_ = true;
    }
    cin.navigation_arrived = arrived_;
    cin.navigation_failed = nav_failed_;
    cin.speech_done = !sim_->Speaking();
    if (holder_frame_) cin.camera = sim_->RenderHolderView();
    const behavior::CoffeeTaskOutput out = coffee_->Step(cin);
    use_navigator_ = out.state == behavior::CoffeeState::kNavigateToCounter ||
                     out.state == behavior::CoffeeState::kNavigateBack;
    Act(out.goal, out.velocity, out.pan_tilt, out.speech);
    state = out.state_name;
    const behavior::CoffeeState cs = out.state;
    in_line =
        (cs == behavior::CoffeeState::kStandInLine && out.line && InLineState(out.line->state)) ||
        cs == behavior::CoffeeState::kPlaceOrder || cs == behavior::CoffeeState::kWaitForCup ||
        cs == behavior::CoffeeState::kThank;
    if (out.line) {
      state += "/" + out.line->state_name;
      service_ = LineIndex(out.line->service);
      if (cs == behavior::CoffeeState::kStandInLine) server = out.line->server;
    }
    done = out.done;
    failed = out.failed;
    reason = out.reason;
    why = out.line && cs == behavior::CoffeeState::kStandInLine ? out.line->reason : out.reason;
    if (entered_ && sim_->RobotLine() && cs == behavior::CoffeeState::kNavigateBack) {
      sim_->SetRobotInLine(std::nullopt, 0);  // served: leaves the line, the next one moves up
    }
  }
  if (state != state_) {
    AddStateTime();
    state_ = state;
    state_since_ = sim_->Time();
    Log(state + ": " + why);
  }

  if (server && entered_ && sim_->RobotLine() && !sim_->RobotServer()) {
    GoToServer(*server);
    if (ended_) return false;
  }
  sim_->Step();
  Judge(in_line);
  if (ended_) return false;
  if (on_step) on_step(*this);
  Record();

  if (failed) {
    End(false, "the behaviour failed: " + reason);
    return false;
  }
  if (done) {
    const RobotPose p = sim_->TruePose();
    if (line_) {
      const double d = sim_->DistanceToService(service_);
      if (!entered_) {
        End(false, "done without ever standing in line");
      } else if (sim_->RobotPlace() > 0) {
        End(false, "done with " + std::to_string(sim_->RobotPlace()) + " people still ahead");
      } else if (d > config_->simulation.serve_distance_m) {
        End(false, "stopped " + Fixed(d, 2) + " m from the point of service" +
                       (sim_->crowd(service_).NumServers() > 0 ? " (the nearest server)" : ""));
      } else {
        End(true, "served after " + std::to_string(result_.served_before) + " people");
      }
    } else {
      const double d = std::hypot(p.x - scenario_.order_at.x, p.y - scenario_.order_at.y);
      result_.delivered = sim_->CupInHolder() && d <= kDeliveredWithin;
      End(result_.delivered,
          result_.delivered
              ? "delivered after " + std::to_string(result_.served_before) + " people were served"
              : "came back " + Fixed(d, 2) + " m from the order place" +
                    (sim_->CupInHolder() ? "" : " without a cup"));
    }
    return false;
  }
  return true;
}

int Trial::LineIndex(int service) const {
  return lines_.at(std::clamp(service, 0, static_cast<int>(lines_.size()) - 1));
}

void Trial::GoToServer(int server) {
  if (const std::optional<std::string> why = sim_->ServerRefusal(server)) {
    End(false, "went to " + *why);
    return;
  }
  const ServicePointSpec& line = scenario_.service_points[*sim_->RobotLine()];
  Log("leaves the head of line " + line.name + " for server " + line.feeds[server]);
  sim_->SetRobotAtServer(server);
}

TrialResult Trial::Run() {
  while (Step()) {
  }
  return result_;
}

}  // namespace stand_in_line::sim
