#pragma once

// A dynamic_reconfigure server over a node's options, in one place (navigation, base_control, the
// behaviour nodes; cfg/*.cfg). The server starts showing the values the node loaded; a change is
// handed to `apply`, which builds the new options, validates them and puts them in use, or throws
// to refuse them: then the error is logged and the server goes back to the values in use, so that
// what rqt_reconfigure and dynparam show is always what the node runs with.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>
#include <boost/thread/recursive_mutex.hpp>

namespace stand_in_line_ros {

// One field between a server's Config and the node's options: into the options when
// `to_options`, else into the Config. A node lists its fields once, in a Bind(Config&, Options&,
// bool to_options) made of these, and uses it both ways: to show the options it loaded and to
// take a change.
template <typename ConfigField, typename OptionField>
void BindField(ConfigField& config, OptionField& option, bool to_options) {
  if (to_options) {
    option = static_cast<OptionField>(config);
  } else {
    config = static_cast<ConfigField>(option);
  }
}

// The names a Config's server keeps under ~ (for NodeParams::Finish's also_known).
template <typename Config>
std::vector<std::string> ReconfigureNames() {
  std::vector<std::string> names;
  for (const auto& p : Config::__getParamDescriptions__()) names.push_back(p->name);
  return names;
}

template <typename Config>
class Reconfigure {
 public:
  using Apply = std::function<void(const Config&)>;

  // `what` names the node and the options in the log lines ("navigation: speeds and clearances").
  Reconfigure(const ros::NodeHandle& private_nh, Config in_use, Apply apply, std::string what)
      : in_use_(std::move(in_use)), apply_(std::move(apply)), what_(std::move(what)) {
    server_ = std::make_unique<dynamic_reconfigure::Server<Config>>(mutex_, private_nh);
    {
      const boost::recursive_mutex::scoped_lock lock(mutex_);
      server_->updateConfig(in_use_);
    }
    // setCallback calls back once at once with the values just shown: nothing to apply.
    server_->setCallback([this](Config& config, uint32_t /*level*/) { OnChange(&config); });
  }

 private:
  void OnChange(Config* config) {
    if (!started_) {
      started_ = true;
      return;
    }
    try {
      apply_(*config);
      in_use_ = *config;
      ROS_INFO("%s updated", what_.c_str());
    } catch (const std::exception& e) {
      ROS_ERROR("%s: change refused, the previous values stay: %s", what_.c_str(), e.what());
      // The server publishes and stores what the callback leaves in `config`.
      *config = in_use_;
    }
  }

  Config in_use_;
  Apply apply_;
  std::string what_;
  bool started_ = false;
  boost::recursive_mutex mutex_;  // dynamic_reconfigure::Server wants this type
  std::unique_ptr<dynamic_reconfigure::Server<Config>> server_;
};

}  // namespace stand_in_line_ros
