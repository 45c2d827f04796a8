<launch>
  <!-- The robot stands in a scenario's line (paper §3.2) on the simulated Xavier: sim.launch's
       world and modules, the stand_in_line behaviour, and join_line, which sends it the goal of
       the scenario's line (its servers too, for a line that feeds several: feeds.yaml) and
       exits 0 when the robot was served. The launch ends when join_line does (required).
       On the loopback (the master and the nodes on 127.0.0.1; scripts/ros_env.sh, which
       scripts/coffee_run.sh sources): export ROS_IP=127.0.0.1 first, unless you mean to open
       ROS to a network.
         roslaunch stand_in_line line_run.launch scenario:=$(rospack find stand_in_line)/data/scenarios/feeds.yaml
                   [line:=queue] [rviz:=true] [realtime_factor:=1.0] -->
  <arg name="scenario" default="$(find stand_in_line)/data/scenarios/straight_3.yaml"
       doc="the simulator scenario (data/scenarios/*.yaml): the world, and the site whose line to join"/>
  <!-- Not empty: roslaunch lists an argument whose default is empty as required. -->
  <arg name="line" default="(first)"
       doc="the service point whose line to join ('(first)': the scenario's first line)"/>
  <arg name="rviz" default="false"
       doc="true: open rviz with config/stand_in_line.rviz"/>
  <arg name="realtime_factor" default="1.0"
       doc="sim seconds per wall second, in [0, 1000] (0: as fast as possible)"/>
  <arg name="seed" default="-1" doc="-1: the scenario's seed"/>
  <arg name="join" default="true" doc="run join_line (false: send the goal yourself)"/>

  <include file="$(find stand_in_line)/launch/sim.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>

  <!-- respawn: it comes back idle (the goal it ran is lost: its client must send it again). -->
  <node pkg="stand_in_line" type="stand_in_line" name="stand_in_line" output="screen"
        respawn="true" respawn_delay="1">
    <param name="package_root" value="$(find stand_in_line)"/>
    <rosparam command="load" file="$(find stand_in_line)/config/robot.yaml"/>
    <rosparam command="load" file="$(find stand_in_line)/config/behavior.yaml"/>
    <!-- The site's map: the behaviour's far or obstructed goals go to move_base (navigation). -->
    <param name="site" value="$(arg scenario)"/>
  </node>

  <node pkg="stand_in_line" type="join_line" name="join_line" output="screen" required="true"
        if="$(arg join)">
    <param name="site" value="$(arg scenario)"/>
    <param name="line" value="$(arg line)" unless="$(eval line == '(first)')"/>
  </node>

  <node pkg="rviz" type="rviz" name="rviz" if="$(arg rviz)"
        args="-d $(find stand_in_line)/config/stand_in_line.rviz"/>
</launch>
