// coffee_task: the coffee errand (paper Table 2) as an action server. Topics, actions and
// parameters: include/stand_in_line/ros/errand_node.h.
#include "stand_in_line/ros/errand_node.h"
#include "stand_in_line/ros/node.h"

int main(int argc, char** argv) {
  return stand_in_line_ros::RunNode<
      stand_in_line_ros::ErrandNode<stand_in_line_msgs::BuyCoffeeAction>>(argc, argv,
                                                                          "coffee_task");
}
