# sonopath: one configuration for the whole system. Units SI. Override any key from the CLI:
#   sonopath process REC --out DIR --set perception.mls.search_radius_m=0.015
#
# Paper table task2_params (navigation/control consume these in later modules).
task:
  r_h_m: 0.2            # a_h radius
  r_p_m: 0.15           # a_p radius
  x_top_m: 0.10         # a_p region, along the scan frame's x
  x_bottom_m: -0.02
  epsilon_m: 0.05
  f0_N: 12.5            # the table's "f_z"
  T_s: 30.0
  T_rec_s: 8.0
  a_ht: 0.8
  a_ft: 0.5
  a_pt: 0.9
  N: 100

# Navigation choices the paper leaves open (docs/navigation.md).
navigation:
  stale_after_s: 0.5            # no scan frame for this long: no trajectory, waiting mode
  extrapolation_horizon_s: 0.15 # the scan frame moves on at constant velocity this long after an update
  frame_velocity_time_constant_s: 0.1
  blend:                        # x_d, ẋ_d, ẍ_d stay continuous: the old reference fades into the new one
    mode_switch_s: 0.5
    update_s: 0.1
  recovery_qdn_period_cycles: 100  # table_mode
  switch_debounce_s: 0.05       # scanning ↔ recovery once Algorithm 1's test has held this long (no chatter at ε)

perception:
  artery_angle_rad: 1.0471975511965976   # α_artery = π/3
  joint_filter:
    noise_m: 0.008      # skeleton jitter per axis (1σ)
    axis_accel_mps2: 0.1  # NECK, HEAD, CLAVICLEs: lower smooths more and lags more
    face_accel_mps2: 0.5  # NOSE, EYEs, EARs: follow a head turn (≈ 30 ms behind a 63°/s turn)
    reset_s: 0.5        # a gap this long restarts the filter
    settle_frames: 5    # a frame is valid once this many have been filtered since a (re)start
  crop:                 # cylinder about NECK→HEAD, scan-frame coordinates
    radius_m: 0.10
    x_min_m: -0.03
    x_max_m: 0.12
    hand_exclusion_m: 0.07
  mls:
    search_radius_m: 0.02
    polynomial_order: 2
  trajectory:           # extent well inside the a_p > a_pt band (docs/conventions.md), not x_bottom..x_top
    x_start_m: 0.01
    x_end_m: 0.07
    points: 100         # = task.N
    depth_under_skin_m: 0.03
    normal_neighbours: 30
  validity:
    min_neck_points: 400
    max_surface_gap_m: 0.006
    max_fit_rms_m: 0.004
