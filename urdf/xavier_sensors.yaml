# Sensor-model parameters of Xavier's range sensors (urdf/xavier.urdf holds the poses).
# Loaded by stand_in_line::sim::LoadRangeSensorOptions; unknown keys are errors.
sonar:
  cone_deg: 30.0        # [deg] full beam cone (chosen: Polaroid-class transducer, not in the paper)
  rays_per_beam: 5      # rays cast across the cone in the horizontal plane; the reading is the nearest
  max_range_m: 6.5      # [m] chosen
  noise_sigma_m: 0.02   # [m] Gaussian range noise, 0 = off (chosen)
laser:
  fov_deg: 30.0         # [deg] the light strip's field of view (paper, Sec. 4)
  beams: 61             # chosen: 0.5 deg spacing
  max_range_m: 4.0      # [m] chosen
  noise_sigma_m: 0.005  # [m] Gaussian range noise, 0 = off (chosen)
