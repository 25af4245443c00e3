# A large process site, 100 x 100 x 25 m (250 000 m^3, ten times the default world), sixteen
# semantics of mixed kinds in four process units joined by two pipe racks, for the scaling study
# (budget 3600 s). Format: services/sim/WORLD_FORMAT.md. Units: metres, degrees in *_deg keys.
#
# Layout (top view, x east, y north), racks along y = 0 and x = 0 at 7 m:
#   SW  tank farm: three storage tanks (r 2.6 m) in a bund, a spherical tank on legs
#   SE  process unit: two columns with platforms, a horizontal vessel, a heat exchanger
#   NW  utilities: two pump skids behind a fence, a transformer, a vertical vessel on a stand
#   NE  loading: a horizontal tank on saddles, a flare stack, a pipe run, a bent pipe spool
name: large_site
bounds: {min: [-50, -50, 0], max: [50, 50, 25]}
start: {x: -46.0, y: -46.0, z: 1.5, yaw_deg: 45}

objects:
  - name: ground
    class: ground
    transform: {translation: [0, 0, -0.1]}
    box: {size: [100, 100, 0.2]}

  # ---------------------------------------------------------------- SW tank farm
  - {name: storage_tank_1, semantic: 1, class: storage_tank, transform: {translation: [-38, -30, 0]},
     mesh: {file: meshes/storage_tank.obj, scale: 0.75}}
  - {name: storage_tank_2, semantic: 2, class: storage_tank, transform: {translation: [-24, -30, 0]},
     mesh: {file: meshes/storage_tank.obj, scale: 0.75}}
  - {name: storage_tank_3, semantic: 3, class: storage_tank, transform: {translation: [-38, -16, 0]},
     mesh: {file: meshes/storage_tank.obj, scale: 0.75}}
  - {name: spherical_tank_1, semantic: 4, class: spherical_tank, transform: {translation: [-22, -14, 6.5]},
     sphere: {radius: 2.8}}
  - {name: sphere_leg_1, class: support, transform: {translation: [-19.6, -14, 2.7]}, cylinder: {radius: 0.2, height: 5.4}}
  - {name: sphere_leg_2, class: support, transform: {translation: [-24.4, -14, 2.7]}, cylinder: {radius: 0.2, height: 5.4}}
  - {name: sphere_leg_3, class: support, transform: {translation: [-22, -11.6, 2.7]}, cylinder: {radius: 0.2, height: 5.4}}
  - {name: sphere_leg_4, class: support, transform: {translation: [-22, -16.4, 2.7]}, cylinder: {radius: 0.2, height: 5.4}}
  - {name: bund_south, class: wall, transform: {translation: [-31, -36.5, 0.5]}, box: {size: [20, 0.3, 1.0]}}
  - {name: bund_north, class: wall, transform: {translation: [-31, -9.5, 0.5]}, box: {size: [20, 0.3, 1.0]}}
  - {name: bund_west, class: wall, transform: {translation: [-44.5, -23, 0.5]}, box: {size: [0.3, 27, 1.0]}}
  - name: tank_header
    class: pipe
    pipe:
      radius: 0.2
      points: [[-35.3, -30, 1.5], [-26.7, -30, 1.5], [-26.7, -23, 1.5], [-12, -23, 1.5], [-12, -1.5, 1.5], [-12, -1.5, 6.6]]
  - {name: pump_house, class: building, transform: {translation: [-10, -40, 2.5]}, box: {size: [8, 6, 5]}}

  # ---------------------------------------------------------------- SE process unit
  - {name: column_1, semantic: 5, class: distillation_column, transform: {translation: [20, -25, 10]},
     cylinder: {radius: 1.3, height: 20, caps: top}}
  - {name: column_2, semantic: 6, class: distillation_column, transform: {translation: [30, -18, 8]},
     cylinder: {radius: 1.0, height: 16, caps: top}}
  - {name: column_1_platform_6m, class: platform, transform: {translation: [22.5, -25, 6.0]}, box: {size: [2.0, 3.0, 0.15]}}
  - {name: column_1_platform_14m, class: platform, transform: {translation: [17.5, -25, 14.0]}, box: {size: [2.0, 3.0, 0.15]}}
  - {name: column_2_platform_10m, class: platform, transform: {translation: [30, -15.7, 10.0]}, box: {size: [2.6, 1.6, 0.15]}}
  - name: column_overhead_line
    class: pipe
    pipe:
      radius: 0.2
      points: [[21.2, -25, 19.0], [25.0, -25, 19.0], [25.0, -25, 7.5], [25.0, -18, 7.5], [28.8, -18, 7.5]]
  - {name: vessel_1, semantic: 7, class: pressure_vessel, transform: {translation: [14, -10, 3.3]},
     cylinder: {radius: 1.4, height: 9, axis: x, caps: true}}
  - {name: vessel_saddle_west, class: support, transform: {translation: [11, -10, 1.0]}, box: {size: [0.5, 2.2, 2.0]}}
  - {name: vessel_saddle_east, class: support, transform: {translation: [17, -10, 1.0]}, box: {size: [0.5, 2.2, 2.0]}}
  - {name: exchanger_1, semantic: 8, class: heat_exchanger, transform: {translation: [38, -36, 2.2]},
     cylinder: {radius: 0.75, height: 6, axis: y, caps: true}}
  - {name: exchanger_saddle_south, class: support, transform: {translation: [38, -38.2, 0.775]}, box: {size: [1.2, 0.4, 1.55]}}
  - {name: exchanger_saddle_north, class: support, transform: {translation: [38, -33.8, 0.775]}, box: {size: [1.2, 0.4, 1.55]}}
  - {name: control_room, class: building, transform: {translation: [40, -8, 3.0]}, box: {size: [10, 6, 6]}}
  - {name: process_container_1, class: container, transform: {translation: [8, -38, 1.3]}, box: {size: [6.1, 2.44, 2.6]}}
  - {name: process_container_2, class: container, transform: {translation: [8.5, -38, 3.9], yaw_deg: 6}, box: {size: [6.1, 2.44, 2.6]}}

  # ---------------------------------------------------------------- NW utilities
  - {name: pump_skid_1, semantic: 9, class: pump_skid, transform: {translation: [-34, 20, 0.3]},
     mesh: {file: meshes/pump_skid.obj}}
  - {name: pump_skid_2, semantic: 10, class: pump_skid, transform: {translation: [-26, 20, 0.3]},
     mesh: {file: meshes/pump_skid.obj}}
  - {name: skid_base_1, class: steel, transform: {translation: [-34, 20, 0.15]}, box: {size: [3.2, 1.6, 0.3]}}
  - {name: skid_base_2, class: steel, transform: {translation: [-26, 20, 0.15]}, box: {size: [3.2, 1.6, 0.3]}}
  - {name: skid_fence_north, class: fence, transform: {translation: [-30, 24, 1.1]}, box: {size: [14, 0.1, 2.2]}}
  - {name: skid_fence_west, class: fence, transform: {translation: [-37, 21, 1.1]}, box: {size: [0.1, 6, 2.2]}}
  - name: skid_discharge_header
    class: pipe
    pipe:
      radius: 0.12
      points: [[-33.2, 20, 1.3], [-33.2, 20, 4.0], [-25.2, 20, 4.0], [-25.2, 20, 1.3]]
  - {name: transformer_1, semantic: 11, class: transformer, transform: {translation: [-40, 38, 1.4]},
     box: {size: [3.0, 2.2, 2.8]}}
  - {name: transformer_bund, class: wall, transform: {translation: [-40, 34.5, 0.3]}, box: {size: [6, 0.3, 0.6]}}
  - {name: vertical_vessel_1, semantic: 12, class: vertical_vessel, transform: {translation: [-16, 36, 5.0]},
     cylinder: {radius: 1.0, height: 6.0, caps: true}}
  - {name: vessel_stand_1, class: support, transform: {translation: [-16.8, 36, 1.0]}, box: {size: [0.3, 0.3, 2.0]}}
  - {name: vessel_stand_2, class: support, transform: {translation: [-15.2, 36, 1.0]}, box: {size: [0.3, 0.3, 2.0]}}
  - {name: utility_building, class: building, transform: {translation: [-24, 44, 3.0]}, box: {size: [12, 6, 6]}}
  - {name: cooling_unit, class: structure, transform: {translation: [-8, 20, 2.0]}, box: {size: [4, 4, 4]}}

  # ---------------------------------------------------------------- NE loading
  - {name: horizontal_tank_1, semantic: 13, class: storage_tank, transform: {translation: [30, 30, 2.6]},
     cylinder: {radius: 1.5, height: 10, axis: x, caps: true}}
  - {name: tank_saddle_west, class: support, transform: {translation: [26.5, 30, 0.7]}, box: {size: [0.5, 2.4, 1.4]}}
  - {name: tank_saddle_east, class: support, transform: {translation: [33.5, 30, 0.7]}, box: {size: [0.5, 2.4, 1.4]}}
  - {name: flare_stack_1, semantic: 14, class: flare_stack, transform: {translation: [42, 42, 11]},
     cylinder: {radius: 0.6, height: 22, caps: top}}
  - name: flare_stiffener_ring
    class: structure
    transform: {translation: [42, 42, 12]}
    torus: {major_radius: 0.75, minor_radius: 0.1}
  - name: loading_pipe_run
    semantic: 15
    class: pipe_run
    pipe:
      radius: 0.25
      points: [[10, 14, 3.0], [24, 14, 3.0], [24, 22, 3.0], [38, 22, 3.0]]
  - {name: pipe_run_support_1, class: steel, transform: {translation: [14, 14, 1.35]}, box: {size: [0.2, 0.2, 2.7]}}
  - {name: pipe_run_support_2, class: steel, transform: {translation: [20, 14, 1.35]}, box: {size: [0.2, 0.2, 2.7]}}
  - {name: pipe_run_support_3, class: steel, transform: {translation: [24, 18, 1.35]}, box: {size: [0.2, 0.2, 2.7]}}
  - {name: pipe_run_support_4, class: steel, transform: {translation: [30, 22, 1.35]}, box: {size: [0.2, 0.2, 2.7]}}
  - {name: pipe_run_support_5, class: steel, transform: {translation: [36, 22, 1.35]}, box: {size: [0.2, 0.2, 2.7]}}
  - name: pipe_spool_1
    semantic: 16
    class: pipe_spool
    pipe:
      radius: 0.3
      points: [[12, 38, 1.0], [12, 38, 4.0], [18, 38, 4.0], [18, 44, 4.0], [18, 44, 1.0]]
  - {name: loading_platform, class: platform, transform: {translation: [30, 42, 4.0]}, box: {size: [8, 4, 0.3]}}
  - {name: loading_platform_leg_1, class: steel, transform: {translation: [26.5, 40.5, 1.9]}, box: {size: [0.3, 0.3, 3.8]}}
  - {name: loading_platform_leg_2, class: steel, transform: {translation: [33.5, 40.5, 1.9]}, box: {size: [0.3, 0.3, 3.8]}}
  - {name: loading_platform_leg_3, class: steel, transform: {translation: [26.5, 43.5, 1.9]}, box: {size: [0.3, 0.3, 3.8]}}
  - {name: loading_platform_leg_4, class: steel, transform: {translation: [33.5, 43.5, 1.9]}, box: {size: [0.3, 0.3, 3.8]}}
  - {name: loading_container_1, class: container, transform: {translation: [40, 12, 1.3], yaw_deg: 90}, box: {size: [6.1, 2.44, 2.6]}}

  # ---------------------------------------------------------------- pipe racks (y = 0, x = 0)
  - {name: rack_ew_stringer_s, class: steel, transform: {translation: [0, -1.5, 7.0]}, box: {size: [70, 0.3, 0.3]}}
  - {name: rack_ew_stringer_n, class: steel, transform: {translation: [0, 1.5, 7.0]}, box: {size: [70, 0.3, 0.3]}}
  - {name: rack_ns_stringer_w, class: steel, transform: {translation: [-1.5, 0, 7.6]}, box: {size: [0.3, 70, 0.3]}}
  - {name: rack_ns_stringer_e, class: steel, transform: {translation: [1.5, 0, 7.6]}, box: {size: [0.3, 70, 0.3]}}
  - {name: rack_ew_line_1, class: pipe, pipe: {radius: 0.2, points: [[-35, -0.7, 7.35], [35, -0.7, 7.35]]}}
  - {name: rack_ew_line_2, class: pipe, pipe: {radius: 0.15, points: [[-35, 0.6, 7.3], [35, 0.6, 7.3]]}}
  - {name: rack_ns_line_1, class: pipe, pipe: {radius: 0.2, points: [[-0.7, -35, 7.95], [-0.7, 35, 7.95]]}}
  - {name: rack_col_ew_w_s, class: steel, transform: {translation: [-35, -1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_w_n, class: steel, transform: {translation: [-35, 1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_1_s, class: steel, transform: {translation: [-20, -1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_1_n, class: steel, transform: {translation: [-20, 1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_2_s, class: steel, transform: {translation: [-8, -1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_2_n, class: steel, transform: {translation: [-8, 1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_3_s, class: steel, transform: {translation: [8, -1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_3_n, class: steel, transform: {translation: [8, 1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_4_s, class: steel, transform: {translation: [20, -1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_4_n, class: steel, transform: {translation: [20, 1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_e_s, class: steel, transform: {translation: [35, -1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ew_e_n, class: steel, transform: {translation: [35, 1.5, 3.5]}, box: {size: [0.3, 0.3, 7.0]}}
  - {name: rack_col_ns_s_w, class: steel, transform: {translation: [-1.5, -35, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}
  - {name: rack_col_ns_s_e, class: steel, transform: {translation: [1.5, -35, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}
  - {name: rack_col_ns_1_w, class: steel, transform: {translation: [-1.5, -18, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}
  - {name: rack_col_ns_1_e, class: steel, transform: {translation: [1.5, -18, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}
  - {name: rack_col_ns_2_w, class: steel, transform: {translation: [-1.5, 18, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}
  - {name: rack_col_ns_2_e, class: steel, transform: {translation: [1.5, 18, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}
  - {name: rack_col_ns_n_w, class: steel, transform: {translation: [-1.5, 35, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}
  - {name: rack_col_ns_n_e, class: steel, transform: {translation: [1.5, 35, 3.8]}, box: {size: [0.3, 0.3, 7.6]}}

  # ---------------------------------------------------------------- site furniture
  - {name: light_pole_1, class: pole, transform: {translation: [-45, 0, 6]}, cylinder: {radius: 0.12, height: 12}}
  - {name: light_pole_2, class: pole, transform: {translation: [45, 0, 6]}, cylinder: {radius: 0.12, height: 12}}
  - {name: light_pole_3, class: pole, transform: {translation: [0, -45, 6]}, cylinder: {radius: 0.12, height: 12}}
  - {name: light_pole_4, class: pole, transform: {translation: [0, 45, 6]}, cylinder: {radius: 0.12, height: 12}}
  - {name: crate_1, class: crate, transform: {translation: [-6, -30, 0.6]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_2, class: crate, transform: {translation: [-4.6, -30.3, 0.6], yaw_deg: 20}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_3, class: crate, transform: {translation: [6, 30, 0.6]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: site_wall_south, class: wall, transform: {translation: [20, -48, 1.5]}, box: {size: [40, 0.3, 3.0]}}
