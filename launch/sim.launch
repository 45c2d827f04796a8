<launch>
  <!-- The simulated Xavier in a scenario's world: the sim node owns the time
       (/clock), the robot's module nodes run on it. Includable: coffee_run.launch adds the
       behaviour nodes. Topics: include/stand_in_line/ros/*_node.h.
       On the loopback (the master and the nodes on 127.0.0.1; scripts/ros_env.sh, which
       scripts/coffee_run.sh sources): export ROS_IP=127.0.0.1 first, unless you mean to open
       ROS to a network.
         roslaunch stand_in_line sim.launch [scenario:=...] [realtime_factor:=1.0] -->
  <arg name="scenario" default="$(find stand_in_line)/data/scenarios/coffee.yaml"
       doc="the simulator scenario (data/scenarios/*.yaml): the world, and the site whose map navigation uses"/>
  <arg name="realtime_factor" default="1.0"
       doc="sim seconds per wall second, in [0, 1000] (0: as fast as possible)"/>
  <arg name="camera_rate_hz" default="1.25"
       doc="[Hz] of sim time, the rendered stereo pair's rate (1.25: the paper's 800 ms cycle)"/>
  <arg name="seed" default="-1" doc="-1: the scenario's seed"/>
  <arg name="stereo_vision" default="true" doc="run the people detector on the rendered pair"/>

  <!-- The sim stands in for the robot's drivers (base, laser, sonar, bump, the stereo pair): the
       modules are robot.launch's, on the sim's time, with the scenario's site. The sim owns the
       time: it is required. The modules restart when they die (respawn, 1 s later): each starts
       from its parameters (navigation from the estimate it saved there, carried by the odometry
       since), and while one is gone the others stop the base (base_control: no command or stale
       sensors; the errand: no pose, include/stand_in_line/ros/errand_node.h). -->
  <node pkg="stand_in_line" type="sim" name="sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="package_root" value="$(find stand_in_line)"/>
    <rosparam command="load" file="$(find stand_in_line)/config/sim.yaml"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="camera_rate_hz" value="$(arg camera_rate_hz)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <include file="$(find stand_in_line)/launch/robot.launch">
    <arg name="use_sim_time" value="true"/>
    <!-- The robot's map is the scenario's site's (a real robot: a site file). -->
    <arg name="site" value="$(arg scenario)"/>
    <arg name="stereo_vision" value="$(arg stereo_vision)"/>
    <arg name="behaviours" value="false"/>
    <arg name="camera" value="/stereo"/>
  </include>
</launch>
