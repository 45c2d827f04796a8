#pragma once

// What every node's main does, in one place (init -> load options -> construct -> spin).
// A node is a class constructed from its node handles; its constructor reads its parameters
// through NodeParams and its core options through LoadOptions, and throws on anything bad. RunNode
// turns such a throw into one ROS_FATAL line naming the problem and a non-zero exit.
//
//   int main(int argc, char** argv) {
//     return stand_in_line_ros::RunNode<stand_in_line_ros::StereoVisionNode>(argc, argv,
//                                                                           "stereo_vision");
//   }

#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include "stand_in_line/common/options.h"

namespace stand_in_line_ros {

// The private parameters (~name) of a node. Every parameter read is remembered, so that Finish
// can reject the ones that are set but never read: a misspelled parameter is an error, not a
// silent default.
class NodeParams {
 public:
  explicit NodeParams(const ros::NodeHandle& private_nh);

  // ~key, or `fallback` when unset. A value of the wrong type throws stand_in_line::OptionError.
  template <typename T>
  T Get(const std::string& key, const T& fallback);
  // ~key; throws OptionError when unset.
  template <typename T>
  T Require(const std::string& key);
  // ~key (or `fallback`) within [lo, hi]; throws OptionError naming the parameter, the range and
  // the value otherwise (NaN is never within). A node's own parameters have ranges so that, e.g.,
  // a watchdog time-out of 1e9 s cannot turn the watchdog off.
  template <typename T>
  T GetInRange(const std::string& key, const T& fallback, const T& lo, const T& hi);

  // The node's core options, as the project's loader reads them (Options::Load(OptionReader&)).
  // Either from the parameter server: the private parameters `sections` (the top-level keys of
  // the node's YAML file, put under ~ by <rosparam command="load" file="config/X.yaml"/>), each
  // read from the server, so that `rosparam set` before a start and `rosparam get` show what the
  // node uses; a key the loader does not know is an error naming the parameter
  // ("/navigation/planner/inflaton_m"). Or from the YAML file named by ~config, as before.
  // Setting both is an error. std::nullopt when neither is set (the options' defaults).
  std::optional<stand_in_line::OptionReader> Options(const std::vector<std::string>& sections);

  // Throws OptionError naming every private parameter that is set but was neither read nor
  // listed in `also_known` (e.g. the parameters a dynamic_reconfigure server keeps under ~);
  // diagnostic_updater's ~diagnostic_period is known to every node (ros/diagnostics.h).
  void Finish(const std::vector<std::string>& also_known = {});

  const ros::NodeHandle& handle() const { return nh_; }

 private:
  // The file named by ~config ("" when unset). Throws OptionError when it is set but names no
  // regular file (a directory, nothing).
  std::string ConfigPath();

  ros::NodeHandle nh_;
  std::vector<std::string> used_;
};

// Loads an options struct with the project's loader: Options::Load(OptionReader&) over `reader`
// (NodeParams::Options; unknown keys are errors), then Options::Validate(); std::nullopt gives
// the defaults, validated. Throws OptionError naming the file or parameter and the key.
template <typename Options>
Options LoadOptions(std::optional<stand_in_line::OptionReader> reader) {
  Options options;
  if (reader) {
    options = Options::Load(*reader);
    reader->Finish();
  }
  options.Validate();
  return options;
}

// The same over the YAML file `path` ("" = the defaults).
template <typename Options>
Options LoadOptions(const std::string& path) {
  return LoadOptions<Options>(
      path.empty() ? std::nullopt
                   : std::make_optional(stand_in_line::OptionReader::FromFile(path)));
}

// A parameter value (XmlRpc, as the parameter server holds it) as the YAML the options loader
// reads: a struct becomes a mapping, an array a sequence, a number its shortest text that reads
// back to the same double. Throws OptionError for the types YAML options never hold (base64,
// date-time), naming `name`.
YAML::Node YamlFromParameter(const XmlRpc::XmlRpcValue& value, const std::string& name);

// $ROS_HOME, or ~/.ros when it is unset (as roslaunch and rosout use it).
std::string RosHome();

// ros::init(argc, argv, name); constructs Node(node_handle, private_node_handle); spins with
// `threads` threads (1 = ros::spin) until shutdown. Returns 0 on a clean shutdown and 1 when the
// construction threw (bad parameters or options), after one ROS_FATAL line with the reason.
template <typename Node>
int RunNode(int argc, char** argv, const std::string& name, int threads = 1) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  try {
    Node node(nh, private_nh);
    if (threads <= 1) {
      ros::spin();
    } else {
      ros::MultiThreadedSpinner spinner(static_cast<uint32_t>(threads));
      spinner.spin();
    }
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    // Let rosout take the message before the process goes (wall time: under use_sim_time a
    // node that failed may be the one that would have published /clock).
    ros::WallDuration(0.2).sleep();
    return 1;
  }
  return 0;
}

// Template implementations.

template <typename T>
T NodeParams::Get(const std::string& key, const T& fallback) {
  used_.push_back(key);
  if (!nh_.hasParam(key)) return fallback;
  T value{};
  if (!nh_.getParam(key, value)) {
    throw stand_in_line::OptionError(nh_.resolveName(key) + ": wrong type");
  }
  return value;
}

template <typename T>
T NodeParams::GetInRange(const std::string& key, const T& fallback, const T& lo, const T& hi) {
  const T value = Get<T>(key, fallback);
  if (!(value >= lo && value <= hi)) {
    std::ostringstream text;
    text << nh_.resolveName(key) << ": must be in [" << lo << ", " << hi << "], got " << value;
    throw stand_in_line::OptionError(text.str());
  }
  return value;
}

template <typename T>
T NodeParams::Require(const std::string& key) {
  used_.push_back(key);
  T value{};
  if (!nh_.hasParam(key)) {
    throw stand_in_line::OptionError(nh_.resolveName(key) + ": required parameter is not set");
  }
  if (!nh_.getParam(key, value)) {
    throw stand_in_line::OptionError(nh_.resolveName(key) + ": wrong type");
  }
  return value;
}

}  // namespace stand_in_line_ros
