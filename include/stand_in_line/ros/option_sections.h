#pragma once

// The top-level keys of each node's options file: what <rosparam command="load"
// file="config/X.yaml"/> puts under the node's ~, and NodeParams::Options reads back from the
// parameter server. test/ros/option_params_test.cpp checks every shipped file against these.

#include <string>
#include <vector>

namespace stand_in_line_ros {

// config/navigation.yaml (navigation and base_control).
inline const std::vector<std::string> kNavigationSections = {
    "particle_filter", "planner", "follower", "base_control", "navigator"};
// config/perception.yaml and config/perception_street.yaml (stereo_vision).
inline const std::vector<std::string> kPerceptionSections = {
    "stereo",     "estimate_floor", "floor", "distance_map", "smoothing",
    "clustering", "landmarks",      "hough", "orientation"};
// config/sim.yaml (sim).
inline const std::vector<std::string> kSimSections = {"simulation", "crowd", "base"};
// config/pan_tilt.yaml (pan_tilt): flat keys.
inline const std::vector<std::string> kPanTiltKeys = {"max_speed_rad_s", "rate_hz"};
// config/speech.yaml (text_to_speech): flat keys.
inline const std::vector<std::string> kSpeechKeys = {"voice", "rate_wpm", "pitch", "volume",
                                                     "word_gap_10ms"};
// config/robot.yaml and config/behavior.yaml, both loaded (stand_in_line, coffee_task).
inline const std::vector<std::string> kErrandSections = {"robot", "stand_in_line", "coffee_task",
                                                         "line_model"};

}  // namespace stand_in_line_ros
