#include "stand_in_line/ros/node.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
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

std::optional<stand_in_line::OptionReader> NodeParams::Options(
    const std::vector<std::string>& sections) {
  const std::string path = ConfigPath();
  std::vector<std::string> set;
  for (const auto& key : sections) {
    used_.push_back(key);
    if (nh_.hasParam(key)) set.push_back(key);
  }
  if (!path.empty()) {
    if (!set.empty()) {
      throw stand_in_line::OptionError(
          nh_.resolveName("config") + ": set, and so is " + nh_.resolveName(set.front()) +
          ": the options come from the parameters (rosparam load) or from ~config, not both");
    }
    return stand_in_line::OptionReader::FromFile(path);
  }
  if (set.empty()) return std::nullopt;
  YAML::Node tree(YAML::NodeType::Map);
  for (const auto& key : set) {
    XmlRpc::XmlRpcValue value;
    if (!nh_.getParam(key, value)) {
      throw stand_in_line::OptionError(nh_.resolveName(key) + ": cannot be read");
    }
    tree[key] = YamlFromParameter(value, nh_.resolveName(key));
  }
  return stand_in_line::OptionReader::FromParameters(tree, nh_.getNamespace());
}

YAML::Node YamlFromParameter(const XmlRpc::XmlRpcValue& value, const std::string& name) {
  // XmlRpcValue's accessors are non-const.
  auto& v = const_cast<XmlRpc::XmlRpcValue&>(value);
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      const auto d = static_cast<double>(v);
      // The shortest decimal text that reads back as d (0.1 stays "0.1" in messages).
      std::string text;
      for (int digits = 15; digits <= 17; ++digits) {
        std::ostringstream out;
        out.precision(digits);
        out << d;
        text = out.str();
        if (std::strtod(text.c_str(), nullptr) == d) break;
      }
      return YAML::Node(text);
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) {
        list.push_back(YamlFromParameter(v[i], name + "[" + std::to_string(i) + "]"));
      }
      return list;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto& [key, item] : v) map[key] = YamlFromParameter(item, name + "/" + key);
      return map;
    }
    default:
      throw stand_in_line::OptionError(name + ": a value of a type options never have");
  }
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
