<launch>
  <!-- Bring-up on a real robot: the package's modules without the simulator, on wall time.
       What the robot's own drivers must provide (the names the simulator uses, sim.launch):
         base driver    takes base/cmd_vel (geometry_msgs/Twist, base_control's guarded command);
                        publishes odom (nav_msgs/Odometry, frame odom) and the odom -> base_link
                        tf, scan (sensor_msgs/LaserScan), sonar/<i> (sensor_msgs/Range, one topic
                        per transducer, ~sonars of them) and bump (std_msgs/Bool)
         stereo camera  a driver + stereo_image_proc under $(arg camera): left/ and right/
                        image_rect + camera_info (stereo_vision.launch, included)
         head           either this package's pan_tilt node (pan_tilt:=true: its joint_states are
                        the commanded positions reached at the URDF's speed), or the head's
                        driver: takes pan_tilt/command (sensor_msgs/JointState) and publishes
                        joint_states (pan_tilt:=false); a fixed camera needs neither
         robot_description  the URDF (the sensors' mounts: base_link -> laser, sonar_<i>,
                        camera optical frames), published by robot_state_publisher here
       The site file (robot/site.h, data/sites/foyer.yaml) gives the map and the points of
       service with their lines' directions. Then send a goal: rosrun stand_in_line order_coffee
       _x:=X _y:=Y (the cup brought to X, Y in map), or join_line _site:=... (one line). On the loopback unless ROS_IP says otherwise.
         roslaunch stand_in_line robot.launch site:=/path/to/site.yaml [camera:=/stereo] -->
  <arg name="site" default="$(find stand_in_line)/data/sites/foyer.yaml"
       doc="the site file: the map and the points of service (include/stand_in_line/robot/site.h; default the shipped foyer)"/>
  <arg name="urdf" default="$(find stand_in_line)/urdf/xavier.urdf"
       doc="the robot's URDF (the sensors' mounts and the head's joints and limits)"/>
  <arg name="camera" default="/stereo" doc="the stereo camera's namespace (stereo_vision.launch)"/>
  <arg name="pan_tilt" default="true"
       doc="run the pan_tilt node (false: the head's driver publishes joint_states, or the camera is fixed)"/>
  <arg name="sonars" default="24" doc="sonar transducers in the ring (topics sonar/0 ...)"/>
  <arg name="coffee" default="true" doc="run the coffee errand's node (action buy_coffee)"/>
  <arg name="rviz" default="false" doc="true: open rviz with config/stand_in_line.rviz"/>
  <arg name="stereo_vision" default="true" doc="run the people detector (stereo_vision.launch)"/>
  <arg name="behaviours" default="true"
       doc="run the behaviour nodes stand_in_line and coffee_task (sim.launch: false; its callers add their own)"/>
  <arg name="use_sim_time" default="false"
       doc="true only under a simulator that publishes /clock (sim.launch includes this file so)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <param name="robot_description" textfile="$(arg urdf)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"
        respawn="true" respawn_delay="1"/>

  <node pkg="stand_in_line" type="base_control" name="base_control" output="screen"
        respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(find stand_in_line)/config/navigation.yaml"/>
    <param name="sonars" value="$(arg sonars)"/>
  </node>

  <node pkg="stand_in_line" type="navigation" name="navigation" output="screen"
        respawn="true" respawn_delay="1">
    <param name="site" value="$(arg site)"/>
    <rosparam command="load" file="$(find stand_in_line)/config/navigation.yaml"/>
    <param name="sonars" value="$(arg sonars)"/>
  </node>

  <node pkg="stand_in_line" type="pan_tilt" name="pan_tilt" output="screen" if="$(arg pan_tilt)"
        respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(find stand_in_line)/config/pan_tilt.yaml"/>
  </node>

  <node pkg="stand_in_line" type="text_to_speech" name="text_to_speech" output="screen"
        respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(find stand_in_line)/config/speech.yaml"/>
  </node>

  <include file="$(find stand_in_line)/launch/stereo_vision.launch" if="$(arg stereo_vision)">
    <arg name="camera" value="$(arg camera)"/>
    <arg name="people" value="people"/>
  </include>

  <node pkg="stand_in_line" type="stand_in_line" name="stand_in_line" output="screen"
        if="$(arg behaviours)" respawn="true" respawn_delay="1">
    <param name="package_root" value="$(find stand_in_line)"/>
    <rosparam command="load" file="$(find stand_in_line)/config/robot.yaml"/>
    <rosparam command="load" file="$(find stand_in_line)/config/behavior.yaml"/>
    <param name="site" value="$(arg site)"/>
    <param name="sonar_count" value="$(arg sonars)"/>
  </node>

  <node pkg="stand_in_line" type="coffee_task" name="coffee_task" output="screen"
        if="$(eval coffee and behaviours)" respawn="true" respawn_delay="1">
    <param name="package_root" value="$(find stand_in_line)"/>
    <rosparam command="load" file="$(find stand_in_line)/config/robot.yaml"/>
    <rosparam command="load" file="$(find stand_in_line)/config/behavior.yaml"/>
    <param name="site" value="$(arg site)"/>
    <param name="sonar_count" value="$(arg sonars)"/>
  </node>

  <node pkg="rviz" type="rviz" name="rviz" if="$(arg rviz)"
        args="-d $(find stand_in_line)/config/stand_in_line.rviz"/>
</launch>
