cmake_minimum_required(VERSION 3.16)
project(stand_in_line_msgs)

# The package's messages and actions only (REP-144). Built on its own (a catkin workspace, or
# cmake -S stand_in_line_msgs) or, when no stand_in_line_msgs is found, as part of the
# stand_in_line build that contains it (../CMakeLists.txt).
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs actionlib_msgs)

add_message_files(DIRECTORY msg FILES Person.msg PersonArray.msg LineState.msg LineServers.msg
                  ServersFree.msg)
add_action_files(DIRECTORY action FILES StandInLine.action BuyCoffee.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs actionlib_msgs)
