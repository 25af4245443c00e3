# swap_supervisor: the SWAP mission. Times in seconds of mission time unless marked wall.
exploration_time_s: 120          # T_e: exploration before the semantic behaviours
hole_coverage_time_s: 60         # T_hc: hole coverage allotted to each semantic
mission_time_budget_s: 1850      # paper: 1850 s runs (`--duration`)
return_home_reserve_s: 90        # margin on top of the time to fly home (see FAILSAFES.md)
homing_speed_mps: 1.0
hold_timeout_s: 10               # lost heartbeat longer than this: return home
planner_timeout_s: 15            # no plan result within this: a failure
planning_time_budget_s: 10
max_consecutive_failures: 3
map_not_ready_timeout_s: 30      # the planner's "map not ready" (expected right after start) becomes a failure after this long
min_semantic_faces: 20           # smaller meshes are not worth the semantic behaviours
inspected_share_complete: 0.98
max_inspection_passes: 3         # tours per semantic: later ones serve faces the first missed
min_inspection_pass_gain: 0.02   # a tour that raised the inspected share less ends the passes
max_residual_hole_passes: 1      # with time left and nothing else to do, first: hole coverage again (T_hc) for a semantic whose T_hc ran out with holes left
max_residual_sweeps: 2           # then: sweeps per semantic below target
min_sweep_time_s: 60             # a sweep starts only with this much time beyond the way home and its reserve
final_sweep: true                # then one more round for every semantic below 100 %, closest first, before home
sweep_on_while_budget_left: 0.333  # while more of the budget is left: further residual sweeps for a semantic below target whose last sweep raised its share and whose open faces are not all judged unreachable (1: never)
mesh_wait_s: 30                  # exploration done: hover this long for the meshes of semantics mapping has seen but meshing has not reported (0: never)
min_sighted_points: 100          # points of a semantic mapping must have forwarded for that wait
auto_start: false                # start without a ground command (`--auto-start`)
exit_when_done: false            # end the process at mission end (`--exit-when-done`)
exploration_only: false          # the baselines: explore for the whole mission, no semantic behaviours (`--exploration-only`)
heartbeat_timeout_s: 2.0         # [s wall] no heartbeat this long: service lost
services:                        # heartbeat names of the services the mission depends on
  planner: swap_planner
  mapping: swap_mapping
  vehicle: auto                  # auto: the service that publishes swap/vehicle/state (swap_sim, or swap_vehicle_px4 on a PX4 drone); or a name (`--vehicle-service`)
takeoff_altitude_m: 1.5          # a start with the vehicle on the ground takes off this high first (a PX4 drone)
takeoff_timeout_s: 30            # no hover at that height within this: the start fails
compute_charge: measured         # measured | fixed (reproducible runs)
fixed_charge_s:                  # charged per plan in the fixed model
  exploration: 0.1
  hole_coverage: 0.05
  inspection: 0.3
  return_home: 0.05
state_dir: ""                    # mission state saved here (`--state-dir`); "" = none. A restarted supervisor resumes from it
checkpoint_period_s: 1.0         # [s wall] state saved this often, and at every mode change
