# swap_mapping: the volumetric map. Units: metres, seconds.
resolution: 0.2               # [m] voxel edge lambda_V (paper, simulation)
bounds:                       # exploration volume, unless bounds_world names a world file
  min: [-22, -14, 0]
  max: [22, 14, 20]
sensor: ""                    # the range sensor whose range_m applies (shorter returns dropped, longer only clear free space): "" = sensor.yaml, a preset of sensors/ or a file (--sensor)
max_points: 262144            # clouds with more points are rejected whole
threads: 2                    # ray casting threads
block_pool: true              # the map's nodes (blocks <= 64 B) from swap's pool, without malloc's headers: half the memory (common/core/block_pool.hpp); false = malloc
heap_reserve_mb: -1           # [MiB] heap faulted in at start for the map to grow into (no page faults in the scans); -1 = 64 B per voxel of the bounds, at most 1024; 0 = none
discretize_endpoints: true    # one ray per end voxel (octomap discretize); bench_mapping compares it with exact
keep_occupied: true           # rays never clear an occupied voxel: thin plates survive grazing rays (static sites; false = stock OctoMap)
stamps:
  max_age_s: 5.0              # older clouds are dropped as stale
  reorder_tolerance_s: 0.0    # out-of-order clouds are dropped
  max_future_s: 1.0           # clouds stamped further in the future are dropped
snapshot_period_s: 5          # [s wall] full snapshot for late joiners
persist_period_s: 10          # [s wall] map file written this often (and on stop)
bounds_world: ""              # a simulated world file whose `bounds` are the exploration volume (`--world`)
state_dir: ""                 # where map.swapmap lives; "" = no persistence (`--state-dir`)
export_bt: ""                 # .bt file for octovis written on stop (`--export-bt`)
