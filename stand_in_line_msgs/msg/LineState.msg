# The line of people as the stand-in-line behaviour sees it (paper Sec. 3.2), in header.frame_id.

Header header
geometry_msgs/Point service  # [m] the point of service (the line's head is nearest it)
float64 direction            # [rad] direction the line extends from the point of service
Person[] people              # the people in line, ordered from the head (people[0], being served)
int32 end                    # index in people of the line's last person; -1 = nobody in line
geometry_msgs/Pose2D join    # [m, rad] where the robot joins: behind the end, facing along the line
# The robot's place: 0 = at the head (next to be served), k = k people ahead of it, -1 = not in line.
int32 robot_place
string robot_state           # the behaviour's state (behavior/stand_in_line.h: ToString(LineState))
# A line that feeds several servers: the server the robot goes to (an index into its servers, in
# the order of the StandInLine goal's or the scenario's), -1 = none.
int32 robot_server
