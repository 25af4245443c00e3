# Basement plant room: 30 x 20 x 4.5 m inside walls and a ceiling, two corridors, four rooms, four semantics.
# Format: services/sim/WORLD_FORMAT.md. Units: metres, degrees in *_deg keys. z up, floor at z = 0.
#
# Layout (top view, x east, y north; walls 0.2 m thick to the ceiling at 4.5 m, doors 2.0 x 2.4 m):
#   W   corridor C1 along the west wall (x -15..-11.6), start at its south end
#   N   corridor C2 along the north wall (y 6.6..10), a pipe run on wall brackets (semantic)
#   CW  boiler room (x -11.4..1.9, y -2.9..6.4): boiler on a plinth, flue through the ceiling
#   CE  pump room (x 2.1..15, y -2.9..6.4): duty pump skid (semantic) and a standby skid
#   SW  electrical room (x -11.4..3.9, y -10..-3.1): free-standing switchboard with rear access
#   SE  store (x 4.1..15, y -10..-3.1): shelving and crates, reached from the pump room
# Doors: C1-electrical room, C1-boiler room, C2-boiler room, C2-pump room, boiler-pump room,
# pump room-store. The drone flies inside the walls: the bounds are the rooms' inner faces.
# The switchboard's bottom (on the floor) and the undersides of the pump's motor and casing
# (0.2 m above the skid plate) can never be seen and cap their reachable share.
name: basement
bounds: {min: [-15, -10, 0], max: [15, 10, 4.5]}
start: {x: -13.3, y: -8.3, z: 1.5, yaw_deg: 90}

objects:
  - name: ground
    class: ground
    transform: {translation: [0, 0, -0.1]}
    box: {size: [30.4, 20.4, 0.2]}
  - {name: ceiling, class: ceiling, transform: {translation: [0, 0, 4.6]}, box: {size: [30.4, 20.4, 0.2]}}

  # ---------------------------------------------------------------- semantics
  - name: boiler_1
    semantic: 1
    class: boiler
    transform: {translation: [-8.0, 3.5, 1.65]}
    cylinder: {radius: 1.1, height: 3.0, caps: top}   # on a 0.15 m plinth; the bottom is not a surface

  - name: pump_1
    semantic: 2
    class: pump
    transform: {translation: [11.5, 0.8, 0.3]}
    mesh: {file: meshes/pump_skid.obj}                # motor, coupling guard, volute on the skid below

  - name: switchboard_1
    semantic: 3
    class: electrical_cabinet
    transform: {translation: [-3.0, -7.8, 1.1]}
    box: {size: [3.0, 0.8, 2.2]}                      # rear access: 1.8 m to the south wall

  - name: pipe_run_1
    semantic: 4
    class: pipe_run
    pipe:                                             # enters through the east wall, capped west end
      radius: 0.15
      caps: bottom
      points: [[-11.0, 9.35, 3.2], [15.0, 9.35, 3.2]]

  # ---------------------------------------------------------------- outer walls (inner faces on the bounds)
  - {name: wall_south, class: wall, transform: {translation: [0, -10.1, 2.25]}, box: {size: [30.4, 0.2, 4.5]}}
  - {name: wall_north, class: wall, transform: {translation: [0, 10.1, 2.25]}, box: {size: [30.4, 0.2, 4.5]}}
  - {name: wall_west, class: wall, transform: {translation: [-15.1, 0, 2.25]}, box: {size: [0.2, 20.0, 4.5]}}
  - {name: wall_east, class: wall, transform: {translation: [15.1, 0, 2.25]}, box: {size: [0.2, 20.0, 4.5]}}

  # ---------------------------------------------------------------- wall A: x = -11.5, C1 | rooms
  - {name: wall_a_1, class: wall, transform: {translation: [-11.5, -8.5, 2.25]}, box: {size: [0.2, 3.0, 4.5]}}
  - {name: wall_a_lintel_1, class: wall, transform: {translation: [-11.5, -6.0, 3.45]}, box: {size: [0.2, 2.0, 2.1]}}
  - {name: wall_a_2, class: wall, transform: {translation: [-11.5, -2.0, 2.25]}, box: {size: [0.2, 6.0, 4.5]}}
  - {name: wall_a_lintel_2, class: wall, transform: {translation: [-11.5, 2.0, 3.45]}, box: {size: [0.2, 2.0, 2.1]}}
  - {name: wall_a_3, class: wall, transform: {translation: [-11.5, 4.8, 2.25]}, box: {size: [0.2, 3.6, 4.5]}}

  # ---------------------------------------------------------------- wall B: y = 6.5, C2 | boiler and pump rooms
  - {name: wall_b_1, class: wall, transform: {translation: [-8.3, 6.5, 2.25]}, box: {size: [6.6, 0.2, 4.5]}}
  - {name: wall_b_lintel_1, class: wall, transform: {translation: [-4.0, 6.5, 3.45]}, box: {size: [2.0, 0.2, 2.1]}}
  - {name: wall_b_2, class: wall, transform: {translation: [3.0, 6.5, 2.25]}, box: {size: [12.0, 0.2, 4.5]}}
  - {name: wall_b_lintel_2, class: wall, transform: {translation: [10.0, 6.5, 3.45]}, box: {size: [2.0, 0.2, 2.1]}}
  - {name: wall_b_3, class: wall, transform: {translation: [13.0, 6.5, 2.25]}, box: {size: [4.0, 0.2, 4.5]}}

  # ---------------------------------------------------------------- wall C: x = 2, boiler room | pump room
  - {name: wall_c_1, class: wall, transform: {translation: [2.0, -1.45, 2.25]}, box: {size: [0.2, 2.9, 4.5]}}
  - {name: wall_c_lintel, class: wall, transform: {translation: [2.0, 1.0, 3.45]}, box: {size: [0.2, 2.0, 2.1]}}
  - {name: wall_c_2, class: wall, transform: {translation: [2.0, 4.2, 2.25]}, box: {size: [0.2, 4.4, 4.5]}}

  # ---------------------------------------------------------------- wall D: y = -3, rooms | electrical room and store
  - {name: wall_d_1, class: wall, transform: {translation: [-1.2, -3.0, 2.25]}, box: {size: [20.4, 0.2, 4.5]}}
  - {name: wall_d_lintel, class: wall, transform: {translation: [10.0, -3.0, 3.45]}, box: {size: [2.0, 0.2, 2.1]}}
  - {name: wall_d_2, class: wall, transform: {translation: [13.0, -3.0, 2.25]}, box: {size: [4.0, 0.2, 4.5]}}

  # ---------------------------------------------------------------- wall E: x = 4, electrical room | store
  - {name: wall_e, class: wall, transform: {translation: [4.0, -6.55, 2.25]}, box: {size: [0.2, 6.9, 4.5]}}

  # ---------------------------------------------------------------- corridors
  - {name: c1_supply_duct, class: duct, transform: {translation: [-14.7, -0.5, 4.2]}, box: {size: [0.6, 17.0, 0.6]}}
  - {name: c2_bracket_1, class: support, transform: {translation: [-9.0, 9.675, 3.01]}, box: {size: [0.08, 0.65, 0.08]}}
  - {name: c2_bracket_2, class: support, transform: {translation: [-3.0, 9.675, 3.01]}, box: {size: [0.08, 0.65, 0.08]}}
  - {name: c2_bracket_3, class: support, transform: {translation: [3.0, 9.675, 3.01]}, box: {size: [0.08, 0.65, 0.08]}}
  - {name: c2_bracket_4, class: support, transform: {translation: [9.0, 9.675, 3.01]}, box: {size: [0.08, 0.65, 0.08]}}
  - {name: c2_bracket_5, class: support, transform: {translation: [13.5, 9.675, 3.01]}, box: {size: [0.08, 0.65, 0.08]}}

  # ---------------------------------------------------------------- boiler room
  - {name: boiler_plinth, class: plinth, transform: {translation: [-8.0, 3.5, 0.075]}, box: {size: [2.6, 2.6, 0.15]}}
  - name: boiler_flue
    class: flue
    pipe: {radius: 0.25, caps: false, points: [[-8.0, 3.5, 3.15], [-8.0, 3.5, 4.5]]}
  - name: boiler_flow_line                            # to the pump room through wall C
    class: pipe
    pipe: {radius: 0.08, caps: false, points: [[-6.95, 3.5, 2.6], [1.9, 3.5, 2.6]]}
  - {name: expansion_vessel, class: vessel, transform: {translation: [0.9, 5.4, 0.6]}, cylinder: {radius: 0.4, height: 1.2}}
  - {name: hot_water_cylinder, class: vessel, transform: {translation: [-10.4, -1.9, 0.9]}, cylinder: {radius: 0.5, height: 1.8}}

  # ---------------------------------------------------------------- pump room: duty skid (semantic above) and standby skid
  - {name: duty_skid_base, class: steel, transform: {translation: [11.5, 0.8, 0.15]}, box: {size: [3.2, 1.6, 0.3]}}
  - {name: duty_motor_pedestal_1, class: steel, transform: {translation: [10.4, 0.8, 0.425]}, box: {size: [0.15, 0.5, 0.25]}}
  - {name: duty_motor_pedestal_2, class: steel, transform: {translation: [11.05, 0.8, 0.425]}, box: {size: [0.15, 0.5, 0.25]}}
  - {name: duty_pump_pedestal, class: steel, transform: {translation: [12.3, 0.8, 0.425]}, box: {size: [0.3, 0.3, 0.25]}}
  - name: duty_discharge_line
    class: pipe
    pipe: {radius: 0.1, points: [[12.3, 0.8, 1.4], [12.3, 0.8, 3.6], [15.0, 0.8, 3.6]]}
  - {name: standby_skid_base, class: steel, transform: {translation: [11.5, 4.0, 0.15]}, box: {size: [3.2, 1.6, 0.3]}}
  - {name: standby_pump, class: pump, transform: {translation: [11.5, 4.0, 0.3]}, mesh: {file: meshes/pump_skid.obj}}
  - name: standby_discharge_line
    class: pipe
    pipe: {radius: 0.1, points: [[12.3, 4.0, 1.4], [12.3, 4.0, 3.6], [15.0, 4.0, 3.6]]}
  - {name: pump_control_panel, class: cabinet, transform: {translation: [2.25, -1.5, 1.5]}, box: {size: [0.3, 1.0, 1.2]}}

  # ---------------------------------------------------------------- electrical room
  - {name: switchboard_cable_ladder, class: cable_tray, transform: {translation: [-3.0, -7.8, 3.35]}, box: {size: [0.5, 0.1, 2.3]}}
  - {name: battery_rack, class: rack, transform: {translation: [2.6, -9.6, 0.9]}, box: {size: [2.6, 0.8, 1.8]}}
  - {name: cable_tray_south, class: cable_tray, transform: {translation: [-3.5, -9.7, 4.0]}, box: {size: [14.0, 0.4, 0.1]}}

  # ---------------------------------------------------------------- store
  - {name: shelf_1, class: shelf, transform: {translation: [7.5, -9.6, 1.1]}, box: {size: [5.0, 0.6, 2.2]}}
  - {name: shelf_2, class: shelf, transform: {translation: [14.6, -7.0, 1.1]}, box: {size: [0.6, 4.0, 2.2]}}
  - {name: crate_1, class: crate, transform: {translation: [6.5, -5.0, 0.6]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_2, class: crate, transform: {translation: [6.6, -5.1, 1.8], yaw_deg: 12}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: pallet_1, class: crate, transform: {translation: [10.5, -6.8, 0.4]}, box: {size: [1.2, 1.0, 0.8]}}
