#include "stand_in_line/ros/text_to_speech_node.h"

#include <cstdio>
#include <filesystem>
#include <regex>

#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/option_sections.h"

namespace stand_in_line_ros {

namespace fs = std::filesystem;
using stand_in_line::speech::SpeechOptions;

namespace {

// Highest NNN of NNN.wav in `dir`, or 0.
int HighestNumber(const fs::path& dir) {
  int highest = 0;
  const std::regex pattern("([0-9]+)\\.wav");
  std::smatch match;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, match, pattern)) highest = std::max(highest, std::stoi(match[1]));
  }
  return highest;
}

}  // namespace

bool HavePlaybackDevice() {
  std::error_code ec;
  if (!fs::is_directory("/dev/snd", ec)) return false;
  const std::regex playback("pcmC[0-9]+D[0-9]+p");
  for (const auto& entry : fs::directory_iterator("/dev/snd", ec)) {
    if (std::regex_match(entry.path().filename().string(), playback)) return true;
  }
  return false;
}

TextToSpeechNode::TextToSpeechNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : TextToSpeechNode(nh, private_nh, NodeParams(private_nh)) {}

// The synthesizer (a member without a default) is built from the options first, in the
// initializer list; the body reads the other parameters from the same `params`.
TextToSpeechNode::TextToSpeechNode(ros::NodeHandle nh, ros::NodeHandle private_nh,
                                   NodeParams params)
    : synthesizer_(LoadOptions<SpeechOptions>(params.Options(kSpeechKeys))) {
  output_dir_ = params.Get<std::string>("output_dir", RosHome() + "/speech");
  const auto play = params.Get<std::string>("play", "auto");
  const auto player = params.Get<std::string>("player", "aplay -q");
  params.Finish();
  if (play != "never" && play != "always" && play != "auto") {
    throw stand_in_line::OptionError(private_nh.resolveName("play") +
                                     ": must be auto, always or never, got '" + play + "'");
  }
  const auto refuse = [&](const std::string& why) {
    throw stand_in_line::OptionError(private_nh.resolveName("player") + ": " + why);
  };
  try {
    player_ = stand_in_line::speech::ParsePlayer(player);
  } catch (const std::invalid_argument& e) {
    refuse(e.what());
  }
  // The player is run directly (no shell). Playing "always" needs it to be an executable; so does
  // "auto" when a program of that name exists but is not one (a directory, a data file).
  const auto program = stand_in_line::speech::FindExecutable(player_.program);
  const bool named_path = player_.program.find('/') != std::string::npos;
  if (play == "always" && !program) {
    refuse("'" + player_.program + "' is not an executable file" + (named_path ? "" : " on PATH"));
  }
  if (play == "auto" && !program && named_path && fs::exists(player_.program)) {
    refuse("'" + player_.program + "' is not an executable file");
  }
  play_ = play == "always" || (play == "auto" && program && HavePlaybackDevice());
  std::error_code ec;
  fs::create_directories(output_dir_, ec);
  if (ec || !fs::is_directory(output_dir_)) {
    throw stand_in_line::OptionError(private_nh.resolveName("output_dir") + ": cannot create '" +
                                     output_dir_ + "' (" + ec.message() + ")");
  }
  next_number_ = HighestNumber(output_dir_) + 1;
  done_pub_ = nh.advertise<std_msgs::String>("speech/done", 10);
  file_pub_ = nh.advertise<std_msgs::String>("speech/file", 10);
  health_ = std::make_unique<NodeDiagnostics>(nh, private_nh, "speech");
  health_->Add("speech", [this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    if (failing_) {
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                     "the last utterance failed: " + last_failure_);
    } else {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, play_ ? "speaking" : "writing WAVs");
    }
    status.add("utterances", spoken_);
    status.add("failed", failed_);
  });
  say_sub_ = nh.subscribe("speech/say", 10, &TextToSpeechNode::OnSay, this);
  ROS_INFO("text_to_speech: voice '%s', WAV files in %s, %s", synthesizer_.options().voice.c_str(),
           output_dir_.c_str(),
           play_ ? ("playing with " + player_.program).c_str() : "not playing");
}

void TextToSpeechNode::OnSay(const std_msgs::String& msg) {
  try {
    const auto wave = synthesizer_.Synthesize(msg.data);
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.wav", next_number_++);
    const std::string path = (fs::path(output_dir_) / name).string();
    stand_in_line::speech::WriteWav(path, wave);
    ROS_INFO("text_to_speech: \"%s\" (%.1f s) -> %s", msg.data.c_str(), wave.Seconds(),
             path.c_str());
    std_msgs::String file;
    file.data = path;
    file_pub_.publish(file);
    failing_ = false;
    if (play_) {
      const int rc = stand_in_line::speech::Play(player_, path);
      if (rc != 0) {
        ROS_WARN("text_to_speech: %s exited with %d", player_.program.c_str(), rc);
        failing_ = true;
        last_failure_ = player_.program + " exited with " + std::to_string(rc);
      }
    }
  } catch (const std::exception& e) {
    ROS_ERROR("text_to_speech: cannot speak \"%s\": %s", msg.data.c_str(), e.what());
    failing_ = true;
    last_failure_ = e.what();
  }
  ++spoken_;
  if (failing_) ++failed_;
  // Done is published even after a failure, so that a waiting behaviour does not hang; the
  // error is in the log.
  done_pub_.publish(msg);
}

}  // namespace stand_in_line_ros
