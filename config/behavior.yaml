# Behaviour options: standing in line (paper §3.2) and the coffee errand (Table 2). These are the
# built-in defaults; unknown keys are errors. Values the paper gives cite it; the others are
# chosen, with their reasons beside each field in include/stand_in_line/behavior/*.h.
stand_in_line:
  look_distance_m: 1.5          # paper §3.2/§5: view the line from 150 cm
  max_speed_mps: 0.2            # paper §5: 20 cm/s
  max_turn_rate_radps: 0.5
  goal_tolerance_m: 0.10
  goal_tolerance_rad: 0.2
  server_reach_m: 0.3           # blocked this close to a till: at the till
  server_settle_s: 5.0
  same_person_m: 0.3
  flip_rad: 2.0943951023931953   # a re-detection this far off the known facing is a front-back flip
  max_looks: 12
  person_center_offset_m: 0.15
  spacing_deadband_m: 0.10
  follow_gain: 0.8
  turn_gain: 1.0
  waypoint_reached_m: 0.3
  laser_follow_m: 0.5            # steer by the laser's person ahead while this near the route,
  laser_follow_drift_rad: 0.3    # ... plus their range times tan(this)
  route_lookahead_m: 0.8
  counter_stop_distance_m: 0.55
  head_reached_m: 0.3
  still_time_s: 30              # ask "are you in line?" after this long without movement (§5)
  still_motion_m: 0.15
  off_axis_m: 0.35
  ask_text: "Excuse me, are you in line?"
  pan_limit_rad: 2.775
  front:                        # what is ahead: sonar + laser strip at leg height (§3.2, §4)
    cone_rad: 0.2617993877991494  # half the laser strip's 30 deg (§4)
    max_range_m: 2.5
    cluster_gap_m: 0.05
    counter_max_residual_m: 0.01
    counter_min_extent_m: 0.12
  timeouts:                     # [s] per state
    choose_line_s: 10
    approach_s: 120
    approach_s_per_m: 10        # [s/m] more per metre to the view pose (planned detours)
    look_s: 5
    move_s: 60
    enter_s: 60
    in_line_s: 1200
    ask_s: 15
    pass_s: 60
    wait_for_server_s: 600
    go_to_server_s: 60
coffee_task:
  order_text: "Hello. One cup of coffee, please."
  thank_text: "Thank you. Please put it on my tab."
  announce_text: "I am back with your coffee."
  cup_tilt_rad: -0.82           # the URDF's tilt limit (47 deg down): the holder is in the lower half
  tilt_settle_s: 1.5
  cup_detector:                 # image change of the cup holder (§4)
    blur_kernel_px: 5
    blur_sigma_px: 1.5
    pixel_threshold: 25
    changed_fraction: 0.05
    consecutive_frames: 3
  timeouts:                     # [s] per state
    navigate_to_counter_s: 600
    stand_in_line_s: 1800
    place_order_s: 30
    wait_for_cup_s: 240
    thank_s: 30
    navigate_back_s: 600
    announce_s: 30
line_model:                     # the line of people as a chain of personal spaces (§2, §3.2)
  head_tolerance_m: 1.5
  distance_tolerance_m: 0.15
  facing_tolerance_rad: 0.785398163397448
  max_bend_rad: 1.0471975511965976
  at_service_m: 0.3
  occupied_join_m: 0.4          # someone standing where the robot would join is in line too
