// navigation: localization, planning and following with move_base's action. Topics and
// parameters: include/stand_in_line/ros/navigation_node.h.
#include "stand_in_line/ros/navigation_node.h"
#include "stand_in_line/ros/node.h"

int main(int argc, char** argv) {
  return stand_in_line_ros::RunNode<stand_in_line_ros::NavigationNode>(argc, argv, "navigation");
}
