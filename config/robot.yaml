# The robot loop (include/stand_in_line/robot/robot_config.h: RobotLoopOptions), the same for
# the headless trials and the ROS nodes; every key at its default.
robot:
  perception_period_s: 0.8    # paper §4: 800 ms per stereo frame
  max_detection_range_m: 4.5
  turn_in_place_rad: 0.35
  heading_gain: 1.5
  distance_gain: 0.8
  plan_short_goals: true      # the line task's far or obstructed goals are planned (robot/motion.h)
  direct_goal_max_m: 1.5      # ... farther than this, or with a wall or table on the straight way
  handover_m: 0.3             # the last of a planned goal is driven directly
  localize_beyond_m: 0.0      # in the approach, localization holds only this near a point of service
  localization: mcl           # mcl (particle filter, config/navigation.yaml) | odometry
  initial_spread_m: 0.10      # the filter starts spread around the known start pose
  initial_spread_rad: 0.05
  sensing_timeout_s: 10.0     # no robot pose this long ends the errand failed
