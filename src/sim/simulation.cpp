#include "stand_in_line/sim/simulation.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "stand_in_line/common/format.h"
#include "stand_in_line/common/geometry.h"
#include "stand_in_line/navigation/grid_planner.h"
#include "stand_in_line/perception/person.h"
#include "stand_in_line/sim/map_boxes.h"

namespace stand_in_line::sim {
namespace {

constexpr const char* kSection = "simulation";
// [m] the cup holder's radius (urdf/xavier.urdf), and the pan-tilt head's about the tilt axis:
// its two cameras sit 0.10 m either side of their midpoint (the URDF gives the head no geometry;
// chosen to hold both camera bodies).
constexpr double kCupHolderRadius = 0.05;
constexpr double kHeadRadius = 0.15;

ServiceLine LineOf(const Scenario& scenario, int index) {
  const ServicePointSpec& sp = scenario.service_points[index];
  ServiceLine line;
  line.service = sp.pose;
  line.direction = sp.line_direction;
  line.path = sp.line_path;
  line.leave_side = -ApproachSide(scenario, index);
  for (int server : scenario.Servers(index)) {
    line.servers.push_back(scenario.service_points[server].pose);
  }
  return line;
}

bool Contains(std::string text, const std::string& what) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text.find(what) != std::string::npos;
}

int Words(const std::string& text) {
  std::istringstream s(text);
  int n = 0;
  for (std::string w; s >> w;) ++n;
  return n;
}

}  // namespace

SimulationOptions SimulationOptions::Load(OptionReader& reader) {
  SimulationOptions o;
  reader.Get("control_period_s", &o.control_period_s);
  reader.Get("camera_width", &o.camera_width);
  reader.Get("camera_height", &o.camera_height);
  reader.Get("camera_fx", &o.camera_fx);
  reader.Get("supersampling", &o.supersampling);
  reader.Get("renderer", &o.renderer);
  reader.Get("image_noise_stddev", &o.image_noise_stddev);
  reader.Get("pan_tilt_rate_radps", &o.pan_tilt_rate_radps);
  reader.Get("warmup_s", &o.warmup_s);
  reader.Get("initial_spacing_m", &o.initial_spacing_m);
  reader.Get("arrival_distance_m", &o.arrival_distance_m);
  reader.Get("speech_words_per_s", &o.speech_words_per_s);
  reader.Get("answer_delay_s", &o.answer_delay_s);
  reader.Get("ask_range_m", &o.ask_range_m);
  reader.Get("cup_delay_min_s", &o.cup_delay_min_s);
  reader.Get("cup_delay_max_s", &o.cup_delay_max_s);
  reader.Get("serve_distance_m", &o.serve_distance_m);
  reader.Get("cup_size_m", &o.cup_size_m);
  reader.Finish();
  o.Validate();
  return o;
}

void SimulationOptions::Validate() const {
  RequireInRange(control_period_s, 0.01, 1.0, kSection, "control_period_s");
  RequireInRange(camera_width, 16, 4096, kSection, "camera_width");
  RequireInRange(camera_height, 16, 4096, kSection, "camera_height");
  RequirePositive(camera_fx, kSection, "camera_fx");
  RequireInRange(supersampling, 1, 8, kSection, "supersampling");
  if (renderer != "analytic" && renderer != "bullet") {
    throw OptionError(std::string(kSection) + ".renderer: must be 'analytic' or 'bullet', got '" +
                      renderer + "'");
  }
  RequireInRange(image_noise_stddev, 0.0, 50.0, kSection, "image_noise_stddev");
  RequirePositive(pan_tilt_rate_radps, kSection, "pan_tilt_rate_radps");
  RequireNonNegative(warmup_s, kSection, "warmup_s");
  RequireInRange(initial_spacing_m, 0.3, 3.0, kSection, "initial_spacing_m");
  RequireNonNegative(arrival_distance_m, kSection, "arrival_distance_m");
  RequirePositive(speech_words_per_s, kSection, "speech_words_per_s");
  RequireNonNegative(answer_delay_s, kSection, "answer_delay_s");
  RequirePositive(ask_range_m, kSection, "ask_range_m");
  RequireNonNegative(cup_delay_min_s, kSection, "cup_delay_min_s");
  RequireOption(cup_delay_max_s >= cup_delay_min_s, kSection, "cup_delay_max_s",
                "must be >= cup_delay_min_s", cup_delay_max_s);
  RequirePositive(serve_distance_m, kSection, "serve_distance_m");
  RequireInRange(cup_size_m, 0.02, 0.3, kSection, "cup_size_m");
}

int ApproachSide(const Scenario& scenario, int index) {
  const ServicePointSpec& sp = scenario.service_points.at(index);
  return social::SideOfLine(Xy(sp.pose), sp.line_direction, Xy(scenario.robot_start));
}

Simulation::Simulation(const Scenario& scenario, const RobotModel& robot, SimulationOptions options,
                       CrowdOptions crowd, BaseMotionOptions base, social::PersonalSpace space,
                       std::uint64_t seed)
    : scenario_(scenario),
      robot_(&robot),
      options_(std::move(options)),
      rng_(static_cast<std::uint32_t>(seed * 2654435761ULL + 17)),
      body_rng_(static_cast<std::uint32_t>(seed * 40503ULL + 29)),
      base_(
          robot,
          [&] {
            base.seed = static_cast<std::uint32_t>(seed * 7919 + 3);
            return base;
          }(),
          Pose2{scenario.robot_start.x, scenario.robot_start.y, scenario.robot_start.yaw}),
      sensors_(robot, static_cast<std::uint32_t>(seed * 104729 + 5)) {
  options_.Validate();
  // A scenario that cannot be (people in walls or on each other, a line through a wall) is
  // refused before a trial blames the robot for it, with this simulator's spacing and robot.
  scenario_.Check({options_.initial_spacing_m, robot.BaseRadius()});
  // The scenario's people settings override the crowd options they share.
  crowd.facing_jitter_deg = scenario_.people.facing_jitter_deg;
  AddMapBoxes(scenario_.map, &world_);

  calibration_.width = options_.camera_width;
  calibration_.height = options_.camera_height;
  calibration_.fx = calibration_.fy = options_.camera_fx;
  calibration_.cx = options_.camera_width / 2.0;
  calibration_.cy = options_.camera_height / 2.0;
  calibration_.baseline = robot.StereoBaseline();
  render_options_.lighting = scenario_.lighting;
  render_options_.seed = static_cast<std::uint32_t>(seed * 31 + 1);
  render_options_.noise_stddev = options_.image_noise_stddev;
  render_options_.parallel = false;  // trials run in parallel instead (--jobs)
  render_options_.supersampling = options_.supersampling;
  render_options_.backend =
      options_.renderer == "bullet" ? RenderBackend::kBulletRayCast : RenderBackend::kAnalytic;

  // Served people leave through free floor, not through the map's walls: the planner's clearance
  // map, for a person (0.27 m: the widest drawn shoulders, 0.26 m, and 1 cm; a bag at the hip
  // may brush a wall) instead of the robot.
  navigation::GridPlannerOptions person;
  person.robot_radius_m = 0.27;
  person.inflation_margin_m = 0.0;
  const auto walls = std::make_shared<navigation::GridPlanner>(scenario_.map, person);
  for (int c = 0; c < static_cast<int>(scenario_.service_points.size()); ++c) {
    const ServicePointSpec& sp = scenario_.service_points[c];
    if (!IsLine(c) && sp.people_in_line > 0) {  // (Scenario::Load rejects it; a built one may not)
      throw std::invalid_argument("service point '" + sp.name +
                                  "' is fed by another line and cannot have people in line");
    }
    CrowdOptions o = crowd;
    o.service_time_min_s = sp.service_time_min_s;
    o.service_time_max_s = sp.service_time_max_s;
    ServiceLine line = LineOf(scenario_, c);
    line.path_free = [walls](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return walls->PathClear({a, b});
    };
    crowds_.push_back(
        std::make_unique<Crowd>(o, space, line, static_cast<std::uint32_t>(seed * 613 + c)));
    world_index_.emplace_back();
    for (int k = 0; k < sp.people_in_line; ++k) {
      bool backwards = false;
      PersonSpec spec = RandomPerson(&backwards);
      if (std::find(sp.backwards.begin(), sp.backwards.end(), k) != sp.backwards.end()) {
        backwards = true;
      }
      const Eigen::Vector2d p = PointAlongLine(sp, k * options_.initial_spacing_m);
      const Eigen::Vector2d q =
          PointAlongLine(sp, std::max(0.0, (k - 1) * options_.initial_spacing_m));
      spec.x = p.x();
      spec.y = p.y();
      spec.facing = k == 0 ? sp.pose.yaw : std::atan2(q.y() - p.y(), q.x() - p.x());
      AddToLine(c, spec, backwards);
    }
  }
  for (const Pose2& b : scenario_.bystanders) {
    bool backwards = false;
    const PersonSpec spec = RandomPerson(&backwards);
    const int member = crowds_[0]->AddBystander(spec, b);
    world_index_[0].push_back(world_.AddPerson(crowds_[0]->Spec(member)));
    people_.push_back({0, member, crowds_[0]->Spec(member), SimPerson::Role::kBystander, false});
  }

  // The initial line settles (people step to their personal-space spacing) before time 0.
  for (auto& c : crowds_) c->SetServing(false, 0.0);
  for (double t = -options_.warmup_s; t < -1e-9; t += options_.control_period_s) {
    for (auto& c : crowds_) c->Step(t, options_.control_period_s);
  }
  for (auto& c : crowds_) c->SetServing(true, 0.0);  // the head's service starts at time 0
  SyncWorld();

  // Arrival times: a Poisson process from start_s to the time limit, plus the fixed ones.
  arrival_times_ = scenario_.arrivals.times_s;
  if (scenario_.arrivals.rate_per_min > 0.0) {
    std::exponential_distribution<double> gap(scenario_.arrivals.rate_per_min / 60.0);
    for (double t = scenario_.arrivals.start_s + gap(rng_); t < scenario_.time_limit_s;
         t += gap(rng_)) {
      arrival_times_.push_back(t);
    }
  }
  std::sort(arrival_times_.begin(), arrival_times_.end());
  Sense();
}

Simulation::~Simulation() = default;

PersonSpec Simulation::RandomPerson(bool* backwards) {
  const PeopleVariation& v = scenario_.people;
  const auto uniform = [this](double lo, double hi) {
    return hi > lo ? std::uniform_real_distribution<double>(lo, hi)(rng_) : lo;
  };
  PersonSpec spec;
  // The bodies come from a stream of their own: the crowd's draws do not depend on them.
  DrawBody(v, &body_rng_, &spec);
  *backwards = uniform(0.0, 1.0) < v.backward_fraction;
  return spec;
}

void Simulation::AddToLine(int line, const PersonSpec& spec, bool backwards) {
  const int member = crowds_[line]->AddToLine(spec, backwards ? M_PI : 0.0);
  const int index = world_.AddPerson(crowds_[line]->Spec(member));
  if (static_cast<int>(world_index_[line].size()) != member) {
    throw std::logic_error("Simulation: crowd and world indices diverged");
  }
  world_index_[line].push_back(index);
  people_.push_back(
      {line, member, crowds_[line]->Spec(member), SimPerson::Role::kInLine, backwards});
}

int Simulation::ShortestLine() const {
  int best = 0;
  size_t best_n = std::numeric_limits<size_t>::max();
  for (int c = 0; c < NumLines(); ++c) {
    if (!IsLine(c)) continue;  // a fed server: people queue in the line that feeds it
    const size_t n = crowds_[c]->LineOrder().size() + (robot_line_ == c ? 1 : 0);
    if (n < best_n) {
      best_n = n;
      best = c;
    }
  }
  return best;
}

bool Simulation::ClearToAppear(const Eigen::Vector2d& at) const {
  // [m] a body's half-width with its arms and a bag, and the gap kept to it.
  constexpr double kBody = 0.35, kGap = 0.15;
  const Pose2 robot = base_.TruePose();
  if (std::hypot(at.x() - robot.x, at.y() - robot.y) < robot_->BaseRadius() + kBody + kGap) {
    return false;
  }
  for (const SimPerson& q : people_) {
    if (q.role == SimPerson::Role::kLeft) continue;
    if (std::hypot(at.x() - q.spec.x, at.y() - q.spec.y) < 2.0 * kBody + kGap) return false;
  }
  return true;
}

bool Simulation::Arrive() {
  const int line = ShortestLine();
  Eigen::Vector2d from;
  if (scenario_.arrivals.from) {
    from = *scenario_.arrivals.from;
    if (!ClearToAppear(from)) return false;
  } else {
    const ServicePointSpec& geometry = scenario_.service_points[line];
    const double n =
        static_cast<double>(crowds_[line]->LineOrder().size()) + (robot_line_ == line ? 1.0 : 0.0);
    double s = n * options_.initial_spacing_m + options_.arrival_distance_m;
    from = PointAlongLine(geometry, s);
    // Not inside a wall: come closer along the line until on free floor.
    while (s > 0.0 && scenario_.map.StateAt(from) != navigation::CellState::kFree) {
      s = std::max(0.0, s - 0.25);
      from = PointAlongLine(geometry, s);
    }
    // Nor on the robot or on somebody (someone walking in from out of view would have walked
    // round them): up to 2 m closer to the end on free floor, else the arrival waits.
    const double farthest = s;
    while (!ClearToAppear(from) || scenario_.map.StateAt(from) != navigation::CellState::kFree) {
      s -= 0.25;
      if (s < farthest - 2.0 || s < 0.0) return false;
      from = PointAlongLine(geometry, s);
    }
  }
  bool backwards = false;
  PersonSpec spec = RandomPerson(&backwards);
  spec.x = from.x();
  spec.y = from.y();
  AddToLine(line, spec, backwards);
  ++arrivals_;
  return true;
}

void Simulation::Command(double v, double w) { base_.Command(v, w); }

void Simulation::CommandPanTilt(double pan, double tilt) {
  const JointLimits& p = robot_->PanLimits();
  const JointLimits& t = robot_->TiltLimits();
  pan_target_ = std::isfinite(pan) ? std::clamp(pan, p.lower, p.upper) : pan_target_;
  tilt_target_ = std::isfinite(tilt) ? std::clamp(tilt, t.lower, t.upper) : tilt_target_;
}

void Simulation::Say(const std::string& text) {
  speech_end_ = time_ + Words(text) / options_.speech_words_per_s;
  const Pose2 pose = base_.TruePose();
  if (OrdersCoffee(text) && !OrderRefusal()) {
    order_taken_ = true;
    const double lo = options_.cup_delay_min_s, hi = options_.cup_delay_max_s;
    cup_time_ = speech_end_ + (hi > lo ? std::uniform_real_distribution<double>(lo, hi)(rng_) : lo);
  }
  if (Contains(text, "in line")) {
    // The nearest person in front of the robot answers whether they are in line.
    int asked = -1;
    double best = options_.ask_range_m;
    for (int i = 0; i < static_cast<int>(people_.size()); ++i) {
      const PersonSpec& s = people_[i].spec;
      const double d = std::hypot(s.x - pose.x, s.y - pose.y);
      const double b = WrapAngle(std::atan2(s.y - pose.y, s.x - pose.x) - pose.yaw);
      if (people_[i].role != SimPerson::Role::kLeft && d < best && std::abs(b) < M_PI / 4) {
        best = d;
        asked = i;
      }
    }
    if (asked >= 0) {
      const SimPerson& p = people_[asked];
      const std::vector<int> order = crowds_[p.line]->LineOrder();
      const bool in_line = p.role == SimPerson::Role::kInLine &&
                           std::find(order.begin(), order.end(), p.member) != order.end();
      pending_answer_ = in_line ? behavior::Answer::kYes : behavior::Answer::kNo;
      answer_time_ = speech_end_ + options_.answer_delay_s;
    }
  }
}

behavior::Answer Simulation::TakeAnswer() {
  if (pending_answer_ == behavior::Answer::kNone || time_ < answer_time_) {
    return behavior::Answer::kNone;
  }
  const behavior::Answer a = pending_answer_;
  pending_answer_ = behavior::Answer::kNone;
  return a;
}

void Simulation::SetRobotInLine(std::optional<int> line, int place) {
  if (line && (*line < 0 || *line >= NumLines())) {
    throw std::out_of_range("Simulation::SetRobotInLine: no line " + std::to_string(*line));
  }
  robot_line_ = line;
  robot_place_ = std::max(0, place);
  robot_server_.reset();
  const Pose2 p = base_.TruePose();
  for (int c = 0; c < NumLines(); ++c) {
    crowds_[c]->SetRobotAtServer(std::nullopt);
    crowds_[c]->SetRobot(Pose2{p.x, p.y, p.yaw}, robot_line_ == c, robot_place_,
                         robot_->BaseRadius());
  }
}

int Simulation::RobotPlace() const { return robot_line_ ? crowds_[*robot_line_]->RobotPlace() : 0; }

void Simulation::SetRobotAtServer(std::optional<int> server) {
  if (server && (!robot_line_ || *server < 0 || *server >= crowds_[*robot_line_]->NumServers())) {
    throw std::out_of_range("Simulation::SetRobotAtServer: the robot's line has no server " +
                            std::to_string(*server));
  }
  robot_server_ = server;
  if (robot_line_) crowds_[*robot_line_]->SetRobotAtServer(server);
}

bool Simulation::OrdersCoffee(const std::string& text) { return Contains(text, "coffee"); }

std::optional<std::string> Simulation::OrderRefusal() const {
  if (order_taken_) return std::string("already taken");
  if (!robot_line_) return std::string("the robot is in no line");
  if (const int ahead = RobotPlace(); ahead != 0) {
    return std::to_string(ahead) + (ahead == 1 ? " person is" : " people are") +
           " still ahead of the robot";
  }
  const double d = DistanceToService(*robot_line_);
  if (d > options_.serve_distance_m) {
    return "the robot is " + FormatFixed(d, 2) + " m from the point of service (served within " +
           FormatFixed(options_.serve_distance_m, 2) + " m)";
  }
  return std::nullopt;
}

std::optional<std::string> Simulation::ServerRefusal(int server) const {
  if (!robot_line_) return "server " + std::to_string(server) + " while in no line";
  const ServicePointSpec& line = scenario_.service_points[*robot_line_];
  if (server < 0 || server >= static_cast<int>(line.feeds.size())) {
    return "server " + std::to_string(server) + ", which line " + line.name + " does not have";
  }
  if (RobotPlace() > 0) {
    return "server " + line.feeds[server] + " with " + std::to_string(RobotPlace()) +
           " people still ahead";
  }
  if (!crowds_[*robot_line_]->ServerFree(server)) {
    return "server " + line.feeds[server] + " while someone else was there";
  }
  return std::nullopt;
}

std::vector<bool> Simulation::ServersFree(int line) const {
  const Crowd& c = *crowds_.at(line);
  std::vector<bool> free(c.NumServers());
  for (int s = 0; s < c.NumServers(); ++s) free[s] = c.ServerFree(s);
  return free;
}

bool Simulation::IsLine(int line) const { return !scenario_.IsFed(line); }

double Simulation::DistanceToService(int line) const {
  const Pose2 p = base_.TruePose();
  const ServicePointSpec& sp = scenario_.service_points.at(line);
  if (sp.feeds.empty()) return std::hypot(p.x - sp.pose.x, p.y - sp.pose.y);
  double best = std::numeric_limits<double>::infinity();
  for (int server : scenario_.Servers(line)) {
    const Pose2& s = scenario_.service_points[server].pose;
    best = std::min(best, std::hypot(p.x - s.x, p.y - s.y));
  }
  return best;
}

void Simulation::Step() {
  const double dt = options_.control_period_s;
  const double t0 = time_;
  time_ += dt;
  // An arrival whose spot is taken (Arrive) waits, and the ones after it with it.
  while (next_arrival_ < arrival_times_.size() && arrival_times_[next_arrival_] <= time_ &&
         Arrive()) {
    ++next_arrival_;
  }
  const double slew = options_.pan_tilt_rate_radps * dt;
  pan_ += std::clamp(pan_target_ - pan_, -slew, slew);
  tilt_ += std::clamp(tilt_target_ - tilt_, -slew, slew);

  const Pose2 p = base_.TruePose();
  for (int c = 0; c < NumLines(); ++c) {
    Crowd& crowd = *crowds_[c];
    crowd.SetRobot(Pose2{p.x, p.y, p.yaw}, robot_line_ == c,
                   robot_line_ == c ? crowd.RobotPlace() : 0, robot_->BaseRadius());
    crowd.Step(t0, dt);
  }
  SyncWorld();
  base_.Step(world_, dt);
  if (order_taken_ && !cup_placed_ && time_ >= cup_time_) cup_placed_ = true;
  Sense();
}

void Simulation::SyncWorld() {
  for (int i = 0; i < static_cast<int>(people_.size()); ++i) {
    SimPerson& person = people_[i];
    const Crowd& crowd = *crowds_[person.line];
    person.spec = crowd.Spec(person.member);
    if (crowd.IsGone(person.member)) person.role = SimPerson::Role::kLeft;
    world_.SetPersonPose(i, person.spec.x, person.spec.y, person.spec.facing);
  }
}

void Simulation::Sense() {
  const Pose2 pose = base_.TruePose();
  sonar_ = sensors_.Sonar(world_, pose);
  laser_ = sensors_.Laser(world_, pose);
  ranges_.sonar.clear();
  const auto& sonars = robot_->Sonars();
  for (size_t i = 0; i < sonars.size() && i < sonar_.size(); ++i) {
    ranges_.sonar.push_back(
        SonarFromTransducer(sonars[i].position.head<2>(), sonars[i].yaw, sonar_[i]));
  }
  ranges_.laser.clear();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (size_t i = 0; i < laser_.points.size(); ++i) {
    if (!laser_.hit[i]) continue;
    const double dx = laser_.points[i].x() - pose.x, dy = laser_.points[i].y() - pose.y;
    ranges_.laser.emplace_back(c * dx + s * dy, -s * dx + c * dy);
  }
}

Eigen::Isometry3d Simulation::BaseInWorld() const {
  const Pose2 p = base_.TruePose();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.x, p.y, 0.0));
  t.rotate(Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()));
  return t;
}

perception::CameraMount Simulation::LeftCamera(Eigen::Vector2d* offset) const {
  const Eigen::Isometry3d left = robot_->CameraLeft(pan_, tilt_);  // base_link
  const Eigen::Vector3d axis = left.linear().col(0);               // the optical axis
  *offset = left.translation().head<2>();
  perception::CameraMount mount;
  mount.height_m = left.translation().z();
  mount.pan_rad = std::atan2(axis.y(), axis.x());
  mount.tilt_rad = -std::asin(std::clamp(axis.z(), -1.0, 1.0));
  return mount;
}

Simulation::StereoFrame Simulation::RenderStereo() const {
  StereoFrame frame;
  frame.mount = LeftCamera(&frame.camera_offset);
  frame.calibration = calibration_;
  frame.time = time_;
  Eigen::Isometry3d scene = BaseInWorld();
  scene.translate(Eigen::Vector3d(frame.camera_offset.x(), frame.camera_offset.y(), 0.0));
  if (!stereo_renderer_) stereo_renderer_.emplace(calibration_, frame.mount, render_options_);
  stereo_renderer_->SetPose(scene, frame.mount);
  frame.images = stereo_renderer_->Render(world_);
  return frame;
}

std::vector<double> Simulation::View() const {
  const Pose2 p = base_.TruePose();
  std::vector<double> view{p.x, p.y, p.yaw, pan_, tilt_};
  view.reserve(view.size() + 3 * people_.size());
  for (int i = 0; i < world_.NumPeople(); ++i) {
    const PersonSpec& s = world_.Person(i);
    view.insert(view.end(), {s.x, s.y, s.facing});
  }
  return view;
}

cv::Mat Simulation::RenderHolderView() const {
  // The holder and the cup in base_link: a small world of their own, so the view does not
  // depend on where the robot stands (its floor is the floor under the robot).
  World parts;
  const Eigen::Vector3d h = robot_->CupHolder().translation();
  constexpr double kHolder = 0.10;  // [m] the URDF's holder: 0.10 across, 0.10 high
  parts.AddBox({h, Eigen::Vector3d(kHolder, kHolder, kHolder), 0.0});
  const double cup = options_.cup_size_m;
  if (cup_placed_) {
    // A white paper cup: it stands out against the holder whatever the holder's texture (a cup
    // of the holder's own material can change less of the view than the cup detector's 5 %).
    parts.AddBox({h + Eigen::Vector3d(0, 0, kHolder / 2 + 0.6 * cup),
                  Eigen::Vector3d(cup, cup, 1.2 * cup), 0.0, Material::kCup});
  }
  Eigen::Vector2d offset;
  const perception::CameraMount mount = LeftCamera(&offset);
  Eigen::Isometry3d scene = Eigen::Isometry3d::Identity();
  scene.translate(Eigen::Vector3d(offset.x(), offset.y(), 0.0));
  RenderOptions o = render_options_;
  o.lighting = Lighting::kNormal;  // the holder is under the robot's own head
  StereoRenderer renderer(calibration_, mount, o);
  renderer.SetPose(scene, mount);
  // The part of the image around the holder (three holder widths): what the robot watches. Only
  // that part is rendered (the whole image cost 7x more).
  const Eigen::Vector3d px = renderer.Project(h, Eye::kLeft);
  if (px.z() <= 0.0) return renderer.RenderEye(parts, Eye::kLeft);
  const double half = 1.5 * kHolder * calibration_.fx / px.z();
  const cv::Rect window(static_cast<int>(px.x() - half), static_cast<int>(px.y() - 1.5 * half),
                        static_cast<int>(2 * half), static_cast<int>(2 * half));
  const cv::Rect inside = window & cv::Rect(0, 0, calibration_.width, calibration_.height);
  if (inside.area() < 16) return renderer.RenderEye(parts, Eye::kLeft);
  return renderer.RenderEye(parts, Eye::kLeft, inside);
}

double Simulation::PersonClearance() const { return PersonClearance({}); }

double Simulation::PersonClearance(const std::function<bool(int)>& counts) const {
  const std::function<bool(int)> transparent =
      counts ? std::function<bool(int)>([&counts](int person) { return !counts(person); })
             : std::function<bool(int)>();
  constexpr double kReach = 1.0;  // [m] beyond the robot's surface
  constexpr int kRays = 36;
  double best = kReach;
  // The gap from a vertical cylinder of `radius` about `centre` (world frame) at its height.
  const auto ring = [&](const Eigen::Vector3d& centre, double radius) {
    for (int k = 0; k < kRays; ++k) {
      const double a = 2.0 * M_PI * k / kRays;
      const Eigen::Vector3d to =
          centre + (radius + kReach) * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
      const auto hit = world_.RayCast(centre, to, transparent);
      if (hit && hit->person >= 0) best = std::min(best, hit->distance - radius);
    }
  };
  // The robot's bodies (urdf/xavier.urdf): the base cylinder at the heights where the base's own
  // contact test looks (Base::kRingHeights; it is 0.80 m tall, nothing of its radius is above),
  // the cup holder on its front and the pan-tilt head with its two cameras.
  const Eigen::Isometry3d base = BaseInWorld();
  const Eigen::Vector3d axis = base.translation();
  for (const double z : Base::kRingHeights) {
    ring(axis + Eigen::Vector3d(0, 0, z), robot_->BaseRadius());
  }
  ring(base * robot_->CupHolder().translation(), kCupHolderRadius);
  const Eigen::Vector3d head = 0.5 * (robot_->CameraLeft(pan_, tilt_).translation() +
                                      robot_->CameraRight(pan_, tilt_).translation());
  ring(base * head, kHeadRadius);
  return best;
}

}  // namespace stand_in_line::sim
