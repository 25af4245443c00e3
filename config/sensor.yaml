# The robot's range sensor, read by swap_sim (its rays), swap_mapping (min and max range) and
# swap_planner (the volumetric gain's and the hole viewpoints' field of view). Shipped: the
# paper's simulation sensor (Table II), an idealised 64 x 1024 lidar, 360 x 90 deg, without noise.
# Presets of real sensors are in sensors/ (`--sensor NAME` on each service, or copy one here).
name: paper
pattern: spinning            # spinning (lidar) | rosette (Livox, non-repetitive) | pinhole (depth camera)
horizontal_fov_deg: 360      # azimuth span (pinhole: the image's horizontal FOV)
elevation_deg: [-45, 45]     # lowest and highest ray above the sensor's horizontal plane
channels: 64                 # spinning: beams, evenly spread over elevation_deg; pinhole: image rows
columns: 1024                # spinning: points per revolution; pinhole: image columns; rosette: points per frame
range_m: [0.3, 50]           # shorter returns dropped (blind zone, the robot itself); longer only clear free space
rate_hz: 10                  # frames per second
# Imperfections the simulator gives the returns (the mapping and planner never read them), all 0 here:
noise:
  sigma_m: 0                 # [m] range noise, 1 sigma: sigma_m + sigma_per_m * r + sigma_per_m2 * r^2
  sigma_per_m: 0
  sigma_per_m2: 0
  dropout: 0                 # share of returns missing at random
  grazing_limit_deg: 90      # no return beyond this incidence angle (90 = always a return)
  mixed_pixels: 0            # share of returns at a depth edge (a step of edge_jump_m to the next ray) placed between the surfaces
  edge_jump_m: 0.5
  unlabelled: 0              # share of semantic points the segmentation leaves unlabelled
  mislabelled: 0             # share given another semantic's label
