# One line that feeds several servers (banks, airports, paper Sec. 5): where it waits, and which
# of its servers are free. Part of stand_in_line_msgs/ServersFree.
geometry_msgs/Point service     # [m] the line's point of service: the post where its head waits
geometry_msgs/Pose2D[] servers  # [m, rad] where each server's customer stands, facing the counter
bool[] free                     # per server: nobody is there or walking there
