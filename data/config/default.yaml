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
  # The table's N, the trajectory's point count, is perception.trajectory.points.

# Navigation choices the paper leaves open (docs/navigation.md).
navigation:
  stale_after_s: 0.5            # no scan frame for this long: no trajectory, waiting mode
  extrapolation_horizon_s: 0.15 # the scan frame moves on at constant velocity this long after an update
  frame_velocity_time_constant_s: 0.25  # memory of the scan frame's α-β tracker (pose and velocity)
  trajectory_source: per_frame  # per_frame: each update's path; prescan (the paper's): the patient's first,
                                #   carried with the scan frame (docs/conventions.md, "Trajectory source")
  path_smoothing_s: 0.6         # the path's poses (in the scan frame) smoothed across updates
  force_filter_s: 0.1           # ᴱf_z low-passed for a_f (a_f → stiffness → force is a loop; docs/navigation.md)
  blend:                        # x_d, ẋ_d, ẍ_d stay continuous: the old reference fades into the new one
    mode_switch_s: 0.5
    update_s: 0.3               # also averages perception's frame-to-frame jitter (docs/navigation.md)
    max_speed_mps: 0.05         # a large jump fades slower: fading never moves x_d faster than this
    max_turn_rate_rad_s: 0.3
  recovery_qdn_period_cycles: 100  # table_mode
  switch_debounce_s: 0.05       # scanning ↔ recovery once Algorithm 1's test has held this long (no chatter at ε)
  waiting_withdraw:             # beyond the paper (docs/navigation.md, "Waiting long"): waiting this long
    after_s: 3.0                #   with the probe pressing harder than min_force_N, it withdraws
    min_force_N: 1.0            #   distance_m along its beam over duration_s
    distance_m: 0.05
    duration_s: 2.0
  waiting_park:                 # waiting this long, the probe goes back to its start-up pose over duration_s
    after_s: 10.0               #   (the arm may be what hides the neck from the camera)
    duration_s: 8.0

# The arm and its tool (data/robots/README.md).
robot:
  urdf: robots/panda.urdf       # relative to the data directory
  base_link: panda_link0
  flange_link: panda_link8
  tool:                         # the probe and its holder, flange frame
    mass_kg: 0.30
    com_m: [0.0, 0.0, 0.075]
    inertia_kgm2: [5.925e-4, 5.925e-4, 6.0e-5]  # principal, about the CoM: a 0.15 m × 0.04 m cylinder
    tcp_m: [0.0, 0.0, 0.15]     # the probe tip: x of the controller

# The impedance controller (docs/control.md). Pairs are [translational, rotational].
control:
  desired_inertia: [3.0, 0.1]          # M_d: kg, kg·m²
  max_stiffness: [630.0, 30.0]         # K_g: N/m, N·m/rad (≈ 10 N at 1 N/mm tissue, docs/sources.md)
  max_nullspace_stiffness_per_s2: 25.0 # K_gn
  damping_floor: [20.0, 1.0]           # C_d never below this (N·s/m, N·m·s/rad): the released arm stops
  nullspace_damping_floor_per_s: 2.0   # K_vn never below this
  joint_limit_buffer_rad: 0.15         # beyond the paper: a joint this close to a limit is pushed back
  joint_limit_stiffness_per_s2: 100.0  #   through the null space, whatever the mode (docs/control.md)
  singular_value_threshold: 0.05       # σ_min(J) below this: damped J⁺
  max_pseudo_inverse_damping: 0.05     # λ at σ_min = 0
  safety:
    max_force_N: 30.0                  # emergency stop above (up to 34.5 N in any exam: docs/sources.md)
    max_torque_Nm: 4.0
    max_torque_rate_Nm_per_s: 1000.0   # Panda (docs/sources.md)
    joint_position_margin_rad: 0.02
    joint_velocity_fraction: 0.95
    stop_damping_Nms_per_rad: 5.0
    wrench_hold_cycles: 3              # a NaN F/T sample or an over-limit spike: the last good one for ≤ this
                                       #   many cycles (a dropped packet or a spike is not a collision; docs/control.md)
    wrench_spike_step_N: 5.0           # over the limit and this far from the last good sample in one cycle: a
    wrench_spike_step_Nm: 0.5          #   spike; nearer, a force climbing through the limit: stop at once
  energy_tank:                         # passivity for K_d(t), K_dn(t) and the moving reference (docs/control.md)
    enabled: true                      # false: the ledger is kept and its deficit reported, nothing limited
    initial_J: 1.0
    max_J: 2.0                         # refills stop here
    min_J: 0.05                        # never spent below this

perception:
  method: ~             # reference (PCL MLS + CGAL slice, the paper's) or fast (scan_line_fit.hpp);
                        #   unset (~): `process` runs reference, `simulate` runs fast
  scan_region_m: ~      # [x, y, z], camera frame: without recording.yaml's patient_body_id, the patient is
                        #   the body whose NECK is nearest it; unset (~): nearest the optical axis
  artery_angle_rad: 1.0471975511965976   # α_artery = π/3
  scan_frame:           # the frame's estimate from skeleton and neck cylinder, with its uncertainty
    joint_noise_m: 0.010          # skeleton joint noise per axis (1σ): the skeleton measurements' weight
    origin_accel_mps2: 0.03       # RMS accelerations the filters allow: the origin across the neck's axis,
    origin_axial_accel_mps2: 0.02 #   along it,
    axis_accel_radps2: 1.0        #   the axis's (and the torso's) turn,
    face_accel_radps2: 1.5        #   the face's turn (a head turns fast)
    reset_s: 0.5                  # a gap this long restarts the estimate
    max_origin_sigma_m: 0.005     # a frame is trusted once its origin's σ (√trace) is within this
    max_azimuth_sigma_rad: 0.05235987755982988  # and the trajectory's azimuth σ within this (3°)
  cylinder:             # the neck segmented as a cylinder (docs/conventions.md, "Neck cylinder")
    x_min_m: 0.0        # fitted to the crop's points between these scan-frame x
    x_max_m: 0.08
    min_points: 300
    radius_min_m: 0.03
    radius_max_m: 0.10
    max_tilt_rad: 0.35  # from the skeleton's axis
    max_rms_m: 0.004
    ellipticity_sigma: 0.08
    point_floor_m: 0.001    # added to the fit's own σ: a neck is not exactly a cylinder
    axis_floor_rad: 0.01
    depth_offset_sigma_m: 0.02            # the axis's depth is offset by the short-arc bias, learned
    depth_offset_walk_m_per_sqrt_s: 0.005 #   against the skeleton as a random walk: its prior σ, its walk,
    depth_floor_m: 0.002                  #   and a frame's scatter about it beyond the fit's covariance
  rigid_segments:       # upper torso (NECK, SPINE_CHEST, CLAVICLEs, SHOULDERs) and head (HEAD, face) fitted
                        # as rigid bodies before the joint filter (docs/conventions.md)
    shape_time_constant_s: 5.0          # their shapes are learned over this time; 0: no fit
    torso_rotation_time_constant_s: 0.5 # the torso's fitted rotation is smoothed over this time
  frame_anchor:         # the skin on the scan line holds the frame's origin along y (docs/conventions.md)
    time_constant_s: 2.0  # the skeleton places the origin over this time, the skin faster; 0: skeleton only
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
    points: 100         # the paper's table task2_params, N
    depth_under_skin_m: 0.03
    normal_neighbours: 30
  fast:                 # the fast path's fit window (half-sizes) and limits
    window_x_m: 0.02    # along the neck
    window_s_m: 0.06    # around it (arc length): wide enough to bridge the strip the probe hides
    max_gap_m: 0.025    # nearest measured point to a trajectory point
    min_points: 30
  validity:
    min_neck_points: 400
    max_surface_gap_m: 0.006
    max_fit_rms_m: 0.004

# The closed loop in MuJoCo (`sonopath simulate`, docs/simulation.md).
simulation:
  sensor:                       # the wrist F/T sensor between flange and probe, probe frame
    force_noise_N: 0.15         # 1σ per axis, per control cycle
    torque_noise_Nm: 0.01
    force_bias_N: [0.0, 0.0, 0.0]
    torque_bias_Nm: [0.0, 0.0, 0.0]
  tissue:                       # f_n = k0 δ + ½ k1 δ² + c δ̇ (sim/tissue_model.hpp)
    k0_N_per_m: 300.0           # 0.3 N/mm at first touch (docs/sources.md)
    k1_N_per_m2: 1.4e5          # 10 N at 10 mm
    damping_Ns_per_m: 20.0
    friction_coefficient: 0.2   # with coupling gel
    tangential_damping_Ns_per_m: 200.0
  grip:                         # the doctor's hand on the probe housing
    stiffness_N_per_m: 400.0
    damping_Ns_per_m: 25.0
    offset_m: 0.08              # from the flange along the probe
    rot_stiffness_Nm_per_rad: 5.0 # the hand holds the probe's attitude too
    rot_damping_Nms_per_rad: 0.3
