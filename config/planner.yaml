# swap_planner. Units: metres, seconds, degrees where the key says so. Defaults follow the paper's
# simulation column (Table II) where it gives a value.
mode: swap                      # swap | gbplanner | gbplanner_mod (the paper's baselines) (`--mode`)
seed: 1                         # random graph sampling
max_time_budget_s: 60           # [s] a plan request's time budget is capped at this (the supervisor asks planning_time_budget_s)

robot:
  size: [0.38, 0.38, 0.24]      # [m] robot box x, y, z
  margin: 0.15                  # [m] safety margin on every side

collision:
  step: 0.1                     # [m] sampling step along edges
  clear_radius: 0.8             # [m] unknown space this close to the robot counts as free
  validate_with_fcl: true       # exact box-vs-octree check (FCL) of every chosen path

exploration:
  local_half_extent: [8, 8, 3]  # [m] local graph box around the robot
  max_vertices: 180
  max_samples: 3000
  edge_min: 0.6                 # [m]
  edge_max: 2.5                 # [m]
  max_neighbours: 8
  lambda_length: 0.15           # [1/m] gain discount along the path
  lambda_direction: 0.4         # [1/rad] penalty on turning away from the heading
  min_local_gain_m3: 1.0        # [m^3] below: global repositioning
  frontier_gain_m3: 2.0         # [m^3] a vertex with this gain is kept as a frontier
  min_local_gain_m2: 1.0        # [m^2] the same two for surface gain (gbplanner_mod): unseen surface
  frontier_gain_m2: 2.0
  frontier_spacing: 2.0         # [m]
  lambda_global: 0.05           # [1/m]
  max_local_path: 6.0           # [m]
  speed: 1.5                    # [m/s] for path costs
  homing_speed: 1.5             # [m/s]
  home_reserve_s: 30            # [s]

sensor: ""                      # the range sensor whose field of view the volumetric gain and the hole viewpoints use: "" = sensor.yaml, a preset of sensors/ or a file (--sensor)

gain:
  depth_range: 8                # [m] volumetric gain counted up to here, or the sensor's range if shorter (the lidar's 50 m would be all-seeing)
  camera_hfov_deg: 120          # camera, paper: 120 x 90 deg, 7 m
  camera_vfov_deg: 90
  camera_range: 7
  ray_step_deg: 4

inspection:                     # semantics inspection (paper III-D)
  candidate_tours: 10           # k (paper: 10)
  top_share: 0.1                # eta: random pick among the top 10 % of viewpoints by new faces
  graph_vertices: 250           # G_I uniform vertices also evaluated as viewpoints
  roadmap_density: 0.25         # [1/m^3] G_I uniform vertices per m^3 of the region (connectivity)
  max_roadmap_vertices: 2000
  viewpoint_samples: 8000       # face-directed viewpoint samples at most
  tries_per_face: 3             # samples aimed at one not yet covered face
  candidate_rounds: 2           # sampling rounds: round r aims at faces fewer than r viewpoints see
  yaw_samples: 8
  edge_max: 2.0                 # [m]
  box_margin: 1.5               # [m] beyond l_max around the oriented box
  min_view_distance: 0.7        # [m] closer views put the inflated robot box into the surface voxels
  yaw_rate_dps: 60              # for execution time
  tsp_time_ms: 30               # per candidate tour
  min_tour_share: 0.03          # a tour must inspect at least this share of the mesh area (residual sweeps: any)
  cover_share: 0.97             # a tour stops at this share of the inspectable area (the rest: a later pass)
  acceleration_mps2: 1.0        # [m/s^2] vehicle acceleration, for execution time
  theta_i_max_deg: 45           # paper: 45
  r_min_px_per_cm2: 20.67       # paper: 20.67; l_max follows from the camera views' image size
  l_max: 1.65                   # [m] used until the first camera view arrives

hole_coverage:                  # semantics hole coverage (paper III-C)
  d_v_max: 4.0                  # [m]
  d_v_min: 0.8                  # [m]
  theta_h_max_deg: 75           # paper: 75
  samples_per_edge: 30
  max_edges: 150
  graph_vertices: 150
