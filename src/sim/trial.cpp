#include "stand_in_line/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "stand_in_line/common/format.h"

namespace stand_in_line::sim {
namespace {

namespace fs = std::filesystem;

std::string Fixed(double v, int digits = 1) { return FormatFixed(v, digits); }

}  // namespace

behavior::StandInLineTask TaskOf(const Scenario& scenario) {
  return scenario.Site().Task(Xy(scenario.robot_start));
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
    sim.Finish();
  }
  c.robot = robot::RobotConfig::Load(root);
  c.model = std::make_shared<const RobotModel>(RobotModel::Load(
      (r / "urdf/xavier.urdf").string(), (r / "urdf/xavier_sensors.yaml").string()));
  return c;
}

Trial::Trial(Scenario scenario, const TrialConfig& config, std::uint64_t seed)
    : scenario_(std::move(scenario)) {
  if (!config.model) throw std::invalid_argument("Trial: the config has no robot model");
  sim_ = std::make_unique<Simulation>(scenario_, *config.model, config.simulation, config.crowd,
                                      config.base, config.robot.space, seed);
  lines_ = scenario_.Lines();
  if (lines_.empty()) throw std::invalid_argument("Trial: the scenario has no line to stand in");
  service_ = lines_.front();
  loop_ = std::make_unique<robot::RobotLoop>(
      config.robot, scenario_.map, TaskOf(scenario_),
      scenario_.task == Task::kCoffee ? robot::Errand::Kind::kCoffee : robot::Errand::Kind::kLine,
      scenario_.robot_start, static_cast<std::uint32_t>(seed * 92821 + 7));
  result_.seed = seed;
  judge_ = std::make_unique<Judge>(scenario_, config.simulation.serve_distance_m,
                                   config.robot.space, sim_->TruePose(), &result_);
}

Trial::~Trial() = default;

robot::RobotSensors Trial::Sense() {
  robot::RobotSensors s;
  s.time = sim_->Time();
  s.odometry = sim_->Odometry();
  s.ranges = sim_->Ranges();
  s.bumped = sim_->Bumped();
  s.answer = sim_->TakeAnswer();
  s.speaking = sim_->Speaking();
  s.servers_free = sim_->ServersFree(service_);
  if (script) return s;
  if (scenario_.task == Task::kCoffee && !order_given_) {
    s.order = behavior::Order{scenario_.order_at, "coffee"};
    order_given_ = true;
  }
  // Only what the loop looks through this cycle is rendered (while the errand orders and
  // thanks, nothing: a stereo pair and its detection were 10 % of a coffee run's CPU there).
  switch (loop_->Wants(s.time)) {
    case robot::RobotLoop::Frame::kStereo: {
      std::vector<double> view = sim_->View();
      if (view == rendered_view_) {
        s.stereo_unchanged = true;
        break;
      }
      const Simulation::StereoFrame frame = sim_->RenderStereo();
      s.stereo = robot::StereoFrame{frame.images.left, frame.images.right,  frame.calibration,
                                    frame.mount,       frame.camera_offset, frame.time};
      rendered_view_ = std::move(view);
      break;
    }
    case robot::RobotLoop::Frame::kCupHolder:
      s.cup_holder = sim_->RenderHolderView();
      break;
    case robot::RobotLoop::Frame::kNone:
      break;
  }
  return s;
}

void Trial::Apply(const robot::RobotCommands& c) {
  for (const robot::LoopEvent& e : c.events) {
    if (e.kind != robot::LoopEvent::Kind::kDetected) {
      Log(e.text);
      continue;
    }
    std::string seen = e.text + "; truth:";
    for (const SimPerson& p : sim_->People()) {
      if (p.role == SimPerson::Role::kLeft) continue;
      seen += " (" + Fixed(p.spec.x, 2) + ", " + Fixed(p.spec.y, 2) + ", " +
              Fixed(p.spec.facing * 180 / M_PI, 0) + " deg)";
    }
    Log(seen);
  }
  if (c.speech) sim_->Say(*c.speech);
  if (c.pan_tilt) sim_->CommandPanTilt(c.pan_tilt->pan, -c.pan_tilt->tilt);  // URDF: + = down
  if (c.blocked) ++result_.guard_stops;
  if (c.replanned) ++result_.replans;
  sim_->Command(c.velocity.v, c.velocity.w);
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
  judge_->Finish(*sim_, success, reason, state_);
  AddStateTime();
  trace_.Record(*sim_, loop_->EstimateAt(sim_->Odometry()), state_, true);
}

bool Trial::Step() {
  if (ended_) return false;
  if (sim_->Time() >= scenario_.time_limit_s) {
    End(false, "time limit of " + Fixed(scenario_.time_limit_s, 0) + " s reached in " + state_);
    return false;
  }
  const robot::RobotSensors sensors = Sense();
  robot::RobotCommands commands;
  std::string state;
  bool in_line = false, done = false, failed = false;
  std::string reason, why;    // the outcome's reason; what the log says of a new state
  std::optional<int> server;  // the server of a line feeding several the robot goes to
  if (script) {
    const ScriptCommand c = script(*this);
    commands = loop_->StepScripted(sensors, {c.goal, c.velocity, false});
    state = c.state;
    service_ = std::clamp(c.service, 0, sim_->NumLines() - 1);
    in_line = c.in_line;
    done = c.done;
    server = c.server;
  } else {
    commands = loop_->Step(sensors);
    const robot::ErrandDecision& d = commands.decision;
    state = d.state;
    service_ = LineIndex(loop_->Service());
    server = d.server;
    in_line = d.in_line;
    done = d.done;
    failed = d.failed;
    reason = d.reason;
    why = d.why;
  }
  Apply(commands);
  judge_->Localization(loop_->Estimate(), sim_->TruePose());
  if (commands.decision.coffee_state == behavior::CoffeeState::kNavigateBack && judge_->Entered() &&
      sim_->RobotLine()) {
    sim_->SetRobotInLine(std::nullopt, 0);  // served: leaves the line, the next one moves up
  }
  if (state != state_) {
    AddStateTime();
    state_ = state;
    state_since_ = sim_->Time();
    Log(state + ": " + why);
  }

  if (server && judge_->Entered() && sim_->RobotLine() && !sim_->RobotServer()) {
    GoToServer(*server);
    if (ended_) return false;
  }
  sim_->Step();
  std::vector<std::string> judged;
  const std::optional<std::string> failure =
      judge_->Observe(sim_.get(), in_line, service_, loop_->EstimateAt(sim_->Odometry()),
                      commands.velocity, &judged);
  for (const std::string& line : judged) Log(line);
  if (failure) {
    End(false, *failure);
    return false;
  }
  if (on_step) on_step(*this);
  trace_.Record(*sim_, loop_->EstimateAt(sim_->Odometry()), state_, false);

  if (failed) {
    End(false, "the behaviour failed: " + reason);
    return false;
  }
  if (done) {
    const auto [success, outcome] = judge_->Done(*sim_, service_);
    End(success, outcome);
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
