#include "stand_in_line/ros/node.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <system_error>

namespace stand_in_line_ros {

NodeParams::NodeParams(const ros::NodeHandle& private_nh) : nh_(private_nh) {}

std::string NodeParams::ConfigPath() {
  const auto path = Get<std::string>("config", "");
  std::error_code error;
  if (!path.empty() && !std::filesystem::is_regular_file(path, error)) {
    throw stand_in_line::OptionError(nh_.resolveName("config") + ": '" + path + "' is not a file");
  }
  return path;
}

void NodeParams::Finish(const std::vector<std::string>& also_known) {
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string prefix = nh_.getNamespace() + "/";
  std::set<std::string> unknown;
  for (const auto& name : names) {
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    // The top-level key below ~: "~a/b" counts as "a".
    const std::string rest = name.substr(prefix.size());
    const std::string key = rest.substr(0, rest.find('/'));
    // diagnostic_updater's own (ros/diagnostics.h: every node has an updater).
    const bool known = key == "diagnostic_period" ||
                       std::find(used_.begin(), used_.end(), key) != used_.end() ||
                       std::find(also_known.begin(), also_known.end(), key) != also_known.end();
    if (!known) unknown.insert(prefix + key);
  }
  if (unknown.empty()) return;
  std::string list;
  for (const auto& name : unknown) list += (list.empty() ? "" : ", ") + name;
  throw stand_in_line::OptionError("unknown parameter: " + list);
}

std::string RosHome() {
  if (const char* home = std::getenv("ROS_HOME"); home != nullptr && *home != '\0') return home;
  const char* user = std::getenv("HOME");
  return std::string(user != nullptr ? user : ".") + "/.ros";
}

}  // namespace stand_in_line_ros
