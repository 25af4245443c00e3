# Outdoor plant yard: 40 x 30 x 15 m, five semantics with large flat tops and vertical faces.
# Format: services/sim/WORLD_FORMAT.md. Units: metres, degrees in *_deg keys. z up, ground at z = 0.
#
# Layout (top view, x east, y north):
#   SW  start area behind a 1.2 m low wall (y = -3)
#   NW  a stack of two 20 ft containers (semantic) and a single container, crates
#   N   horizontal storage tank on two saddles (fly under it), line to the loading platform
#   NE  truck loading platform: steel deck at 4 m on columns with a stair, truck bay beneath
#   S   transformer on a plinth inside a 0.6 m bund, bushings on its lid
#   SE  electrical house (e-house) on 1.8 m stilts with a stair and landing at its door
# Boxes standing on the ground (container stack, transformer) keep their bottom face: it can
# never be seen and caps their reachable share.
name: yard
bounds: {min: [-20, -15, 0], max: [20, 15, 15]}
start: {x: -17.0, y: -12.0, z: 1.5, yaw_deg: 45}

objects:
  - name: ground
    class: ground
    transform: {translation: [0, 0, -0.1]}
    box: {size: [40, 30, 0.2]}

  # ---------------------------------------------------------------- semantics
  - name: container_stack_1
    semantic: 1
    class: container_stack
    transform: {translation: [-15.0, 9.0, 2.59]}
    box: {size: [6.06, 2.44, 5.18]}                  # two 20 ft containers, one above the other

  - name: storage_tank_1
    semantic: 2
    class: storage_tank
    transform: {translation: [2.5, 10.0, 2.6]}
    cylinder: {radius: 1.4, height: 8.0, axis: x, caps: true}   # bottom 1.2 m above ground

  - name: loading_platform_1
    semantic: 3
    class: loading_platform
    transform: {translation: [14.5, 4.0, 3.85]}
    box: {size: [8.0, 3.0, 0.3]}                     # deck top at 4.0 m

  - name: transformer_1
    semantic: 4
    class: transformer
    transform: {translation: [-1.0, -9.0, 1.5]}
    box: {size: [3.0, 2.0, 2.6]}                     # on a 0.2 m plinth

  - name: ehouse_1
    semantic: 5
    class: electrical_house
    transform: {translation: [12.0, -9.0, 3.4]}
    box: {size: [8.0, 3.5, 3.2]}                     # floor at 1.8 m, flat roof at 5.0 m

  # ---------------------------------------------------------------- start area
  - {name: low_wall, class: wall, transform: {translation: [-13.0, -3.0, 0.6]}, box: {size: [14.0, 0.3, 1.2]}}

  # ---------------------------------------------------------------- containers
  - {name: container_2, class: container, transform: {translation: [-7.0, 9.0, 1.295]}, box: {size: [6.06, 2.44, 2.59]}}
  - {name: crate_1, class: crate, transform: {translation: [-9.0, 4.5, 0.6]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_2, class: crate, transform: {translation: [-7.6, 4.4, 0.6], yaw_deg: 10}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_3, class: crate, transform: {translation: [-8.3, 4.45, 1.8]}, box: {size: [1.2, 1.2, 1.2]}}

  # ---------------------------------------------------------------- tank
  - {name: tank_saddle_west, class: support, transform: {translation: [0.0, 10.0, 0.65]}, box: {size: [0.5, 2.2, 1.3]}}
  - {name: tank_saddle_east, class: support, transform: {translation: [5.0, 10.0, 0.65]}, box: {size: [0.5, 2.2, 1.3]}}
  - name: tank_outlet_line                          # from the east head over to the deck's north edge (loading arm)
    class: pipe
    pipe:
      radius: 0.1
      points: [[6.5, 10.0, 2.6], [9.5, 10.0, 2.6], [9.5, 10.0, 5.0], [16.0, 10.0, 5.0], [16.0, 5.8, 5.0]]

  # ---------------------------------------------------------------- loading platform
  - {name: platform_column_1, class: steel, transform: {translation: [10.8, 2.8, 1.85]}, box: {size: [0.25, 0.25, 3.7]}}
  - {name: platform_column_2, class: steel, transform: {translation: [10.8, 5.2, 1.85]}, box: {size: [0.25, 0.25, 3.7]}}
  - {name: platform_column_3, class: steel, transform: {translation: [14.5, 2.8, 1.85]}, box: {size: [0.25, 0.25, 3.7]}}
  - {name: platform_column_4, class: steel, transform: {translation: [14.5, 5.2, 1.85]}, box: {size: [0.25, 0.25, 3.7]}}
  - {name: platform_column_5, class: steel, transform: {translation: [18.2, 2.8, 1.85]}, box: {size: [0.25, 0.25, 3.7]}}
  - {name: platform_column_6, class: steel, transform: {translation: [18.2, 5.2, 1.85]}, box: {size: [0.25, 0.25, 3.7]}}
  - name: platform_stair                            # 41 deg flight from the ground at x = 6 to the landing
    class: stair
    transform: {translation: [8.25, 1.9, 1.975], rpy_deg: [0, -41.28, 0]}
    box: {size: [5.99, 1.0, 0.15]}
  - {name: platform_stair_landing, class: steel, transform: {translation: [11.1, 1.9, 3.95]}, box: {size: [1.2, 1.2, 0.1]}}

  # ---------------------------------------------------------------- transformer
  - {name: transformer_plinth, class: plinth, transform: {translation: [-1.0, -9.0, 0.1]}, box: {size: [3.6, 2.6, 0.2]}}
  - {name: transformer_bushing_1, class: bushing, transform: {translation: [-1.8, -9.0, 3.2]}, cylinder: {radius: 0.1, height: 0.8}}
  - {name: transformer_bushing_2, class: bushing, transform: {translation: [-1.0, -9.0, 3.2]}, cylinder: {radius: 0.1, height: 0.8}}
  - {name: transformer_bushing_3, class: bushing, transform: {translation: [-0.2, -9.0, 3.2]}, cylinder: {radius: 0.1, height: 0.8}}
  - {name: bund_north, class: wall, transform: {translation: [-1.0, -5.85, 0.3]}, box: {size: [7.0, 0.2, 0.6]}}
  - {name: bund_south, class: wall, transform: {translation: [-1.0, -12.15, 0.3]}, box: {size: [7.0, 0.2, 0.6]}}
  - {name: bund_west, class: wall, transform: {translation: [-4.4, -9.0, 0.3]}, box: {size: [0.2, 6.1, 0.6]}}
  - {name: bund_east, class: wall, transform: {translation: [2.4, -9.0, 0.3]}, box: {size: [0.2, 6.1, 0.6]}}

  # ---------------------------------------------------------------- e-house
  - {name: ehouse_stilt_1, class: steel, transform: {translation: [8.3, -10.45, 0.9]}, box: {size: [0.3, 0.3, 1.8]}}
  - {name: ehouse_stilt_2, class: steel, transform: {translation: [8.3, -7.55, 0.9]}, box: {size: [0.3, 0.3, 1.8]}}
  - {name: ehouse_stilt_3, class: steel, transform: {translation: [12.0, -10.45, 0.9]}, box: {size: [0.3, 0.3, 1.8]}}
  - {name: ehouse_stilt_4, class: steel, transform: {translation: [12.0, -7.55, 0.9]}, box: {size: [0.3, 0.3, 1.8]}}
  - {name: ehouse_stilt_5, class: steel, transform: {translation: [15.7, -10.45, 0.9]}, box: {size: [0.3, 0.3, 1.8]}}
  - {name: ehouse_stilt_6, class: steel, transform: {translation: [15.7, -7.55, 0.9]}, box: {size: [0.3, 0.3, 1.8]}}
  - {name: ehouse_landing, class: steel, transform: {translation: [7.25, -8.0, 1.75]}, box: {size: [1.5, 1.2, 0.1]}}
  - name: ehouse_stair                              # 40 deg flight down to the west
    class: stair
    transform: {translation: [5.45, -8.0, 0.875], rpy_deg: [0, -40.0, 0]}
    box: {size: [2.72, 1.0, 0.12]}

  # ---------------------------------------------------------------- yard
  - {name: light_pole_1, class: pole, transform: {translation: [-9.0, -6.0, 5.0]}, cylinder: {radius: 0.1, height: 10}}
  - {name: light_pole_2, class: pole, transform: {translation: [7.0, -1.0, 5.0]}, cylinder: {radius: 0.1, height: 10}}
  - {name: light_pole_3, class: pole, transform: {translation: [-1.0, 13.5, 5.0]}, cylinder: {radius: 0.1, height: 10}}
  - {name: light_pole_4, class: pole, transform: {translation: [18.5, -3.0, 5.0]}, cylinder: {radius: 0.1, height: 10}}
