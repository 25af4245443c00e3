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

lidar:
  horizontal_fov_deg: 360
  vertical_fov_deg: 90
  channels: 64
  points_per_revolution: 1024
  max_range_m: 50
  range_noise_sigma_m: 0.0
  rate_hz: 10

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
