#include "stand_in_line/ros/behavior_io.h"

#include "stand_in_line/common/format.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include <geometry_msgs/Twist.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <tf2/utils.h>
#include <visualization_msgs/MarkerArray.h>

#include "stand_in_line/robot/robot_loop.h"
#include "stand_in_line/ros/conversions.h"
#include "stand_in_line/social/line_model.h"
#include "stand_in_line_msgs/LineState.h"

namespace stand_in_line_ros {

using stand_in_line::Pose2;
using stand_in_line::behavior::Answer;
using stand_in_line::perception::DetectedPerson;
using visualization_msgs::Marker;

namespace {}  // namespace

BehaviorIo::BehaviorIo(ros::NodeHandle nh, NodeParams* params, BehaviorIoOptions options)
    : options_(std::move(options)), tf_listener_(tf_buffer_) {
  map_frame_ = params->Get<std::string>("map_frame", "map");
  base_frame_ = params->Get<std::string>("base_frame", "base_link");
  pan_joint_ = params->Get<std::string>("pan_joint", "pan_joint");
  tilt_joint_ = params->Get<std::string>("tilt_joint", "tilt_joint");
  const int sonars = params->Get("sonar_count", 24);
  if (sonars < 0 || sonars > 64) {
    throw stand_in_line::OptionError(params->handle().resolveName("sonar_count") +
                                     ": must be in [0, 64]");
  }
  ranges_ = std::make_unique<RangeInput>(nh, sonars, base_frame_, &tf_buffer_);
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 5);
  pan_tilt_pub_ = nh.advertise<sensor_msgs::JointState>("pan_tilt/command", 5);
  say_pub_ = nh.advertise<std_msgs::String>("speech/say", 5);
  line_pub_ = nh.advertise<stand_in_line_msgs::LineState>("line_state", 5);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("line_markers", 5);
  hold_pub_ = nh.advertise<std_msgs::Bool>("navigation/hold_localization", 1, true);
  enable_pub_ = nh.advertise<std_msgs::Bool>("stereo/enable", 1, true);
  people_sub_ = nh.subscribe("people", 5, &BehaviorIo::OnPeople, this);
  answer_sub_ = nh.subscribe("speech/answer", 5, &BehaviorIo::OnAnswer, this);
  done_sub_ = nh.subscribe("speech/done", 10, &BehaviorIo::OnDone, this);
  servers_sub_ = nh.subscribe("servers_free", 2, &BehaviorIo::OnServersFree, this);
  if (options_.cup_camera) {
    cup_sub_ = nh.subscribe("cup_holder/image_raw", 2, &BehaviorIo::OnCupImage, this);
  }
}

void BehaviorIo::OnPeople(const stand_in_line_msgs::PersonArray::ConstPtr& msg) {
  people_ = *msg;
  last_people_ = ros::Time::now();
}

void BehaviorIo::OnAnswer(const std_msgs::String& msg) {
  std::string a = msg.data;
  std::transform(a.begin(), a.end(), a.begin(), [](unsigned char c) { return std::tolower(c); });
  if (a.rfind("yes", 0) == 0) {
    answer_ = Answer::kYes;
  } else if (a.rfind("no", 0) == 0) {
    answer_ = Answer::kNo;
  } else {
    ROS_WARN("%s: answer '%s' is neither yes nor no; ignored", ros::this_node::getName().c_str(),
             msg.data.c_str());
  }
}

void BehaviorIo::OnDone(const std_msgs::String& msg) { speech_.Done(msg.data); }

void BehaviorIo::KeepSpeech() {
  bool lost = false;
  const std::vector<std::string> again = speech_.Step(say_pub_.getNumSubscribers() > 0, &lost);
  if (lost) {
    ROS_WARN(
        "%s: nobody takes speech/say (is text_to_speech running?): %zu utterance(s) "
        "unspoken, to be said again when it is back",
        ros::this_node::getName().c_str(), speech_.Unspoken());
  }
  for (const std::string& text : again) {
    std_msgs::String s;
    s.data = text;
    say_pub_.publish(s);
    ROS_WARN("%s: text_to_speech is back: says again \"%s\"", ros::this_node::getName().c_str(),
             text.c_str());
  }
}

void BehaviorIo::OnCupImage(const sensor_msgs::Image::ConstPtr& msg) {
  try {
    cup_image_ = GreyFromRos(*msg);
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(5.0, "%s: cup-holder image dropped: %s", ros::this_node::getName().c_str(),
                       e.what());
  }
}

void BehaviorIo::OnServersFree(const stand_in_line_msgs::ServersFree::ConstPtr& msg) {
  stand_in_line_msgs::ServersFree m = *msg;
  if (!m.header.frame_id.empty() && m.header.frame_id != map_frame_) {
    try {
      const Pose2 f = FromRos(tf_buffer_.lookupTransform(map_frame_, m.header.frame_id,
                                                         ros::Time(0), ros::Duration(0.2)));
      for (stand_in_line_msgs::LineServers& line : m.lines) {
        const Eigen::Vector2d post =
            stand_in_line::TransformPoint(f, Eigen::Vector2d(line.service.x, line.service.y));
        line.service.x = post.x();
        line.service.y = post.y();
        for (geometry_msgs::Pose2D& p : line.servers) {
          p = ToPose2D(stand_in_line::Compose(f, FromRos(p)));
        }
      }
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "%s: servers_free dropped, no transform from %s to %s: %s",
                        ros::this_node::getName().c_str(), m.header.frame_id.c_str(),
                        map_frame_.c_str(), e.what());
      return;
    }
  }
  m.header.frame_id = map_frame_;
  servers_free_ = std::move(m);
}

std::vector<bool> BehaviorIo::ServersFree(const stand_in_line::behavior::ServicePoint& service) {
  if (!servers_free_) {
    std::vector<bool> unknown(service.servers.size(), false);  // () not {}: n falses
    return unknown;
  }
  return ServersFreeFor(*servers_free_, service);
}

bool BehaviorIo::SpeechDone() const { return speech_.AllSpoken(); }

std::optional<cv::Mat> BehaviorIo::TakeCupImage() {
  return std::exchange(cup_image_, std::nullopt);
}

bool BehaviorIo::Sense(const ros::Time& now, stand_in_line::behavior::StandInLineInput* in,
                       std::string* why, std::string* detail) {
  KeepSpeech();
  in->time = now.toSec();
  try {
    const geometry_msgs::TransformStamped pose =
        tf_buffer_.lookupTransform(map_frame_, base_frame_, ros::Time(0));
    // The latest the chain has: when a link of it (navigation's map -> odom) stops, tf keeps
    // answering with its last time for as long as it caches. A pose that old is none.
    const double age = (now - pose.header.stamp).toSec();
    if (age > kMaxPoseAgeS) {
      *why = "no robot pose (" + map_frame_ + " -> " + base_frame_ + ")";
      *detail = "the latest is " + stand_in_line::FormatFixed(age, 1) + " s old";
      return false;
    }
    in->robot = FromRos(pose);
  } catch (const tf2::TransformException& e) {
    *why = "no robot pose (" + map_frame_ + " -> " + base_frame_ + ")";
    *detail = e.what();
    return false;
  }
  in->ranges = ranges_->Readings();
  in->answer = std::exchange(answer_, Answer::kNone);
  in->people.clear();
  in->fresh_detection = false;
  if (people_) {
    const stand_in_line_msgs::PersonArray msg = std::move(*people_);
    people_.reset();
    try {
      // The detection's frame at the time the images were taken.
      const Pose2 frame = FromRos(tf_buffer_.lookupTransform(map_frame_, msg.header.frame_id,
                                                             msg.header.stamp, ros::Duration(0.2)));
      in->people =
          stand_in_line::robot::PeopleInMap(FromRos(msg), frame, options_.max_detection_range_m);
      in->fresh_detection = true;
      in->detection_time = msg.header.stamp.toSec();
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "%s: detection of %.3f dropped, no transform to %s: %s",
                        ros::this_node::getName().c_str(), msg.header.stamp.toSec(),
                        map_frame_.c_str(), e.what());
    }
  } else if (const double silent = PeopleSilentFor(now); silent > kPeopleSilentS) {
    ROS_WARN_THROTTLE(5.0,
                      "%s: no people message for %.1f s while looking: is stereo_vision running?",
                      ros::this_node::getName().c_str(), silent);
  }
  return true;
}

bool BehaviorIo::Act(const std::optional<Pose2>& goal,
                     const std::optional<stand_in_line::Velocity>& velocity,
                     const std::optional<stand_in_line::behavior::PanTilt>& pan_tilt,
                     const std::optional<std::string>& speech, const Pose2& robot, bool drive) {
  if (speech) {
    std_msgs::String s;
    s.data = *speech;
    speech_.Sent(*speech);
    say_pub_.publish(s);
    ROS_INFO("%s: says \"%s\"", ros::this_node::getName().c_str(), speech->c_str());
  }
  if (pan_tilt) {
    sensor_msgs::JointState j;
    j.header.stamp = ros::Time::now();
    j.name = {pan_joint_, tilt_joint_};
    j.position = {pan_tilt->pan, -pan_tilt->tilt};  // the behaviour: up +; the URDF: down +
    pan_tilt_pub_.publish(j);
  }
  if (!drive) return false;
  stand_in_line::Velocity command;
  bool arrived = false;
  if (velocity) {
    command = {velocity->v, velocity->w};
  } else if (goal) {
    arrived = stand_in_line::navigation::GoToGoal(options_.go_to_goal, robot, *goal, &command);
  }
  geometry_msgs::Twist twist;
  twist.linear.x = command.v;
  twist.angular.z = command.w;
  cmd_pub_.publish(twist);
  return arrived;
}

void BehaviorIo::Stop() { cmd_pub_.publish(geometry_msgs::Twist()); }

void BehaviorIo::SetPhase(bool hold_localization, bool perceive) {
  if (at_line_ != hold_localization) {
    std_msgs::Bool b;
    b.data = hold_localization;
    hold_pub_.publish(b);
    at_line_ = hold_localization;
  }
  if (perceive_ != perceive) {
    std_msgs::Bool b;
    b.data = perceive;
    enable_pub_.publish(b);
    perceive_ = perceive;
    if (perceive) perceive_since_ = ros::Time::now();
  }
}

double BehaviorIo::PeopleSilentFor(const ros::Time& now) const {
  return perceive_.value_or(false) ? (now - std::max(perceive_since_, last_people_)).toSec() : 0.0;
}

std::string BehaviorIo::MissingModules(const ros::Time& now) const {
  std::string missing;
  if (const double silent = PeopleSilentFor(now); silent > kPeopleSilentS) {
    missing = "no people message for " + stand_in_line::FormatFixed(silent, 1) +
              " s while looking: is stereo_vision running?";
  }
  if (speech_.Unspoken() > 0 && say_pub_.getNumSubscribers() == 0) {
    missing += std::string(missing.empty() ? "" : "; ") +
               "nobody takes speech/say: is text_to_speech running?";
  }
  return missing;
}

void BehaviorIo::PublishLine(const std::vector<DetectedPerson>& people,
                             const stand_in_line::behavior::ServicePoint& service,
                             const std::string& state,
                             const stand_in_line::social::LineModel& model, const Pose2& robot,
                             int robot_place, std::optional<int> server, const ros::Time& stamp) {
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = map_frame_;
  stand_in_line::social::LineQuery query;
  query.service = service.point;
  query.direction = service.direction;
  const stand_in_line::social::LineResult result = model.Find(people, query);
  stand_in_line_msgs::LineState line = ToRos(people, query, result, header, robot_place, state,
                                             stand_in_line::perception::PersonErrorModel{});
  line.robot_server = server.value_or(-1);
  line_pub_.publish(line);

  visualization_msgs::MarkerArray array;
  Marker clear;
  clear.header = header;
  clear.action = Marker::DELETEALL;
  array.markers.push_back(clear);
  // Each person's personal space (the in-between case: the mean of the closest and farthest
  // radii towards each direction), on the floor, orange.
  constexpr int kRim = 48;
  for (size_t i = 0; i < people.size(); ++i) {
    Marker space = NewMarker(header, "space", static_cast<int>(i), Marker::LINE_STRIP);
    space.scale.x = 0.02;
    space.color.r = 1.0;
    space.color.g = 0.5;
    for (int k = 0; k <= kRim; ++k) {
      const double a = 2.0 * M_PI * k / kRim;  // relative to the person's front
      const double r = 0.5 * (model.space().Radius(stand_in_line::social::SpaceCase::kClosest, a) +
                              model.space().Radius(stand_in_line::social::SpaceCase::kFarthest, a));
      const double w = people[i].facing + a;
      space.points.push_back(
          ToPoint(people[i].x + r * std::cos(w), people[i].y + r * std::sin(w), 0.02));
    }
    array.markers.push_back(space);
  }
  // The chain: point of service -> people in line from the head -> the robot (magenta).
  Marker chain = NewMarker(header, "chain", 0, Marker::LINE_STRIP);
  chain.scale.x = 0.04;
  chain.color.r = 1.0;
  chain.color.b = 1.0;
  chain.points.push_back(ToPoint(query.service.x(), query.service.y(), 0.05));
  for (const DetectedPerson& p : people) chain.points.push_back(ToPoint(p.x, p.y, 0.05));
  if (robot_place >= 0) chain.points.push_back(ToPoint(robot.x, robot.y, 0.05));
  array.markers.push_back(chain);
  // Where the robot would join (cyan arrow).
  Marker join = NewMarker(header, "join", 0, Marker::ARROW);
  join.scale.x = 0.04;
  join.scale.y = 0.08;
  join.scale.z = 0.1;
  join.color.g = 1.0;
  join.color.b = 1.0;
  join.points.push_back(ToPoint(result.join.x, result.join.y, 0.05));
  join.points.push_back(ToPoint(result.join.x + 0.4 * std::cos(result.join.yaw),
                                result.join.y + 0.4 * std::sin(result.join.yaw), 0.05));
  array.markers.push_back(join);
  markers_pub_.publish(array);
}

}  // namespace stand_in_line_ros
