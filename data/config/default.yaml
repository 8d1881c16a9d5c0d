# sonopath: one configuration for the whole system, SI units. Written from the config schema: each
# key at its default, its description and (range) beside it; `sonopath config --schema` lists them.
# A --config file needs only the keys it changes; override one from the command line with
#   sonopath process REC --out DIR --set perception.mls.search_radius_m=0.015

# The paper's table task2_params.
task:
  r_h_m: 0.2                            # a_h radius (> 0)
  r_p_m: 0.15                           # a_p radius (> 0)
  x_top_m: 0.1                          # a_p region along the scan frame's x
  x_bottom_m: -0.02
  epsilon_m: 0.05                       # ε: scanning needs ‖x̃‖ below it (> 0)
  f0_N: 12.5                            # the table's f_z (> 0)
  T_s: 30.0                             # T: the scan's duration (> 0)
  T_rec_s: 8.0                          # T_rec: a recovery's duration (> 0)
  a_ht: 0.8                             # human-guided when a_h ≥ a_ht (in (0, 1))
  a_ft: 0.5                             # (in (0, 1))
  a_pt: 0.9                             # (in (0, 1))

# Navigation choices the paper leaves open (docs/navigation.md).
navigation:
  stale_after_s: 0.5                    # no scan frame this long: waiting mode (> 0)
  extrapolation_horizon_s: 0.15         # the frame moves on at constant velocity this long (> 0)
  frame_velocity_time_constant_s: 0.25  # memory of the frame's α-β tracker (> 0)
  trajectory_source: per_frame          # prescan (the paper's): the first path, carried with the frame
  path_smoothing_s: 0.6                 # the path smoothed across updates; 0: none (≥ 0)
  force_filter_s: 0.1                   # ᴱf_z low-passed for a_f (≥ 0)
  blend:                                # x_d, ẋ_d, ẍ_d stay continuous: the old reference fades into the new
    mode_switch_s: 0.5                  # (> 0)
    mode_switch_max_speed_m_per_s: 0.25 # … longer for a longer jump (at most T_rec) (> 0)
    mode_switch_max_turn_rate_rad_per_s: 0.75 # (> 0)
    update_s: 0.3                       # also averages perception's jitter (> 0)
    max_speed_m_per_s: 0.05             # an update's fade never moves x_d faster (> 0)
    max_turn_rate_rad_per_s: 0.3        # (> 0)
  recovery_qdn_period_cycles: 100       # table_mode (≥ 1)
  switch_debounce_s: 0.05               # scanning ↔ recovery once Algorithm 1's test held this long (≥ 0)
  waiting_withdraw:                     # waiting, pressing: the probe withdraws along its beam
    after_s: 3.0                        # (> 0)
    min_force_N: 1.0                    # (≥ 0)
    distance_m: 0.05                    # (≥ 0)
    duration_s: 2.0                     # (> 0)
  waiting_park:                         # waiting long: the probe goes back to its start-up pose
    after_s: 10.0                       # (> 0)
    duration_s: 8.0                     # (> 0)

# The arm and its tool (data/robots/README.md).
robot:
  urdf: robots/panda.urdf               # relative to the data directory unless absolute
  base_link: panda_link0
  flange_link: panda_link8
  tool:                                 # the probe and its holder, flange frame
    mass_kg: 0.3                        # (≥ 0)
    com_m: [0.0, 0.0, 0.075]
    inertia_kgm2: [0.0005925, 0.0005925, 6e-05] # principal, about the CoM: a 0.15 m × 0.04 m cylinder (≥ 0)
    tcp_m: [0.0, 0.0, 0.15]             # the probe tip: x of the controller

# The impedance controller (docs/control.md). Pairs: [translational, rotational].
control:
  desired_inertia: [3.0, 0.1]           # M_d: kg, kg·m² (> 0)
  max_stiffness: [630.0, 30.0]          # K_g: N/m, N·m/rad (> 0)
  max_nullspace_stiffness_per_s2: 25.0  # K_gn (> 0)
  damping_floor: [20.0, 1.0]            # C_d never below this: the released arm stops (> 0)
  nullspace_damping_floor_per_s: 2.0    # K_vn never below this (> 0)
  joint_limit_buffer_rad: 0.15          # a joint this close to a limit is pushed back (≥ 0)
  joint_limit_stiffness_per_s2: 100.0   # … through the null space, in every mode (≥ 0)
  hard_joint_limits: true               # bound each joint's acceleration, redo the task with the others
  joint_limit_guard_rad: 0.05           # a joint comes to rest this far before its limit (> 0)
  joint_limit_braking_rad_per_s2: 5.0   # braked at no more than this (> 0)
  joint_speed_fraction: 0.8             # the bounds also hold |dq| under this fraction of dq_max (in (0, 1])
  singular_value_threshold: 0.05        # σ_min(J) below this: damped J⁺ (> 0)
  max_pseudo_inverse_damping: 0.05      # λ at σ_min = 0 (> 0)
  safety:                               # emergency stop (docs/control.md)
    max_force_N: 30.0                   # contact force above: stop (docs/sources.md) (> 0)
    max_torque_Nm: 4.0                  # (> 0)
    max_torque_rate_Nm_per_s: 1000.0    # Panda (docs/sources.md) (> 0)
    joint_position_margin_rad: 0.02     # (> 0)
    joint_velocity_fraction: 0.95       # of dq_max (in (0, 1])
    stop_damping_Nms_per_rad: 5.0       # (> 0)
    wrench_hold_cycles: 3               # a NaN F/T sample or a spike: the last good one this long (in [0, 50])
    wrench_spike_step_N: 5.0            # over the limit and this far from the last confirmed sample: a spike (> 0)
    wrench_spike_step_Nm: 0.5           # (> 0)
  energy_tank:                          # passivity at the port (f_e, x_dot) for K_d(t) and all else the loop does
    enabled: true                       # false: the ledger is kept and its deficit reported, nothing limited
    initial_J: 1.0                      # (> 0)
    max_J: 2.0                          # refills stop here (> 0)
    min_J: 0.05                         # never spent below this (> 0)
    force_uncertainty_N: 0.15           # f_e's error (1 sigma per sample): the port's work is booked this much lower per metre (≥ 0)
    torque_uncertainty_Nm: 0.01         # per radian (≥ 0)
  wrench_bias:                          # the F/T sensor's drift, estimated against the arm's model
    estimate: true                      # false: the sensor's wrench as it is
    time_constant_s: 1.0                # of the bias loop (a ramp followed without lag) (> 0)
    max_force_N: 8.0                    # a larger bias is a broken sensor: held here and flagged (> 0)
    max_torque_Nm: 0.8                  # (> 0)

# Neck, scan frame and trajectory from skeleton and depth (docs/conventions.md).
perception:
  method: ~                             # reference: PCL MLS + CGAL slice; fast: scan_line_fit; ~: process reference, simulate fast
  scan_region_m: ~                      # camera frame: the patient is the body whose NECK is nearest; ~: the optical axis
  artery_angle_rad: 1.0471975511965976  # α_artery = π/3 (in (-3.141592653589793, 3.141592653589793))
  scan_frame:                           # the frame from skeleton and neck cylinder, with its uncertainty
    joint_noise_m: 0.01                 # skeleton joint noise per axis (1σ) (> 0)
    origin_accel_m_per_s2: 0.03         # RMS acceleration of the origin across the neck's axis (> 0)
    origin_axial_accel_m_per_s2: 0.02   # … along it (> 0)
    axis_accel_rad_per_s2: 1.0          # … of the axis's (and the torso's) turn (> 0)
    face_accel_rad_per_s2: 1.5          # … of the face's turn (a head turns fast) (> 0)
    reset_s: 0.5                        # a gap this long restarts the estimate (> 0)
    max_origin_sigma_m: 0.005           # a frame is valid once its origin's σ (√trace) is within this (> 0)
    max_azimuth_sigma_rad: 0.05235987755982988 # … and the trajectory's azimuth σ within this (3°) (> 0)
  cylinder:                             # the neck segmented as a cylinder (docs/conventions.md)
    x_min_m: 0.0                        # fitted to the crop's points from this scan-frame x
    x_max_m: 0.08                       # … to this one
    min_points: 300                     # fewer: no cylinder this frame (≥ 10)
    radius_min_m: 0.03                  # a neck's plausible radii (> 0)
    radius_max_m: 0.1                   # (> 0)
    max_tilt_rad: 0.35                  # from the skeleton's axis (> 0)
    max_rms_m: 0.004                    # a worse fit is not a neck (> 0)
    ellipticity_sigma: 0.08             # prior σ of the cross-section's ellipticity (> 0)
    point_floor_m: 0.001                # added to the fit's σ: a neck is not exactly a cylinder (> 0)
    axis_floor_rad: 0.01                # (> 0)
    depth_offset_sigma_m: 0.02          # the axis's short-arc depth bias: its prior σ, (> 0)
    depth_offset_walk_m_per_sqrt_s: 0.005 # its random walk, (> 0)
    depth_floor_m: 0.002                # a frame's scatter about it beyond the fit's covariance (> 0)
  head:                                 # the head's rotation registered from its surface (docs/conventions.md)
    tracking: true                      # off: the face from the skeleton alone
    radius_m: 0.12                      # the head's points: this far from NECK→HEAD, (> 0)
    below_m: 0.05                       # from this far under HEAD (≥ 0)
    above_m: 0.15                       # to this far over it (> 0)
    moving_points: 800                  # a frame's points thinned to this many (≥ 10)
    reference_points: 2000              # the reference's (≥ 10)
    min_points: 300                     # fewer matched: no measurement (≥ 10)
    min_matched_fraction: 0.6           # … nor with fewer of a frame's points matched (in [0, 1])
    correspondence_m: 0.01              # a match is a reference point this close (> 0)
    residual_scale_m: 0.002             # width of the Cauchy weights (> 0)
    iterations: 10                      # Gauss–Newton steps (in [1, 100])
    max_rms_m: 0.004                    # a worse fit: no measurement (> 0)
    max_misses: 5                       # more in a row: the head is lost, the next seen a new reference (≥ 0)
    renew_rad: 0.26                     # turned this far from its reference, the head becomes the next (> 0)
    rotation_floor_rad: 0.01            # added to the rotation's σ for what the fit's statistics leave out (> 0)
    bias_walk_rad_per_sqrt_s: 0.005     # random walk of the reference's facing (≥ 0)
  rigid_segments:                       # upper torso and head fitted as rigid bodies (docs/conventions.md)
    shape_time_constant_s: 5.0          # their shapes are learned over this time; 0: no fit (≥ 0)
    torso_rotation_time_constant_s: 0.5 # the torso's fitted rotation smoothed (≥ 0)
  frame_anchor:                         # the skin on the scan line holds the origin along y
    time_constant_s: 2.0                # the skeleton places the origin over this time; 0: skeleton only (≥ 0)
  crop:                                 # cylinder about NECK→HEAD, scan-frame coordinates
    radius_m: 0.1                       # (> 0)
    x_min_m: -0.03
    x_max_m: 0.12
    hand_exclusion_m: 0.07              # points this close to a hand joint are not neck (≥ 0)
  mls:                                  # moving least squares (the reference path)
    search_radius_m: 0.02               # (> 0)
    polynomial_order: 2                 # (in [0, 4])
  trajectory:                           # extent inside the a_p > a_pt band (docs/conventions.md)
    x_start_m: 0.01
    x_end_m: 0.07
    points: 100                         # the paper's table task2_params, N (in [2, 10000])
    depth_under_skin_m: 0.03
    normal_neighbours: 30               # (≥ 3)
  fast:                                 # the fast path's fit window (half-sizes) and limits
    window_x_m: 0.02                    # along the neck (> 0)
    window_s_m: 0.06                    # around it (arc length): bridges the strip the probe hides (> 0)
    max_gap_m: 0.025                    # nearest measured point to a trajectory point (> 0)
    min_points: 30                      # a quadratic has six terms (≥ 6)
  validity:
    min_neck_points: 400                # (≥ 10)
    max_surface_gap_m: 0.006            # a skin point farther from any measured point is occluded (> 0)
    max_fit_rms_m: 0.004                # MLS residual (fast path: the fit's weighted RMS) (> 0)

# The closed loop in MuJoCo (sonopath simulate, docs/simulation.md).
simulation:
  sensor:                               # the wrist F/T sensor between flange and probe, probe frame
    force_noise_N: 0.15                 # 1σ per axis, per control cycle (≥ 0)
    torque_noise_Nm: 0.01               # (≥ 0)
    force_bias_N: [0.0, 0.0, 0.0]
    torque_bias_Nm: [0.0, 0.0, 0.0]
  tissue:                               # f_n = k0 δ + ½ k1 δ² + c δ̇ (sim/tissue_model.hpp)
    k0_N_per_m: 300.0                   # 0.3 N/mm at first touch (docs/sources.md) (> 0)
    k1_N_per_m2: 140000.0               # 10 N at 10 mm (≥ 0)
    damping_Ns_per_m: 20.0              # (≥ 0)
    friction_coefficient: 0.2           # with coupling gel (≥ 0)
    tangential_damping_Ns_per_m: 200.0  # (≥ 0)
  grip:                                 # the doctor's hand on the probe housing
    stiffness_N_per_m: 400.0            # (> 0)
    damping_Ns_per_m: 25.0              # (≥ 0)
    offset_m: 0.08                      # from the flange along the probe (≥ 0)
    rot_stiffness_Nm_per_rad: 5.0       # the hand holds the probe's attitude too (≥ 0)
    rot_damping_Nms_per_rad: 0.3        # (≥ 0)

# The two-machine link over DDS (sonopath perceive / control, docs/deployment.md).
link:
  security_keystore:                    # DDS Security: an SROS2-layout keystore (scripts/make-keystore.sh); empty: an open link
  camera_enclave: /sonopath/camera      # perceive's enclave in the keystore
  control_enclave: /sonopath/control    # control's enclave in the keystore
