<?xml version="1.0"?>
<package format="3">
  <name>stand_in_line_msgs</name>
  <version>0.1.0</version>
  <description>
    The messages and actions of stand_in_line (REP-144): the people the stereo detector finds,
    the line of people the robot sees, the servers of a line, and the stand-in-line and coffee
    errand actions. Depends on message packages only, so that a consumer of the people or a
    client of the actions builds without the robot's libraries (Bullet, OpenCV, espeak-ng).
  </description>
  <maintainer email="stand_in_line@example.org">stand_in_line developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>
</package>
