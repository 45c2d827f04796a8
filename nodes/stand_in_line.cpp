// stand_in_line: the stand-in-line behaviour (paper §3.2) as an action server. Topics, action
// and parameters: include/stand_in_line/ros/errand_node.h.
#include "stand_in_line/ros/errand_node.h"
#include "stand_in_line/ros/node.h"

int main(int argc, char** argv) {
  return stand_in_line_ros::RunNode<
      stand_in_line_ros::ErrandNode<stand_in_line_msgs::StandInLineAction>>(argc, argv,
                                                                            "stand_in_line");
}
