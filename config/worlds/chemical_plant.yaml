# Default swap world: a chemical plant section, 44 x 28 x 20 m, six semantics of interest.
# Format: services/sim/WORLD_FORMAT.md. Units: metres, degrees in *_deg keys. z up, ground at z = 0.
#
# Layout (top view, x east, y north):
#   NW  storage tank inside a 1 m bund, blast wall east of it
#   N   distillation column with three platforms and an overhead line to the heat exchanger (NE)
#   C   pipe rack along x at y -2.5..0.5, beams at 6 m, three pipes on it (one is a semantic)
#   SW  horizontal pressure vessel on saddles (fly under it), fed from the rack
#   S   stacked containers and crates; SE pump skid behind a fence open to the north
#   NE  control room
name: chemical_plant
bounds: {min: [-22, -14, 0], max: [22, 14, 20]}
start: {x: -19.5, y: -11.0, z: 1.5, yaw_deg: 30}

objects:
  - name: ground
    class: ground
    transform: {translation: [0, 0, -0.1]}
    box: {size: [44, 28, 0.2]}

  # ---------------------------------------------------------------- semantics
  - name: storage_tank_1
    semantic: 1
    class: storage_tank
    transform: {translation: [-14.5, 7.5, 0]}
    mesh: {file: meshes/storage_tank.obj}      # r 3.5 m, 9 m shell, cone roof; open bottom

  - name: pressure_vessel_1
    semantic: 2
    class: pressure_vessel
    transform: {translation: [-13, -6, 3.3]}
    cylinder: {radius: 1.4, height: 9, axis: x, caps: true}

  - name: distillation_column_1
    semantic: 3
    class: distillation_column
    transform: {translation: [0, 8.5, 9]}
    cylinder: {radius: 1.3, height: 18, caps: top}

  - name: heat_exchanger_1
    semantic: 4
    class: heat_exchanger
    transform: {translation: [9, 8.5, 2.2]}
    cylinder: {radius: 0.75, height: 6, axis: x, caps: true}

  - name: pump_skid_1
    semantic: 5
    class: pump_skid
    transform: {translation: [9, -7.5, 0.3]}
    mesh: {file: meshes/pump_skid.obj}         # motor, guard, casing on the skid base below

  - name: rack_process_line
    semantic: 6
    class: pipe_rack_section
    pipe:
      radius: 0.3
      points: [[-5.5, -0.8, 6.45], [12.5, -0.8, 6.45], [12.5, -0.8, 1.5]]

  # ---------------------------------------------------------------- tank area
  - {name: bund_north, class: wall, transform: {translation: [-14.5, 13.0, 0.5]}, box: {size: [11.3, 0.3, 1.0]}}
  - {name: bund_south, class: wall, transform: {translation: [-14.5, 2.0, 0.5]}, box: {size: [11.3, 0.3, 1.0]}}
  - {name: bund_west, class: wall, transform: {translation: [-20.0, 7.5, 0.5]}, box: {size: [0.3, 11.3, 1.0]}}
  - {name: bund_east, class: wall, transform: {translation: [-9.0, 7.5, 0.5]}, box: {size: [0.3, 11.3, 1.0]}}
  - {name: blast_wall, class: wall, transform: {translation: [-6.5, 8.5, 2.5]}, box: {size: [0.4, 9.0, 5.0]}}

  # ---------------------------------------------------------------- vessel area
  - {name: vessel_saddle_west, class: support, transform: {translation: [-16, -6, 1.0]}, box: {size: [0.5, 2.2, 2.0]}}
  - {name: vessel_saddle_east, class: support, transform: {translation: [-10, -6, 1.0]}, box: {size: [0.5, 2.2, 2.0]}}

  # ---------------------------------------------------------------- column
  - {name: column_platform_5m, class: platform, transform: {translation: [2.5, 8.5, 5.0]}, box: {size: [2.0, 3.0, 0.15]}}
  - {name: column_platform_10m, class: platform, transform: {translation: [-2.5, 8.5, 10.0]}, box: {size: [2.0, 3.0, 0.15]}}
  - {name: column_platform_15m, class: platform, transform: {translation: [2.5, 8.5, 15.0]}, box: {size: [2.0, 3.0, 0.15]}}
  - name: column_stiffener_ring
    class: structure
    transform: {translation: [0, 8.5, 12.5]}
    torus: {major_radius: 1.45, minor_radius: 0.12}
  - name: overhead_vapour_line
    class: pipe
    pipe:
      radius: 0.2
      points: [[1.2, 8.5, 17.0], [4.2, 8.5, 17.0], [4.2, 8.5, 2.2], [5.95, 8.5, 2.2]]

  # ---------------------------------------------------------------- heat exchanger
  - {name: exchanger_saddle_west, class: support, transform: {translation: [7.2, 8.5, 0.775]}, box: {size: [0.4, 1.2, 1.55]}}
  - {name: exchanger_saddle_east, class: support, transform: {translation: [10.8, 8.5, 0.775]}, box: {size: [0.4, 1.2, 1.55]}}
  - name: cooling_water_line
    class: pipe
    pipe:
      radius: 0.12
      points: [[11.0, 8.5, 2.85], [11.0, 8.5, 4.5], [11.0, 12.5, 4.5]]
  - {name: control_room, class: building, transform: {translation: [17, 11.5, 2.0]}, box: {size: [6, 4, 4]}}

  # ---------------------------------------------------------------- pipe rack
  - {name: rack_column_1s, class: steel, transform: {translation: [-5, -2.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_column_1n, class: steel, transform: {translation: [-5, 0.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_column_2s, class: steel, transform: {translation: [0, -2.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_column_2n, class: steel, transform: {translation: [0, 0.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_column_3s, class: steel, transform: {translation: [5, -2.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_column_3n, class: steel, transform: {translation: [5, 0.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_column_4s, class: steel, transform: {translation: [10, -2.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_column_4n, class: steel, transform: {translation: [10, 0.5, 3.0]}, box: {size: [0.3, 0.3, 6.0]}}
  - {name: rack_beam_1, class: steel, transform: {translation: [-5, -1, 6.0]}, box: {size: [0.3, 3.3, 0.3]}}
  - {name: rack_beam_2, class: steel, transform: {translation: [0, -1, 6.0]}, box: {size: [0.3, 3.3, 0.3]}}
  - {name: rack_beam_3, class: steel, transform: {translation: [5, -1, 6.0]}, box: {size: [0.3, 3.3, 0.3]}}
  - {name: rack_beam_4, class: steel, transform: {translation: [10, -1, 6.0]}, box: {size: [0.3, 3.3, 0.3]}}
  - {name: rack_stringer_s, class: steel, transform: {translation: [2.5, -2.5, 6.0]}, box: {size: [15.3, 0.3, 0.3]}}
  - {name: rack_stringer_n, class: steel, transform: {translation: [2.5, 0.5, 6.0]}, box: {size: [15.3, 0.3, 0.3]}}
  - name: rack_feed_line                      # runs on to the pressure vessel's top nozzle
    class: pipe
    pipe:
      radius: 0.2
      points: [[11, -2.0, 6.35], [-11, -2.0, 6.35], [-11, -6.0, 6.35], [-11, -6.0, 4.65]]
  - name: rack_utility_line
    class: pipe
    pipe:
      radius: 0.15
      points: [[-6, -1.65, 6.3], [11, -1.65, 6.3]]
  - name: rack_return_line
    class: pipe
    pipe:
      radius: 0.15
      points: [[-6, 0.1, 6.3], [10, 0.1, 6.3]]
  - name: rack_return_elbow                   # turns the return line down at x = 10
    class: pipe
    transform: {translation: [10, 0.1, 5.8], rpy_deg: [-90, -90, 0]}
    elbow: {major_radius: 0.5, minor_radius: 0.15, sweep_deg: 90, caps: false}
  - name: rack_return_drop
    class: pipe
    pipe:
      radius: 0.15
      caps: bottom
      points: [[10.5, 0.1, 0.3], [10.5, 0.1, 5.8]]

  # ---------------------------------------------------------------- pump skid
  - {name: skid_base, class: steel, transform: {translation: [9, -7.5, 0.15]}, box: {size: [3.2, 1.6, 0.3]}}
  - {name: skid_motor_pedestal_1, class: steel, transform: {translation: [7.9, -7.5, 0.425]}, box: {size: [0.15, 0.5, 0.25]}}
  - {name: skid_motor_pedestal_2, class: steel, transform: {translation: [8.55, -7.5, 0.425]}, box: {size: [0.15, 0.5, 0.25]}}
  - {name: skid_pump_pedestal, class: steel, transform: {translation: [9.8, -7.5, 0.425]}, box: {size: [0.3, 0.3, 0.25]}}
  - {name: skid_fence_south, class: fence, transform: {translation: [9, -10.5, 1.1]}, box: {size: [7.0, 0.1, 2.2]}}
  - {name: skid_fence_east, class: fence, transform: {translation: [12.5, -8.0, 1.1]}, box: {size: [0.1, 5.0, 2.2]}}
  - {name: skid_fence_west, class: fence, transform: {translation: [5.5, -8.0, 1.1]}, box: {size: [0.1, 5.0, 2.2]}}
  - name: pump_discharge_line
    class: pipe
    pipe:
      radius: 0.1
      points: [[9.8, -7.5, 1.3], [9.8, -7.5, 4.5], [9.8, -3.0, 4.5]]

  # ---------------------------------------------------------------- yard
  - {name: container_1, class: container, transform: {translation: [-2, -10, 1.3]}, box: {size: [6.1, 2.44, 2.6]}}
  - {name: container_2, class: container, transform: {translation: [-1.5, -10, 3.9], yaw_deg: 8}, box: {size: [6.1, 2.44, 2.6]}}
  - {name: container_3, class: container, transform: {translation: [-2.5, -6.2, 1.3]}, box: {size: [6.1, 2.44, 2.6]}}
  - {name: crate_1, class: crate, transform: {translation: [3.5, -6.0, 0.6]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_2, class: crate, transform: {translation: [4.8, -6.2, 0.6], yaw_deg: 15}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_3, class: crate, transform: {translation: [4.1, -6.1, 1.8]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: light_pole_1, class: pole, transform: {translation: [-8, -1.0, 5]}, cylinder: {radius: 0.1, height: 10}}
  - {name: light_pole_2, class: pole, transform: {translation: [15, 3.0, 5]}, cylinder: {radius: 0.1, height: 10}}
  - {name: light_pole_3, class: pole, transform: {translation: [-20.5, 0.5, 5]}, cylinder: {radius: 0.1, height: 10}}
