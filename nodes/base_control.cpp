// base_control: every velocity request through the last guard. Topics and parameters:
// include/stand_in_line/ros/base_control_node.h.
#include "stand_in_line/ros/base_control_node.h"
#include "stand_in_line/ros/node.h"

int main(int argc, char** argv) {
  return stand_in_line_ros::RunNode<stand_in_line_ros::BaseControlNode>(argc, argv, "base_control");
}
