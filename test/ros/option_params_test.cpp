// The nodes' options on the parameter server (NodeParams::Options): every shipped options file,
// put into parameters as `rosparam load` does (YAML ints stay ints, floats doubles, ...), comes
// back through YamlFromParameter to the same values and loads with the component's own loader;
// a value changed in the parameters is the value loaded; an unknown key is an error naming the
// parameter; and the section lists (ros/option_sections.h) are the files' top-level keys.

#include <cmath>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include "stand_in_line/behavior/coffee_task.h"
#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/control/pan_tilt.h"
#include "stand_in_line/navigation/navigator.h"
#include "stand_in_line/perception/people_detector.h"
#include "stand_in_line/robot/robot_config.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"
#include "stand_in_line/sim/crowd.h"
#include "stand_in_line/sim/simulation.h"
#include "stand_in_line/social/line_model.h"
#include "stand_in_line/speech/speech_synthesizer.h"

namespace stand_in_line_ros {
namespace {

using stand_in_line::OptionError;
using stand_in_line::OptionReader;

const std::string kRoot = SIL_SOURCE_DIR;

// What rosparam (PyYAML) makes of a YAML value: int, float, bool and str scalars, lists, dicts.
XmlRpc::XmlRpcValue AsRosparam(const YAML::Node& node) {
  if (node.IsMap()) {
    XmlRpc::XmlRpcValue v;
    v.begin();  // an empty struct
    for (const auto& item : node) v[item.first.as<std::string>()] = AsRosparam(item.second);
    return v;
  }
  if (node.IsSequence()) {
    XmlRpc::XmlRpcValue v;
    v.setSize(static_cast<int>(node.size()));
    for (size_t i = 0; i < node.size(); ++i) v[static_cast<int>(i)] = AsRosparam(node[i]);
    return v;
  }
  const std::string text = node.Scalar();
  if (node.Tag() != "!" && std::regex_match(text, std::regex("[-+]?[0-9]+"))) {
    return {std::stoi(text)};
  }
  if (node.Tag() != "!" &&
      std::regex_match(text, std::regex(R"([-+]?([0-9]*\.[0-9]+|[0-9]+\.?)([eE][-+]?[0-9]+)?)"))) {
    return {std::stod(text)};
  }
  if (text == "true" || text == "false") return {text == "true"};
  return {text};
}

YAML::Node LoadFile(const std::string& name) { return YAML::LoadFile(kRoot + "/config/" + name); }

// The file as parameters under `ns`, back as the options loader reads them.
OptionReader AsParameters(const YAML::Node& file, const std::string& ns) {
  YAML::Node tree(YAML::NodeType::Map);
  for (const auto& item : file) {
    const auto key = item.first.as<std::string>();
    tree[key] = YamlFromParameter(AsRosparam(item.second), ns + "/" + key);
  }
  return OptionReader::FromParameters(tree, ns);
}

// Same values: numbers as numbers, the rest as text.
void ExpectSame(const YAML::Node& a, const YAML::Node& b, const std::string& where) {
  ASSERT_EQ(a.Type(), b.Type()) << where;
  if (a.IsMap()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (const auto& item : a) {
      const auto key = item.first.as<std::string>();
      ExpectSame(item.second, b[key], where + "/" + key);
    }
  } else if (a.IsSequence()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (size_t i = 0; i < a.size(); ++i)
      ExpectSame(a[i], b[i], where + "[" + std::to_string(i) + "]");
  } else {
    double x = 0;
    double y = 0;
    if (YAML::convert<double>::decode(a, x) && YAML::convert<double>::decode(b, y)) {
      EXPECT_EQ(x, y) << where;
    } else {
      EXPECT_EQ(a.Scalar(), b.Scalar()) << where;
    }
  }
}

std::set<std::string> TopKeys(const YAML::Node& file) {
  std::set<std::string> keys;
  for (const auto& item : file) keys.insert(item.first.as<std::string>());
  return keys;
}

TEST(OptionParams, EveryShippedFileRoundTripsThroughTheParameterServersTypes) {
  for (const char* name :
       {"navigation.yaml", "perception.yaml", "perception_street.yaml", "sim.yaml", "pan_tilt.yaml",
        "speech.yaml", "robot.yaml", "behavior.yaml"}) {
    const YAML::Node file = LoadFile(name);
    YAML::Node back(YAML::NodeType::Map);
    for (const auto& item : file) {
      back[item.first.as<std::string>()] = YamlFromParameter(AsRosparam(item.second), name);
    }
    ExpectSame(file, back, name);
  }
}

TEST(OptionParams, EachNodesLoaderTakesItsFileFromParameters) {
  {
    auto reader = AsParameters(LoadFile("navigation.yaml"), "/navigation");
    const auto from_params = LoadOptions<stand_in_line::navigation::NavigationOptions>(reader);
    const auto from_file =
        stand_in_line::navigation::NavigationOptions::LoadFile(kRoot + "/config/navigation.yaml");
    EXPECT_EQ(from_params.planner.inflation_margin_m, from_file.planner.inflation_margin_m);
    EXPECT_EQ(from_params.follower.max_v, from_file.follower.max_v);
    EXPECT_EQ(from_params.base_control.clearance_m, from_file.base_control.clearance_m);
    EXPECT_EQ(from_params.particle_filter.particles, from_file.particle_filter.particles);
  }
  for (const char* name : {"perception.yaml", "perception_street.yaml"}) {
    auto reader = AsParameters(LoadFile(name), "/stereo_vision");
    const auto options = LoadOptions<stand_in_line::perception::PerceptionOptions>(reader);
    const auto file =
        stand_in_line::perception::PerceptionOptions::LoadFile(kRoot + "/config/" + name);
    EXPECT_EQ(options.clustering.min_points, file.clustering.min_points) << name;
    EXPECT_EQ(options.estimate_floor, file.estimate_floor) << name;
  }
  {
    auto reader = AsParameters(LoadFile("pan_tilt.yaml"), "/pan_tilt");
    EXPECT_NO_THROW(LoadOptions<stand_in_line::control::PanTiltOptions>(reader));
  }
  {
    auto reader = AsParameters(LoadFile("speech.yaml"), "/text_to_speech");
    EXPECT_NO_THROW(LoadOptions<stand_in_line::speech::SpeechOptions>(reader));
  }
  {
    // The behaviour nodes: robot.yaml and behavior.yaml both loaded under one node.
    YAML::Node both = LoadFile("robot.yaml");
    for (const auto& item : LoadFile("behavior.yaml")) both[item.first] = item.second;
    auto reader = AsParameters(both, "/coffee_task");
    const auto config = stand_in_line::robot::RobotConfig::Load(kRoot, reader);
    const auto files = stand_in_line::robot::RobotConfig::Load(kRoot);
    EXPECT_EQ(config.loop.perception_period_s, files.loop.perception_period_s);
    EXPECT_EQ(config.line_model.distance_tolerance_m, files.line_model.distance_tolerance_m);
  }
  {
    auto reader = AsParameters(LoadFile("sim.yaml"), "/sim");
    OptionReader s = reader.Child("simulation");
    EXPECT_NO_THROW(stand_in_line::sim::SimulationOptions::Load(s));
    OptionReader c = reader.Child("crowd");
    EXPECT_NO_THROW(stand_in_line::sim::CrowdOptions::Load(c));
  }
}

TEST(OptionParams, AValueSetInTheParametersIsTheValueLoaded) {
  YAML::Node file = LoadFile("navigation.yaml");
  file["planner"]["inflation_margin_m"] = 0.25;
  file["follower"]["max_v"] = 0.15;
  auto reader = AsParameters(file, "/navigation");
  const auto options = LoadOptions<stand_in_line::navigation::NavigationOptions>(reader);
  EXPECT_EQ(options.planner.inflation_margin_m, 0.25);
  EXPECT_EQ(options.follower.max_v, 0.15);
}

TEST(OptionParams, AnUnknownOrBadKeyIsAnErrorNamingTheParameter) {
  YAML::Node file = LoadFile("navigation.yaml");
  file["planner"]["inflaton_margin_m"] = 0.1;
  auto reader = AsParameters(file, "/navigation");
  try {
    LoadOptions<stand_in_line::navigation::NavigationOptions>(reader);
    FAIL() << "a misspelled key was accepted";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("/navigation/planner/inflaton_margin_m"),
              std::string::npos)
        << e.what();
  }
  YAML::Node wrong = LoadFile("navigation.yaml");
  wrong["planner"]["inflation_margin_m"] = "wide";
  auto bad = AsParameters(wrong, "/navigation");
  try {
    LoadOptions<stand_in_line::navigation::NavigationOptions>(bad);
    FAIL() << "a string for a number was accepted";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("/navigation/planner/inflation_margin_m"),
              std::string::npos)
        << e.what();
  }
}

TEST(OptionParams, NumbersComeBackAsTheirShortestText) {
  EXPECT_EQ(YamlFromParameter(XmlRpc::XmlRpcValue(0.1), "x").Scalar(), "0.1");
  EXPECT_EQ(YamlFromParameter(XmlRpc::XmlRpcValue(1.0 / 3.0), "x").as<double>(), 1.0 / 3.0);
  EXPECT_EQ(YamlFromParameter(XmlRpc::XmlRpcValue(1e-300), "x").as<double>(), 1e-300);
  EXPECT_EQ(YamlFromParameter(XmlRpc::XmlRpcValue(42), "x").as<int>(), 42);
  EXPECT_TRUE(YamlFromParameter(XmlRpc::XmlRpcValue(true), "x").as<bool>());
}

TEST(OptionParams, TheSectionListsAreTheFilesTopLevelKeys) {
  const auto set = [](const std::vector<std::string>& v) {
    return std::set<std::string>(v.begin(), v.end());
  };
  EXPECT_EQ(TopKeys(LoadFile("navigation.yaml")), set(kNavigationSections));
  EXPECT_EQ(TopKeys(LoadFile("perception.yaml")), set(kPerceptionSections));
  for (const auto& key : TopKeys(LoadFile("perception_street.yaml"))) {
    EXPECT_TRUE(set(kPerceptionSections).count(key)) << key;
  }
  EXPECT_EQ(TopKeys(LoadFile("sim.yaml")), set(kSimSections));
  for (const auto& key : TopKeys(LoadFile("pan_tilt.yaml"))) {
    EXPECT_TRUE(set(kPanTiltKeys).count(key)) << key;
  }
  for (const auto& key : TopKeys(LoadFile("speech.yaml"))) {
    EXPECT_TRUE(set(kSpeechKeys).count(key)) << key;
  }
  std::set<std::string> errand = TopKeys(LoadFile("robot.yaml"));
  for (const auto& key : TopKeys(LoadFile("behavior.yaml"))) errand.insert(key);
  EXPECT_EQ(errand, set(kErrandSections));
}

}  // namespace
}  // namespace stand_in_line_ros
