<?xml version="1.0"?>
<package format="3">
  <name>stand_in_line</name>
  <version>0.1.0</version>
  <description>
    A social robot that stands in line (Nakauchi and Simmons): stereo people detection, the
    personal-space model of a line of people, the stand-in-line behaviour and the coffee run,
    with a Bullet simulation of the robot Xavier and the people who queue.
  </description>
  <maintainer email="stand_in_line@example.org">stand_in_line developers</maintainer>
  <license>BSD-3-Clause</license>

  <!-- scripts/deps.sh maps each key below to its Debian package and installs them: this file is
       the one list of dependencies. -->
  <buildtool_depend>catkin</buildtool_depend>

  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json3-dev</depend>
  <depend>bullet</depend>
  <depend>urdfdom</depend>

  <!-- The ROS 1 layer (nodes, dynamic_reconfigure) and real speech. The messages and actions are
       stand_in_line_msgs (in ./stand_in_line_msgs, REP-144), built with this package unless a
       workspace has it already (CMakeLists.txt). -->
  <depend>stand_in_line_msgs</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>message_filters</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>rosbag</depend>
  <depend>cv_bridge</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>libespeak-ng-dev</depend>
  <depend>std_srvs</depend>
  <depend>stereo_msgs</depend>
  <depend>image_transport</depend>
  <depend>diagnostic_updater</depend>
  <exec_depend>ros_base</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- What a ROS user types: rosrun and roscd (rosbash), tf2's tools (view_frames, tf2_echo,
       tf2_monitor), and rostopic echo / hz on every topic of the package: each message key
       here maps to its C++ headers and its Python module (scripts/deps.sh), and these two are
       the types on /tf and /clock. -->
  <exec_depend>rosbash</exec_depend>
  <exec_depend>tf2_tools</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>libpcl-all-dev</test_depend>
  <test_depend>clang-format</test_depend>
  <test_depend>clang-tidy</test_depend>
  <!-- scripts/sanitize.sh and scripts/fuzz.sh: clang with ASan, UBSan and libFuzzer. -->
  <test_depend>clang</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>catkin_lint</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
  <!-- Sharded trials (scripts/trials.sbatch, scripts/trials_parallel.sh): their tests start a
       one-node Slurm (slurmctld, slurmd, munge) and run GNU parallel on this host. These keys
       are Debian package names (rosdep has no key for them), like libespeak-ng-dev. -->
  <test_depend>slurm-wlm</test_depend>
  <test_depend>munge</test_depend>
  <test_depend>parallel</test_depend>
</package>
