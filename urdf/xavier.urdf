<?xml version="1.0"?>
<!-- Xavier (Nakauchi and Simmons, Sec. 4): a 24-inch (0.61 m) RWI synchronous-drive base with bump
     panels, a ring of 24 sonars, a front-pointing laser light strip at the height of human legs,
     a Directed Perception pan-tilt head with two cameras, and a cup holder in front.
     Plain URDF (no xacro). Frames follow REP-103: x forward, y left, z up [m, rad].
     base_link: on the floor under the centre of the base. Sensor-model parameters (cone angle,
     field of view, beams, ranges, noise) are in xavier_sensors.yaml next to this file.
     Dimensions other than the base diameter, the 24 sonars and the 30 degree laser field of view
     (paper, Sec. 4) are chosen: base height 0.80, sonar ring at 0.30, laser at 0.45 (leg height,
     paper Sec. 3.2), head centre at 1.30, stereo baseline 0.20 (camera_left at +0.10 y, camera_right
     at -0.10 y of the tilt axis, both 0.05 forward and 0.05 above it). Pan/tilt limits chosen near a
     PTU-46 class head: pan +-159 deg, tilt 31 deg up (-0.541 rad) to 47 deg down (+0.820 rad);
     REP-103: positive rotation about y pitches the cameras down. -->
<robot name="xavier">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.40" rpy="0 0 0"/>
      <geometry><cylinder radius="0.305" length="0.80"/></geometry>
      <!-- Teal in rviz (config/stand_in_line.rviz; the screenshot test looks for it). -->
      <material name="xavier_teal"><color rgba="0.0 0.5 0.5 1.0"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.40" rpy="0 0 0"/>
      <geometry><cylinder radius="0.305" length="0.80"/></geometry>
    </collision>
  </link>

  <!-- Bump panels: the lowest band of the base's skin; contact with it is a bump. -->
  <link name="bumper">
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.310" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="bumper_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bumper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Sonar ring: 24 transducers every 15 degrees on the base's skin, each facing outward. -->
  <link name="sonar_0"/>
  <joint name="sonar_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_0"/>
    <origin xyz="0.305000 0.000000 0.3" rpy="0 0 0.000000"/>
  </joint>
  <link name="sonar_1"/>
  <joint name="sonar_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_1"/>
    <origin xyz="0.294607 0.078940 0.3" rpy="0 0 0.261799"/>
  </joint>
  <link name="sonar_2"/>
  <joint name="sonar_2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_2"/>
    <origin xyz="0.264138 0.152500 0.3" rpy="0 0 0.523599"/>
  </joint>
  <link name="sonar_3"/>
  <joint name="sonar_3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_3"/>
    <origin xyz="0.215668 0.215668 0.3" rpy="0 0 0.785398"/>
  </joint>
  <link name="sonar_4"/>
  <joint name="sonar_4_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_4"/>
    <origin xyz="0.152500 0.264138 0.3" rpy="0 0 1.047198"/>
  </joint>
  <link name="sonar_5"/>
  <joint name="sonar_5_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_5"/>
    <origin xyz="0.078940 0.294607 0.3" rpy="0 0 1.308997"/>
  </joint>
  <link name="sonar_6"/>
  <joint name="sonar_6_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_6"/>
    <origin xyz="0.000000 0.305000 0.3" rpy="0 0 1.570796"/>
  </joint>
  <link name="sonar_7"/>
  <joint name="sonar_7_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_7"/>
    <origin xyz="-0.078940 0.294607 0.3" rpy="0 0 1.832596"/>
  </joint>
  <link name="sonar_8"/>
  <joint name="sonar_8_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_8"/>
    <origin xyz="-0.152500 0.264138 0.3" rpy="0 0 2.094395"/>
  </joint>
  <link name="sonar_9"/>
  <joint name="sonar_9_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_9"/>
    <origin xyz="-0.215668 0.215668 0.3" rpy="0 0 2.356194"/>
  </joint>
  <link name="sonar_10"/>
  <joint name="sonar_10_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_10"/>
    <origin xyz="-0.264138 0.152500 0.3" rpy="0 0 2.617994"/>
  </joint>
  <link name="sonar_11"/>
  <joint name="sonar_11_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_11"/>
    <origin xyz="-0.294607 0.078940 0.3" rpy="0 0 2.879793"/>
  </joint>
  <link name="sonar_12"/>
  <joint name="sonar_12_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_12"/>
    <origin xyz="-0.305000 0.000000 0.3" rpy="0 0 3.141593"/>
  </joint>
  <link name="sonar_13"/>
  <joint name="sonar_13_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_13"/>
    <origin xyz="-0.294607 -0.078940 0.3" rpy="0 0 3.403392"/>
  </joint>
  <link name="sonar_14"/>
  <joint name="sonar_14_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_14"/>
    <origin xyz="-0.264138 -0.152500 0.3" rpy="0 0 3.665191"/>
  </joint>
  <link name="sonar_15"/>
  <joint name="sonar_15_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_15"/>
    <origin xyz="-0.215668 -0.215668 0.3" rpy="0 0 3.926991"/>
  </joint>
  <link name="sonar_16"/>
  <joint name="sonar_16_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_16"/>
    <origin xyz="-0.152500 -0.264138 0.3" rpy="0 0 4.188790"/>
  </joint>
  <link name="sonar_17"/>
  <joint name="sonar_17_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_17"/>
    <origin xyz="-0.078940 -0.294607 0.3" rpy="0 0 4.450590"/>
  </joint>
  <link name="sonar_18"/>
  <joint name="sonar_18_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_18"/>
    <origin xyz="-0.000000 -0.305000 0.3" rpy="0 0 4.712389"/>
  </joint>
  <link name="sonar_19"/>
  <joint name="sonar_19_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_19"/>
    <origin xyz="0.078940 -0.294607 0.3" rpy="0 0 4.974188"/>
  </joint>
  <link name="sonar_20"/>
  <joint name="sonar_20_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_20"/>
    <origin xyz="0.152500 -0.264138 0.3" rpy="0 0 5.235988"/>
  </joint>
  <link name="sonar_21"/>
  <joint name="sonar_21_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_21"/>
    <origin xyz="0.215668 -0.215668 0.3" rpy="0 0 5.497787"/>
  </joint>
  <link name="sonar_22"/>
  <joint name="sonar_22_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_22"/>
    <origin xyz="0.264138 -0.152500 0.3" rpy="0 0 5.759587"/>
  </joint>
  <link name="sonar_23"/>
  <joint name="sonar_23_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_23"/>
    <origin xyz="0.294607 -0.078940 0.3" rpy="0 0 6.021386"/>
  </joint>

  <!-- Laser light strip: front-pointing, at the height of human legs. -->
  <link name="laser"/>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser"/>
    <origin xyz="0.30 0 0.45" rpy="0 0 0"/>
  </joint>

  <!-- Pan-tilt head. -->
  <link name="pan_link"/>
  <joint name="pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="pan_link"/>
    <origin xyz="0 0 1.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.775" upper="2.775" effort="10" velocity="2.0"/>
  </joint>
  <link name="tilt_link"/>
  <joint name="tilt_joint" type="revolute">
    <parent link="pan_link"/>
    <child link="tilt_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.541" upper="0.820" effort="10" velocity="2.0"/>
  </joint>
  <!-- Camera body frames (x forward along the optical axis, y left, z up), 0.20 m apart. -->
  <link name="camera_left"/>
  <joint name="camera_left_joint" type="fixed">
    <parent link="tilt_link"/>
    <child link="camera_left"/>
    <origin xyz="0.05 0.10 0.05" rpy="0 0 0"/>
  </joint>
  <link name="camera_right"/>
  <joint name="camera_right_joint" type="fixed">
    <parent link="tilt_link"/>
    <child link="camera_right"/>
    <origin xyz="0.05 -0.10 0.05" rpy="0 0 0"/>
  </joint>
  <!-- Their optical frames (the ROS camera convention: z along the optical axis, x right, y down):
       the frames of the images and camera_info the sim publishes. -->
  <link name="camera_left_optical"/>
  <joint name="camera_left_optical_joint" type="fixed">
    <parent link="camera_left"/>
    <child link="camera_left_optical"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="camera_right_optical"/>
  <joint name="camera_right_optical_joint" type="fixed">
    <parent link="camera_right"/>
    <child link="camera_right_optical"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- Cup holder on the front of the base, in view when the head tilts down. -->
  <link name="cup_holder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.10"/></geometry>
    </visual>
  </link>
  <joint name="cup_holder_joint" type="fixed">
    <parent link="base_link"/>
    <child link="cup_holder"/>
    <origin xyz="0.35 0 0.80" rpy="0 0 0"/>
  </joint>
</robot>
