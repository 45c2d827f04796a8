// pan_tilt: the head's joints within the URDF's limits. Topics and parameters:
// include/stand_in_line/ros/pan_tilt_node.h.
#include "stand_in_line/ros/node.h"
#include "stand_in_line/ros/pan_tilt_node.h"

int main(int argc, char** argv) {
  return stand_in_line_ros::RunNode<stand_in_line_ros::PanTiltNode>(argc, argv, "pan_tilt");
}
