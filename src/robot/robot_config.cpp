#include "stand_in_line/robot/robot_config.h"

#include <cmath>
#include <filesystem>

namespace stand_in_line::robot {
namespace {

constexpr const char* kSection = "robot";

}  // namespace

RobotLoopOptions RobotLoopOptions::Load(OptionReader& reader) {
  RobotLoopOptions o;
  reader.Get("perception_period_s", &o.perception_period_s);
  reader.Get("max_detection_range_m", &o.max_detection_range_m);
  reader.Get("turn_in_place_rad", &o.turn_in_place_rad);
  reader.Get("heading_gain", &o.heading_gain);
  reader.Get("distance_gain", &o.distance_gain);
  reader.Get("plan_short_goals", &o.plan_short_goals);
  reader.Get("direct_goal_max_m", &o.direct_goal_max_m);
  reader.Get("handover_m", &o.handover_m);
  reader.Get("localize_beyond_m", &o.localize_beyond_m);
  reader.Get("localization", &o.localization);
  reader.Get("initial_spread_m", &o.initial_spread_m);
  reader.Get("initial_spread_rad", &o.initial_spread_rad);
  reader.Get("sensing_timeout_s", &o.sensing_timeout_s);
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
  RequireInRange(direct_goal_max_m, 0.1, 50.0, kSection, "direct_goal_max_m");
  RequireInRange(handover_m, 0.0, 5.0, kSection, "handover_m");
  RequireInRange(localize_beyond_m, 0.0, 1000.0, kSection, "localize_beyond_m");
  if (localization != "mcl" && localization != "odometry") {
    throw OptionError(std::string(kSection) + ".localization: must be mcl or odometry, got '" +
                      localization + "'");
  }
  RequireNonNegative(initial_spread_m, kSection, "initial_spread_m");
  RequireNonNegative(initial_spread_rad, kSection, "initial_spread_rad");
  RequireInRange(sensing_timeout_s, 0.1, 3600.0, kSection, "sensing_timeout_s");
}

navigation::GoToGoalOptions GoToGoalOptionsOf(const RobotLoopOptions& loop) {
  navigation::GoToGoalOptions o;
  o.turn_in_place_rad = loop.turn_in_place_rad;
  o.heading_gain = loop.heading_gain;
  o.distance_gain = loop.distance_gain;
  return o;
}

namespace {

void LoadLoop(OptionReader& reader, RobotConfig* c) {
  OptionReader loop = reader.Child("robot");
  c->loop = RobotLoopOptions::Load(loop);
}

void LoadBehaviour(OptionReader& reader, RobotConfig* c) {
  OptionReader line = reader.Child("stand_in_line");
  c->line = behavior::StandInLineOptions::Load(line);
  OptionReader coffee = reader.Child("coffee_task");
  c->coffee = behavior::CoffeeTaskOptions::Load(coffee);
  OptionReader model = reader.Child("line_model");
  c->line_model = social::LineOptions::Load(model);
}

void LoadOthers(const std::filesystem::path& r, RobotConfig* c) {
  c->perception = perception::PerceptionOptions::LoadFile((r / "config/perception.yaml").string());
  c->navigation = navigation::NavigationOptions::LoadFile((r / "config/navigation.yaml").string());
  c->space = social::PersonalSpace::Load((r / "data/personal_space.yaml").string());
}

}  // namespace

RobotConfig RobotConfig::Load(const std::string& package_root) {
  const std::filesystem::path r(package_root);
  RobotConfig c;
  OptionReader file = OptionReader::FromFile((r / "config/robot.yaml").string());
  LoadLoop(file, &c);
  file.Finish();
  OptionReader b = OptionReader::FromFile((r / "config/behavior.yaml").string());
  LoadBehaviour(b, &c);
  b.Finish();
  LoadOthers(r, &c);
  return c;
}

RobotConfig RobotConfig::Load(const std::string& package_root, OptionReader& loop_and_behaviour) {
  RobotConfig c;
  LoadLoop(loop_and_behaviour, &c);
  LoadBehaviour(loop_and_behaviour, &c);
  loop_and_behaviour.Finish();
  LoadOthers(package_root, &c);
  return c;
}

}  // namespace stand_in_line::robot
