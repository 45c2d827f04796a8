#pragma once

// Small helpers shared by the gtest nodes of the rostests (test/ros/*.test).

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <boost/shared_ptr.hpp>

#include <dynamic_reconfigure/DoubleParameter.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

namespace stand_in_line_ros::testing {

// Spins until `done()` is true or `timeout` [s] of wall time passes; returns done().
inline bool SpinUntil(const std::function<bool()>& done, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && !done() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

// Sleeps until the goal `client` sent is done or `timeout` [s] of wall time passes; returns
// whether it is done. For tests whose callbacks run on an AsyncSpinner (no spinOnce here).
template <typename Client>
bool WaitUntilDone(Client& client, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && !client.getState().isDone() && ros::WallTime::now() < end) {
    ros::WallDuration(0.2).sleep();
  }
  return client.getState().isDone();
}

// Subscribes to `topic` and keeps its latest message in `*latest` (spin to receive).
template <typename Message>
ros::Subscriber KeepLatest(ros::NodeHandle& nh, const std::string& topic,
                           std::optional<Message>* latest) {
  return nh.subscribe<Message>(topic, 1,
                               [latest](const typename Message::ConstPtr& m) { *latest = *m; });
}

// True when `node` (e.g. "/stereo_vision") is registered with the master.
// Asks `node`'s dynamic_reconfigure server to set the double `name` to `value` (as rqt_reconfigure
// and dynparam do: its set_parameters service) and returns the value the server then reports as
// in use; std::nullopt when the service did not answer.
inline std::optional<double> Reconfigure(const std::string& node, const std::string& name,
                                         double value) {
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::DoubleParameter p;
  p.name = name;
  p.value = value;
  srv.request.config.doubles.push_back(p);
  if (!ros::service::waitForService(node + "/set_parameters", ros::Duration(20.0)) ||
      !ros::service::call(node + "/set_parameters", srv)) {
    return std::nullopt;
  }
  for (const auto& d : srv.response.config.doubles) {
    if (d.name == name) return d.value;
  }
  return std::nullopt;
}

inline bool NodeAlive(const std::string& node) {
  std::vector<std::string> nodes;
  if (!ros::master::getNodes(nodes)) return false;
  for (const auto& n : nodes) {
    if (n == node) return true;
  }
  return false;
}

// The feedback of an action goal, as it comes on the client's spin thread (sendGoal's feedback
// argument: Callback()), with the ROS time [s] of its arrival. The record lives in state shared
// with the callback: the result and the feedback come on topics of their own, so the last
// feedback can follow the result, and then arrive after the test body returned. It writes into a
// live record, not into the test's destroyed locals (a faults run once died in CI so, "malloc():
// unaligned tcache chunk detected", leaving no test results).
template <typename Feedback>
class FeedbackLog {
 public:
  std::function<void(const boost::shared_ptr<const Feedback>&)> Callback() const {
    return [shared = shared_](const boost::shared_ptr<const Feedback>& f) {
      const std::lock_guard<std::mutex> lock(shared->mutex);
      shared->all.emplace_back(ros::Time::now().toSec(), *f);
    };
  }
  size_t Count() const {
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    return shared_->all.size();
  }
  std::optional<Feedback> Last() const {
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    if (shared_->all.empty()) return std::nullopt;
    return shared_->all.back().second;
  }
  // Every feedback so far, with its arrival time.
  std::vector<std::pair<double, Feedback>> All() const {
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    return shared_->all;
  }
  // One line per feedback, for a failure's message: "<time> <line(feedback)>".
  template <typename Line>
  std::string Text(Line line) const {
    std::string text;
    for (const auto& [time, f] : All()) text += std::to_string(time) + " " + line(f) + "\n";
    return text;
  }

 private:
  struct Shared {
    std::mutex mutex;
    std::vector<std::pair<double, Feedback>> all;
  };
  std::shared_ptr<Shared> shared_ = std::make_shared<Shared>();
};

// Records what the nodes log through /rosout.
class LogRecorder {
 public:
  explicit LogRecorder(ros::NodeHandle& nh)
      : sub_(nh.subscribe("/rosout", 100, &LogRecorder::OnLog, this)) {}

  // Messages of `node` at `level` (rosgraph_msgs::Log::ERROR, ...) that contain `text`.
  int Count(const std::string& node, uint8_t level, const std::string& text) const {
    int n = 0;
    for (const auto& m : logs_) {
      if (m.name == node && m.level == level && m.msg.find(text) != std::string::npos) ++n;
    }
    return n;
  }
  // Waits until the publisher of /rosout in `node` is connected.
  bool WaitConnected(double timeout) {
    return SpinUntil([this] { return sub_.getNumPublishers() > 0; }, timeout);
  }

 private:
  void OnLog(const rosgraph_msgs::Log& log) { logs_.push_back(log); }

  ros::Subscriber sub_;
  std::vector<rosgraph_msgs::Log> logs_;
};

}  // namespace stand_in_line_ros::testing
