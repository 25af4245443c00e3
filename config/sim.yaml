# swap_sim: the simulated robot. Defaults: the paper's simulation column (Table II).
world: worlds/chemical_plant.yaml   # relative: to the working directory, else /etc/swap/, else the data dir (share/swap)
seed: 1
real_time_factor: 4.0        # simulated seconds per wall second; 0 = as fast as possible
step_s: 0.02                 # [s] simulation step
state_rate_hz: 20            # vehicle state publication rate
duration_s: 0                # [s] stop after this simulated time; 0 = run until stopped
threads: 0                   # ray casting threads, 0 = all cores
state_dir: ""                # checkpoint kept here, resumed after a crash (--state-dir); a requested stop removes it; "" = none
checkpoint_period_s: 0.5     # [s sim] between checkpoints: a restart rolls the vehicle back at most this
vehicle_interface: direct     # direct: fly swap/vehicle/command; px4: an emulated PX4 on PX4's DDS topics, for swap_vehicle_px4 (--vehicle)
geofence_margin_m: 1.0       # [m] the vehicle beyond the world's bounds by more than this counts as a geofence violation

sensor: ""                   # the range sensor: "" = sensor.yaml (as swap_mapping and swap_planner read it), a preset of sensors/ (os0-128, vlp-16, d455, ...) or a file (--sensor)
lidar_rate_hz: 0             # [Hz] frames per second; 0 = the sensor's rate_hz (--lidar-rate)
label_noise: -1              # share of semantic points the simulated segmentation gets wrong, half unlabelled, half another semantic's (--label-noise); -1 = the sensor file's

odometry:                    # the pose estimate's error, as a SLAM front end's (vehicle direct); 0 = the truth
  drift_percent: 0           # [% of distance flown] position drift, its direction turning every wander_m
  yaw_drift_deg_per_100m: 0  # yaw drift (it also bends the position as the robot flies on)
  position_noise_m: 0        # white noise on every estimate (1 sigma)
  yaw_noise_deg: 0
  wander_m: 50

camera:
  horizontal_fov_deg: 120
  vertical_fov_deg: 90
  image_width_px: 2592       # 3.9 MP with square pixels over 120 x 90 deg
  image_height_px: 1496
  max_range_m: 7
  r_min_px_per_cm2: 20.67    # minimum resolution; with the image size and FOV: l_max = 1.65 m
  rate_hz: 5

vehicle:
  max_speed_mps: 1.5
  max_acceleration_mps2: 1.0
  max_yaw_rate_dps: 60
  gimbal_pitch_range_deg: [-90, 30]  # camera elevation range (> 0 up), a typical inspection gimbal; [0, 0] = fixed level camera
  gimbal_rate_dps: 120

coverage:
  theta_i_max_deg: 45
  max_element_area_m2: 0.05

sync:                        # never outrun the services
  map_updates: true          # wait until swap_mapping integrated the previous scan
  pause_while_planning: true # simulated time stands still while a plan request is open
  timeout_s: 2.0             # [s wall] stop waiting for a consumer after this long
  planning_timeout_s: 30     # [s wall] an open plan request stops pausing after this long
  planner_lost_s: 2.0        # [s wall] no swap_planner heartbeat this long: its open requests are not waited for

px4:                         # the emulated PX4 of `vehicle: px4` (services/sim/px4_autopilot.hpp says what is emulated)
  release: v1.16             # message layouts and topic names: v1.15 | v1.16 (--px4-release)
  domain_id: -1              # UXRCE_DDS_DOM_ID: PX4's DDS domain; -1 = swap's
  namespace: ""              # the Agent's topic namespace (uxrce_dds_client -n), "" = none
  system_id: 1               # MAV_SYS_ID: commands for another system are dropped, unanswered
  component_id: 1            # MAV_COMP_ID
  status_rate_hz: 5          # vehicle_status, and on every change
  COM_OF_LOSS_T: 1.0         # [s] offboard stream silent this long: the failsafe below
  COM_OBL_RC_ACT: position   # position | altitude | return | land | hold
  COM_DISARM_LAND: 2.0       # [s] disarm this long after landing
  COM_DISARM_PRFLT: 10.0     # [s] disarm when armed on the ground this long without taking off
  lockstep_lead_s: 0.1       # [s sim] time never runs further past the companion's last OffboardControlMode
  lockstep_wall_s: 2.0       # [s wall] a stream silent this long has stopped: time runs on
  faults:                    # injected by tests; times in simulated seconds after the first takeoff, -1 = never
    deny_arming: false       # preflight checks fail: ARM is DENIED
    takeover_at_s: -1        # the pilot switches to position mode
    odometry_nan_at_s: -1    # odometry turns NaN for odometry_fault_s
    odometry_stop_at_s: -1   # odometry stops for odometry_fault_s
    odometry_fault_s: 2.0
    ekf_reset_at_s: -1       # the EKF's local frame jumps by ekf_reset_shift_m and ekf_reset_yaw_deg
    ekf_reset_shift_m: [3.0, -2.0, 0.5]
    ekf_reset_yaw_deg: 20
