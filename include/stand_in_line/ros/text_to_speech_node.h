#pragma once

// text_to_speech: real speech with espeak-ng (the Text-to-Speech module of the paper's Figure 12).
//
// Subscribes:
//   speech/say     std_msgs/String   an utterance; utterances are spoken in order
// Publishes:
//   speech/done   std_msgs/String   the utterance, once its WAV is written (and played)
//   speech/file   std_msgs/String   the WAV file of that utterance (before done)
// Parameters (private; an unknown one is an error):
//   ~voice, ~rate_wpm, ~pitch, ~volume, ~word_gap_10ms  the options (config/speech.yaml's keys,
//                loaded with <rosparam command="load">); or ~config, that YAML's path;
//                neither: built-in defaults
//   ~output_dir  where the WAV files go (default $ROS_HOME/speech); files are NNNNNN.wav,
//                numbered on from the highest number already there
//   ~play        "auto" (default: with aplay when a playback device exists under /dev/snd),
//                "always" (always run ~player; a failure is logged) or "never"
//   ~player      the player: a program and plain arguments, given the file as its last argument
//                and run without a shell (default "aplay -q"); a program without a '/' is
//                looked up on PATH. Refused at start-up (with "always", or when it names a file
//                that is not executable) unless it is an executable; shell syntax is refused

#include <memory>
#include <string>

#include <ros/ros.h>
#include <std_msgs/String.h>

#include "stand_in_line/ros/diagnostics.h"
#include "stand_in_line/ros/node.h"
#include "stand_in_line/speech/player.h"
#include "stand_in_line/speech/speech_synthesizer.h"

namespace stand_in_line_ros {

// True when a sound playback device exists (/dev/snd/pcmC*D*p).
bool HavePlaybackDevice();

class TextToSpeechNode {
 public:
  TextToSpeechNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  TextToSpeechNode(ros::NodeHandle nh, ros::NodeHandle private_nh, NodeParams params);
  void OnSay(const std_msgs::String& msg);

  stand_in_line::speech::SpeechSynthesizer synthesizer_;
  std::string output_dir_;
  stand_in_line::speech::PlayerCommand player_;
  bool play_ = false;
  int next_number_ = 0;
  ros::Publisher done_pub_;
  ros::Publisher file_pub_;
  ros::Subscriber say_sub_;
  int spoken_ = 0, failed_ = 0;
  std::string last_failure_;
  bool failing_ = false;  // the last utterance failed (to synthesize, write or play)
  std::unique_ptr<NodeDiagnostics> health_;
};

}  // namespace stand_in_line_ros
