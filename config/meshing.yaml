# swap_meshing: per-semantic clouds, Advancing Front meshes, holes, camera coverage.
leaf: 0.2                     # [m] subsampling voxel before AFSR (sets the mesh resolution)
max_edge_length_factor: 4.0   # AFSR never makes an edge longer than factor * max(leaf, point spacing): gaps stay holes
min_points: 10                # fewer subsampled points: no mesh (a diagnostic instead)
smoothing_neighbours: 24      # each subsampled point moved onto a jet fitted to this many nearest (a noisy sensor's thick shell thins to its surface); 0 = none
holes:
  min_perimeter: 1.0          # [m] smaller gaps are ignored
  min_edges: 4
coverage:
  r_min_px_per_cm2: 20.67     # minimum resolution; l_max follows per view from its image size and FOV
  theta_i_max_deg: 45
sensor: ""                    # the range sensor, as the robot's services read it: semantic points farther from their sensor than its range are dropped. "" = sensor.yaml, a preset of sensors/ or a file (--sensor)
max_semantic_extent: 60       # [m] a point stretching a semantic's box beyond this is dropped
max_points_per_semantic: 300000
remesh_period_s: 1.0          # [s wall]
checkpoint_period_s: 30       # [s wall]
marks_period_s: 5             # [s wall] camera marks (each mesh with its coverage) saved this often
state_dir: ""                 # journal + checkpoint of the clouds, camera marks; "" = none (`--state-dir`)
occlusion_by_map: true        # occupied map voxels block camera views
