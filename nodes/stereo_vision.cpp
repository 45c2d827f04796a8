// stereo_vision: people from the stereo pair (paper Table 1). Topics and parameters:
// include/stand_in_line/ros/stereo_vision_node.h.
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/stereo_vision_node.h"

int main(int argc, char** argv) {
  return stand_in_line_ros::RunNode<stand_in_line_ros::StereoVisionNode>(argc, argv,
                                                                         "stereo_vision");
}
