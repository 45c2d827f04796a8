<launch>
  <!-- The people detector behind any stereo camera: a driver and stereo_image_proc publish
       $(arg camera)/{left,right}/{image_rect,camera_info}; this node detects the people in the
       rectified pair and publishes them on /people (and /people_markers for rviz). The camera's
       whole pose comes from tf (pose_from_tf): each image's header.frame_id, the driver's optical
       frame, must be in tf from base_link (robot_state_publisher with the robot's URDF, or a
       static_transform_publisher for a fixed camera), so a fixed camera tilted on a mast and a
       pan-tilt head both work. Nothing else to set: remap by the arguments only.
         roslaunch stand_in_line stereo_vision.launch camera:=/stereo [input:=disparity]
         # a fixed camera 1.2 m up on the robot's front, tilted 10 degrees down:
         rosrun tf2_ros static_transform_publisher 0.2 0 1.2 -1.5708 0 -1.7453 base_link stereo_optical
       (the last three numbers: yaw, pitch, roll of the optical frame: -pi/2, 0, -(pi/2 + tilt)). -->
  <arg name="camera" default="/stereo"
       doc="the stereo camera's namespace: its left/ and right/ image_rect and camera_info (stereo_image_proc's)"/>
  <arg name="image" default="image_rect"
       doc="the rectified image topic under left/ and right/ (image_rect: grey; image_rect_color also works)"/>
  <arg name="transport" default="raw"
       doc="image_transport of the images (raw; compressed or theora where their plugins are installed)"/>
  <arg name="input" default="stereo"
       doc="stereo: the rectified pair (matched here by SGBM); disparity: stereo_image_proc's CAMERA/disparity (stereo_msgs/DisparityImage) with left/camera_info, no second matching"/>
  <arg name="config" default="$(find stand_in_line)/config/perception.yaml"
       doc="perception options (config/perception.yaml's keys; config/perception_street.yaml for 5-15 m)"/>
  <arg name="base_frame" default="base_link"
       doc="the frame the people are published in (level, on the floor: REP-103's base_link)"/>
  <arg name="people" default="/people" doc="the topic of the people (stand_in_line_msgs/PersonArray)"/>
  <arg name="respawn" default="true" doc="restart the node when it dies"/>

  <node pkg="stand_in_line" type="stereo_vision" name="stereo_vision" output="screen"
        respawn="$(arg respawn)" respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param name="frame_id" value="$(arg base_frame)"/>
    <param name="pose_from_tf" value="true"/>
    <param name="input" value="$(arg input)"/>
    <param name="image_transport" value="$(arg transport)"/>
    <remap from="left/image_rect" to="$(arg camera)/left/$(arg image)"/>
    <remap from="right/image_rect" to="$(arg camera)/right/$(arg image)"/>
    <remap from="left/camera_info" to="$(arg camera)/left/camera_info"/>
    <remap from="right/camera_info" to="$(arg camera)/right/camera_info"/>
    <remap from="disparity" to="$(arg camera)/disparity"/>
    <remap from="people" to="$(arg people)"/>
    <remap from="people_markers" to="$(arg people)_markers"/>
  </node>
</launch>
