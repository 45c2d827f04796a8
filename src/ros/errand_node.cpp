#include "stand_in_line/ros/errand_node.h"

#include <algorithm>
#include <vector>

#include "stand_in_line/common/format.h"
#include "stand_in_line/social/line_model.h"

namespace stand_in_line_ros {

using stand_in_line::Pose2;
using stand_in_line::robot::ErrandDecision;

namespace {

bool Finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

}  // namespace

stand_in_line_msgs::StandInLineGoal LineGoalOf(const stand_in_line::robot::Site& site, int line,
                                               const std::string& frame) {
  const std::vector<int> lines = site.Lines();
  if (std::find(lines.begin(), lines.end(), line) == lines.end()) {
    throw std::out_of_range("service point " + std::to_string(line) + " is not a line");
  }
  const stand_in_line::robot::SitePoint& sp = site.service_points[line];
  stand_in_line_msgs::StandInLineGoal goal;
  goal.service.header.frame_id = frame;
  goal.service.point.x = sp.pose.x;
  goal.service.point.y = sp.pose.y;
  goal.line_direction = sp.line_direction;
  for (const int server : site.Servers(line)) {
    goal.servers.push_back(ToPose2D(site.service_points[server].pose));
  }
  return goal;
}

stand_in_line::robot::RobotConfig LoadRobotConfig(NodeParams* params) {
  auto root = params->Get<std::string>("package_root", "");
  if (root.empty()) root = stand_in_line::FindPackageRoot(".");
  if (root.empty()) root = stand_in_line::FindOwnPackageRoot();
  if (root.empty()) {
    throw stand_in_line::OptionError(
        params->handle().resolveName("package_root") +
        ": not set, and no package.xml above the working directory or the program");
  }
  // The loop's and the behaviours' options from the parameters when they were loaded there
  // (<rosparam command="load"> of config/robot.yaml and config/behavior.yaml), else the files.
  auto reader = params->Options(kErrandSections);
  if (reader) return stand_in_line::robot::RobotConfig::Load(root, *reader);
  return stand_in_line::robot::RobotConfig::Load(root);
}

BehaviorIoOptions IoOptionsOf(const stand_in_line::robot::RobotConfig& config, bool cup_camera) {
  BehaviorIoOptions o;
  o.go_to_goal = stand_in_line::robot::GoToGoalOptionsOf(config.loop);
  o.max_detection_range_m = config.loop.max_detection_range_m;
  o.cup_camera = cup_camera;
  return o;
}

void ErrandAction<stand_in_line_msgs::StandInLineAction>::Check(const Goal& g) {
  if (!std::isfinite(g.service.point.x) || !std::isfinite(g.service.point.y) ||
      !std::isfinite(g.line_direction)) {
    throw std::invalid_argument("service point and line_direction must be finite");
  }
  for (const geometry_msgs::Pose2D& server : g.servers) {
    if (!Finite(FromRos(server))) throw std::invalid_argument("servers must be finite");
  }
}

ErrandGoal ErrandAction<stand_in_line_msgs::StandInLineAction>::Read(
    const Goal& g, const Pose2& frame, const Pose2& robot,
    const stand_in_line::robot::Site* /*site*/) {
  stand_in_line::behavior::ServicePoint sp;
  sp.point = stand_in_line::TransformPoint(frame, {g.service.point.x, g.service.point.y});
  sp.direction = stand_in_line::WrapAngle(g.line_direction + frame.yaw);
  // View the line from the side the robot is on now (as the trials do from the start pose).
  sp.side = stand_in_line::social::SideOfLine(sp.point, sp.direction, stand_in_line::Xy(robot));
  // A line that feeds several servers: where each serves, in the map frame.
  for (const geometry_msgs::Pose2D& server : g.servers) {
    sp.servers.push_back(stand_in_line::Compose(frame, FromRos(server)));
  }
  ErrandGoal out;
  out.task.services.push_back(sp);
  out.description = "service (" + stand_in_line::FormatFixed(sp.point.x(), 2) + ", " +
                    stand_in_line::FormatFixed(sp.point.y(), 2) + "), line direction " +
                    stand_in_line::FormatFixed(sp.direction, 2) + " rad, " +
                    std::to_string(sp.servers.size()) + " servers";
  return out;
}

stand_in_line_msgs::StandInLineFeedback
ErrandAction<stand_in_line_msgs::StandInLineAction>::FeedbackOf(const ErrandDecision& d) {
  stand_in_line_msgs::StandInLineFeedback f;
  f.state = d.state;
  f.place_in_line = d.place;
  return f;
}

void ErrandAction<stand_in_line_msgs::BuyCoffeeAction>::Check(const Goal& g) {
  const geometry_msgs::Quaternion& q = g.deliver_to.pose.orientation;
  const double q2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!Finite(FromRos(g.deliver_to.pose)) || !std::isfinite(q2) || std::abs(q2 - 1.0) > 1e-3) {
    throw std::invalid_argument("deliver_to must be a finite position with a unit quaternion");
  }
}

ErrandGoal ErrandAction<stand_in_line_msgs::BuyCoffeeAction>::Read(
    const Goal& g, const Pose2& frame, const Pose2& robot, const stand_in_line::robot::Site* site) {
  const Pose2 p = FromRos(g.deliver_to.pose);
  ErrandGoal out;
  out.order = stand_in_line::behavior::Order{stand_in_line::Compose(frame, p),
                                             g.order.empty() ? "coffee" : g.order};
  // The counters of the site, each line viewed from the side the robot sets out from.
  out.task = site->Task(stand_in_line::Xy(robot));
  out.task.Validate();
  out.description = "order of " + out.order->item + ", deliver to (" +
                    stand_in_line::FormatFixed(out.order->user.x, 2) + ", " +
                    stand_in_line::FormatFixed(out.order->user.y, 2) + ")";
  return out;
}

stand_in_line_msgs::BuyCoffeeFeedback ErrandAction<stand_in_line_msgs::BuyCoffeeAction>::FeedbackOf(
    const ErrandDecision& d) {
  stand_in_line_msgs::BuyCoffeeFeedback f;
  f.step = static_cast<uint8_t>(d.table_step);
  f.state = d.state;
  f.detail = d.why;
  return f;
}

}  // namespace stand_in_line_ros
