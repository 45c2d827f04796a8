#pragma once

// The ROS inputs and outputs of the behaviour nodes (stand_in_line and coffee_task, both
// ros/errand_node.h): the robot loop's sensing and acting (robot/robot_loop.h) over topics and
// tf, where the headless trials read and drive the simulator.
//
// Subscribes:
//   people        stand_in_line_msgs/PersonArray  detections (stereo_vision), transformed
//                 to ~map_frame at their stamp with tf2; a detection farther than
//                 max_detection_range_m from its frame's origin is dropped (robot::PeopleInMap,
//                 as in the trials)
//   scan, sonar/<i>, bump  the range sensors through RangeInput (ros/range_input.h: the same
//                 reading as base_control's and navigation's), i = 0 .. ~sonar_count-1
//   speech/answer std_msgs/String            answers to "are you in line?" ("yes..." / "no...")
//   speech/done   std_msgs/String            an utterance has been spoken
//   servers_free  stand_in_line_msgs/ServersFree  which servers of a line that feeds several
//                 are free (the sim publishes its ground truth; see ServersFree below)
//   cup_holder/image_raw  sensor_msgs/Image  (only when constructed with the cup camera)
// Publishes:
//   cmd_vel                    geometry_msgs/Twist    the behaviour's velocity, or its motion goal
//                              driven by navigation::GoToGoal (base_control guards it)
//   pan_tilt/command           sensor_msgs/JointState pan and tilt targets (URDF: tilt + = down)
//   speech/say                 std_msgs/String        the errand's utterances; said again, in
//                              order, when text_to_speech comes back with some unspoken (it
//                              died, or was not yet up)
//   line_state                 stand_in_line_msgs/LineState  the line as the behaviour believes
//                              it (map)
//   line_markers               visualization_msgs/MarkerArray  personal spaces of the people in
//                              line (ns "space"), the line as a chain from the point of service
//                              through them to the robot (ns "chain"), the join pose (ns "join")
//   navigation/hold_localization  std_msgs/Bool (latched) true while the robot is at the line
//   stereo/enable              std_msgs/Bool (latched) true while the behaviour needs perception
// tf: ~map_frame -> ~base_frame (the robot's pose), ~base_frame -> each sensor's frame.
// Parameters (private, read by the constructor; an unknown one is an error in the node):
//   ~map_frame (default "map"), ~base_frame (default "base_link"), ~sonar_count (default 24),
//   ~pan_joint, ~tilt_joint (default "pan_joint", "tilt_joint")
// A message that cannot be used (no transform, bad values) is logged (throttled) and dropped.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <opencv2/core.hpp>

#include "stand_in_line/behavior/stand_in_line.h"
#include "stand_in_line/navigation/go_to_goal.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/range_input.h"
#include "stand_in_line/ros/speech_queue.h"
#include "stand_in_line_msgs/PersonArray.h"
#include "stand_in_line_msgs/ServersFree.h"

namespace stand_in_line_ros {

struct BehaviorIoOptions {
  stand_in_line::navigation::GoToGoalOptions go_to_goal;
  double max_detection_range_m = 4.5;  // [m] (robot::RobotLoopOptions)
  bool cup_camera = false;             // subscribe to cup_holder/image_raw
};

class BehaviorIo {
 public:
  // Reads its parameters from `params` (see above) and connects the topics.
  BehaviorIo(ros::NodeHandle nh, NodeParams* params, BehaviorIoOptions options);

  // This cycle's input at ROS time `now`: the robot's pose (tf map -> base_link, latest), the
  // people of a detection that arrived since the last call (fresh_detection), the range
  // readings, an answer that arrived. False when the robot's pose is unknown or older than
  // kMaxPoseAgeS: `why` names what is missing ("no robot pose (map -> base_link)"), `detail`
  // tf's error or the pose's age.
  bool Sense(const ros::Time& now, stand_in_line::behavior::StandInLineInput* in, std::string* why,
             std::string* detail);
  // [s] of ROS time: navigation publishes map -> odom with every odometry message (tens of Hz),
  // so a pose this old means the chain has stopped; 2 s leaves room for a loaded machine.
  static constexpr double kMaxPoseAgeS = 2.0;
  // Which of `service`'s servers (a line that feeds several) are free, by the last servers_free
  // (brought to ~map_frame by tf): ServersFreeFor (conversions.h). None is free until a message
  // came, so the robot at the head of such a line waits at the post.
  std::vector<bool> ServersFree(const stand_in_line::behavior::ServicePoint& service);
  // True when every utterance sent has been reported spoken.
  bool SpeechDone() const;
  // The latest cup-holder image (grey), when one arrived since the last call.
  std::optional<cv::Mat> TakeCupImage();

  // Carries out a behaviour's requests: speech, pan-tilt, and the motion (`velocity`, else the
  // motion `goal` through GoToGoal from `robot`, else a stop) on cmd_vel unless `drive` is
  // false (navigation drives). Returns true when GoToGoal reports the goal reached.
  bool Act(const std::optional<stand_in_line::Pose2>& goal,
           const std::optional<stand_in_line::Velocity>& velocity,
           const std::optional<stand_in_line::behavior::PanTilt>& pan_tilt,
           const std::optional<std::string>& speech, const stand_in_line::Pose2& robot,
           bool drive = true);
  void Stop();
  // navigation/hold_localization and stereo/enable (published when they change).
  void SetPhase(bool hold_localization, bool perceive);
  // What the errand lacks from the other modules at ROS time `now`, for a failure's reason and
  // the log: "no people message for 6.0 s while looking: is stereo_vision running?" (perceiving,
  // and no detection for kPeopleSilentS since perception was enabled or the last one came),
  // "nobody takes speech/say: is text_to_speech running?" (utterances unspoken); "" when none.
  std::string MissingModules(const ros::Time& now) const;
  // True while perceiving with no detection for kPeopleSilentS (stereo_vision gone).
  bool DetectionsStopped(const ros::Time& now) const {
    return PeopleSilentFor(now) > kPeopleSilentS;
  }
  // [s] stereo_vision publishes a detection per frame (the paper's 0.8 s cycle): silence this long
  // while looking is a missing module, not a slow one.
  static constexpr double kPeopleSilentS = 3.0;
  // line_state and line_markers from the behaviour's line (`people` ahead of the robot, from
  // the head, map frame) at `service`; robot_place: people ahead, -1 = not in line; `server`:
  // the server of a line that feeds several that the robot goes to (robot_server, -1 = none).
  void PublishLine(const std::vector<stand_in_line::perception::DetectedPerson>& people,
                   const stand_in_line::behavior::ServicePoint& service, const std::string& state,
                   const stand_in_line::social::LineModel& model, const stand_in_line::Pose2& robot,
                   int robot_place, std::optional<int> server, const ros::Time& stamp);

  tf2_ros::Buffer& tf() { return tf_buffer_; }
  const std::string& map_frame() const { return map_frame_; }
  const std::string& base_frame() const { return base_frame_; }

 private:
  void OnPeople(const stand_in_line_msgs::PersonArray::ConstPtr& msg);
  void OnAnswer(const std_msgs::String& msg);
  void OnDone(const std_msgs::String& msg);
  void OnCupImage(const sensor_msgs::Image::ConstPtr& msg);
  void OnServersFree(const stand_in_line_msgs::ServersFree::ConstPtr& msg);
  // [s] without a detection while perceiving (since perception was enabled or the last one
  // came); 0 while not perceiving.
  double PeopleSilentFor(const ros::Time& now) const;

  BehaviorIoOptions options_;
  std::string map_frame_;
  std::string base_frame_;
  std::string pan_joint_;
  std::string tilt_joint_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<RangeInput> ranges_;

  std::optional<stand_in_line_msgs::PersonArray> people_;  // the last detection not yet used
  stand_in_line::behavior::Answer answer_ = stand_in_line::behavior::Answer::kNone;
  SpeechQueue speech_;  // sent and not yet spoken; said again when text_to_speech is back
  void KeepSpeech();
  std::optional<cv::Mat> cup_image_;
  std::optional<stand_in_line_msgs::ServersFree> servers_free_;  // the last one, in ~map_frame
  std::optional<bool> at_line_, perceive_;
  ros::Time perceive_since_, last_people_;  // perception last enabled; the last detection came

  ros::Publisher cmd_pub_, pan_tilt_pub_, say_pub_, line_pub_, markers_pub_, hold_pub_, enable_pub_;
  ros::Subscriber people_sub_, answer_sub_, done_sub_, cup_sub_, servers_sub_;
};

}  // namespace stand_in_line_ros
