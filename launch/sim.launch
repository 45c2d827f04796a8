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

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find stand_in_line)/urdf/xavier.urdf"/>
  <!-- The robot's modules restart when they die (respawn, 2 s later): each starts from its
       parameters alone (navigation from the first odometry pose), and while one is gone the
       others stop the base (base_control: no command or stale sensors; the errand: no pose,
       include/stand_in_line/ros/errand_node.h). The sim owns the time: it is required. -->
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"
        respawn="true" respawn_delay="2"/>

  <node pkg="stand_in_line" type="sim" name="sim" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="config" value="$(find stand_in_line)/config/sim.yaml"/>
    <param name="realtime_factor" value="$(arg realtime_factor)"/>
    <param name="camera_rate_hz" value="$(arg camera_rate_hz)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>

  <node pkg="stand_in_line" type="base_control" name="base_control" output="screen"
        respawn="true" respawn_delay="2">
    <param name="config" value="$(find stand_in_line)/config/navigation.yaml"/>
  </node>

  <node pkg="stand_in_line" type="navigation" name="navigation" output="screen"
        respawn="true" respawn_delay="2">
    <!-- The robot's map is the scenario's site's (a real robot: a site file, robot.launch). -->
    <param name="site" value="$(arg scenario)"/>
    <param name="config" value="$(find stand_in_line)/config/navigation.yaml"/>
  </node>

  <node pkg="stand_in_line" type="pan_tilt" name="pan_tilt" output="screen"
        respawn="true" respawn_delay="2">
    <param name="config" value="$(find stand_in_line)/config/pan_tilt.yaml"/>
  </node>

  <node pkg="stand_in_line" type="text_to_speech" name="text_to_speech" output="screen"
        respawn="true" respawn_delay="2">
    <param name="config" value="$(find stand_in_line)/config/speech.yaml"/>
  </node>

  <node pkg="stand_in_line" type="stereo_vision" name="stereo_vision" output="screen"
        if="$(arg stereo_vision)" respawn="true" respawn_delay="2">
    <param name="config" value="$(find stand_in_line)/config/perception.yaml"/>
    <!-- The camera's whole pose from tf, as on a real robot (stereo_vision.launch): the left
         image's frame, camera_left_optical, in base_link through the head's joints
         (robot_state_publisher on pan_tilt's joint_states). The people come out in base_link,
         so that the behaviour nodes can bring them to map with tf2
         (include/stand_in_line/ros/stereo_vision_node.h). -->
    <param name="pose_from_tf" value="true"/>
    <remap from="left/image_rect" to="stereo/left/image_rect"/>
    <remap from="right/image_rect" to="stereo/right/image_rect"/>
    <remap from="left/camera_info" to="stereo/left/camera_info"/>
    <remap from="right/camera_info" to="stereo/right/camera_info"/>
  </node>
</launch>
