# Navigation and base control options: localization, planning, path following, the
# base control guard, and the navigator's re-planning. These are the built-in defaults; unknown
# keys are errors. Reasons for each value are beside the fields in
# include/stand_in_line/navigation/*.h; values from the paper name it.
particle_filter:
  particles: 300
  alpha_rot_from_rot: 0.01
  alpha_rot_from_trans: 0.005
  alpha_trans_from_trans: 0.01
  alpha_trans_from_rot: 0.001
  trans_walk_per_sqrt_m: 0.03
  rot_walk_per_sqrt_rad: 0.045
  laser_beams: 15               # of the strip's 61 (paper §4: 30 deg field of view)
  laser_sigma_m: 0.08
  laser_z_hit: 1.0
  laser_z_rand: 0.1
  sonar_beams: 12               # of the ring's 24 (paper §4)
  sonar_max_range_m: 6.4
  sonar_cone_rad: 0.5235987755982988  # 30 deg: an echo is scored at its best point across the cone
  sonar_arc_points: 5
  sonar_mount_radius_m: 0.305
  sonar_sigma_m: 0.1
  sonar_sigma_per_m: 0.1
  sonar_z_hit: 1.0
  sonar_z_rand: 0.2
  max_field_distance_m: 2.0
  outside_free_likelihood: 1.0e-6
  beam_skip_distance_m: 0.25
  beam_skip_threshold: 0.3
  beam_skip_max_fraction: 0.9
  resample_threshold: 0.5
  recovery_alpha_slow: 0.0      # augmented MCL off
  recovery_alpha_fast: 0.0
  global_particles: 5000        # global localization (the global_localization service)
  global_converged_sigma_m: 0.5
  global_converged_resamples: 20
  global_min_effective_fraction: 0.1
  global_jitter_m: 0.05
  global_jitter_rad: 0.05
  update_min_distance_m: 0.05
  update_min_angle_rad: 0.05
  seed: 1
planner:
  robot_radius_m: 0.305         # paper §4: the 24-inch base
  inflation_margin_m: 0.10
  unknown_is_obstacle: true
  clearance_band_m: 0.3
  clearance_weight: 2.0
  endpoint_search_radius_m: 0.5
  simplify: true
  obstacle_mark_radius_m: 0.1
follower:
  max_v: 0.20                   # paper §5: 20 cm/s
  max_w: 0.8
  lookahead_m: 0.5
  turn_in_place_rad: 0.8
  turn_done_rad: 0.15
  turn_gain: 1.5
  min_w: 0.1
  goal_tolerance_m: 0.10
  goal_tolerance_rad: 0.1
  slow_down_m: 0.5
  min_v: 0.03
base_control:
  max_v: 0.20                   # paper §5: 20 cm/s for safety
  max_w: 0.8
  decel_v: 0.5
  reaction_time_s: 0.2
  robot_radius_m: 0.305         # paper §4
  clearance_m: 0.15             # the laser strip sees legs: torso and head overhang them by ~9 cm (measured: contacts at 0.05)
  map_clearance_m: 0.05         # returns within map_explained_m of the map's walls and furniture: a 0.9 m door passes
  map_explained_m: 0.1
  stop_margin_m: 0.05
  slow_distance_m: 0.4
  approach_v: 0.05
  min_v: 0.01
  sonar_half_cone_rad: 0.2617993877991494  # half the 30 deg cone
  sonar_max_range_m: 6.4
  readings_timeout_s: 0.5
  bump_hold_s: 1.0
navigator:
  blocked_wait_s: 2.0
  replan_interval_s: 2.0
  give_up_s: 60.0
  obstacle_range_m: 2.0
  obstacle_memory_s: 15.0
  blocked_lookahead_m: 0.8
  blocked_clearance_m: 0.05
  sonar_max_range_m: 6.4
  map_explained_m: 0.2          # returns this near the map's walls are the map's (door jambs)
  sonar_half_cone_rad: 0.2617993877991494  # half the 30 deg cone: an echo is explained anywhere on it
