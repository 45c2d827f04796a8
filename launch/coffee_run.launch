<launch>
  <!-- A coffee run on the simulated Xavier (paper §4, Table 2): sim.launch's world and modules,
       plus the behaviour nodes (stand_in_line, coffee_task), the order (order_coffee, sent at
       once), and rviz when asked. The launch ends when order_coffee does (required): it prints
       the errand's steps and exits 0 when the cup was delivered. roslaunch itself returns 0
       either way (ros_comm #919): scripts/coffee_run.sh returns order_coffee's outcome.
       On the loopback (the master and the nodes on 127.0.0.1; scripts/ros_env.sh, which
       scripts/coffee_run.sh sources): export ROS_IP=127.0.0.1 first, unless you mean to open
       ROS to a network.
         roslaunch stand_in_line coffee_run.launch [scenario:=...] [rviz:=true]
                   [realtime_factor:=1.0] -->
  <arg name="scenario" default="$(find stand_in_line)/data/scenarios/coffee.yaml"
       doc="the simulator scenario (data/scenarios/*.yaml): the world, and the site whose counters the errand uses"/>
  <arg name="rviz" default="false"
       doc="true: open rviz with config/stand_in_line.rviz"/>
  <arg name="realtime_factor" default="1.0"
       doc="sim seconds per wall second, in [0, 1000] (0: as fast as possible)"/>
  <arg name="seed" default="-1" doc="-1: the scenario's seed"/>
  <arg name="order" default="true" doc="run order_coffee (false: send the goal yourself)"/>

  <include file="$(find stand_in_line)/launch/sim.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="realtime_factor" value="$(arg realtime_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>

  <!-- respawn: it comes back idle (the goal it ran is lost: its client must send it again). -->
  <node pkg="stand_in_line" type="coffee_task" name="coffee_task" output="screen"
        respawn="true" respawn_delay="1">
    <param name="package_root" value="$(find stand_in_line)"/>
    <rosparam command="load" file="$(find stand_in_line)/config/robot.yaml"/>
    <rosparam command="load" file="$(find stand_in_line)/config/behavior.yaml"/>
    <!-- The counters are the scenario's site's (a real robot: a site file). -->
    <param name="site" value="$(arg scenario)"/>
  </node>

  <!-- The line behaviour on its own (action stand_in_line), idle until given a goal (by hand,
       e.g. rosrun stand_in_line join_line _site:=...; line_run.launch does that); the errand
       runs its own line step, so do not send it one while an errand runs (both would drive
       cmd_vel). -->
  <!-- respawn: it comes back idle (the goal it ran is lost: its client must send it again). -->
  <node pkg="stand_in_line" type="stand_in_line" name="stand_in_line" output="screen"
        respawn="true" respawn_delay="1">
    <param name="package_root" value="$(find stand_in_line)"/>
    <rosparam command="load" file="$(find stand_in_line)/config/robot.yaml"/>
    <rosparam command="load" file="$(find stand_in_line)/config/behavior.yaml"/>
  </node>

  <node pkg="stand_in_line" type="order_coffee" name="order_coffee" output="screen"
        required="true" if="$(arg order)">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="auto" value="true"/>
  </node>

  <node pkg="rviz" type="rviz" name="rviz" if="$(arg rviz)"
        args="-d $(find stand_in_line)/config/stand_in_line.rviz"/>
</launch>
