# Small world for fast tests: 12 x 10 x 6 m, a wall, two semantics.
# Format: services/sim/WORLD_FORMAT.md.
name: small_test
bounds: {min: [-6, -5, 0], max: [6, 5, 6]}
start: {x: -4.5, y: -3.5, z: 1.5, yaw_deg: 0}

objects:
  - name: ground
    class: ground
    transform: {translation: [0, 0, -0.1]}
    box: {size: [12, 10, 0.2]}

  - name: cabinet_1                            # its -x face (x = -2.4) faces the start area
    semantic: 1
    class: cabinet
    transform: {translation: [-1.9, 0, 1.5]}
    box: {size: [1.0, 2.0, 3.0]}

  - name: tank_1
    semantic: 2
    class: tank
    transform: {translation: [3.0, 2.0, 2.0]}
    cylinder: {radius: 1.0, height: 4.0, caps: top}

  - name: wall
    class: wall
    transform: {translation: [1.0, -2.0, 2.0]}
    box: {size: [0.3, 6.0, 4.0]}
