// text_to_speech: espeak-ng speech, a WAV file per utterance. Topics and parameters:
// include/stand_in_line/ros/text_to_speech_node.h.
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/text_to_speech_node.h"

int main(int argc, char** argv) {
  return stand_in_line_ros::RunNode<stand_in_line_ros::TextToSpeechNode>(argc, argv,
                                                                         "text_to_speech");
}
