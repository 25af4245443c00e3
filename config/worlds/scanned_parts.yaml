# Laydown yard with scanned/CAD parts: 30 x 24 x 10 m, four semantics that are mesh files.
# Format: services/sim/WORLD_FORMAT.md. Units: metres, degrees in *_deg keys. z up, ground at z = 0.
# Meshes: meshes/scanned/ (CGAL sample data; origin and licence in meshes/scanned/README.md),
# closed and outward facing, scaled to 3-3.5 m parts.
#
# Layout (top view, x east, y north):
#   SW  start area
#   NW  flange coupling (couplingdown.off) lying flat on a pedestal, drums by the wall
#   N   fan disk casting (fandisk.off) lying on its flat back on a pedestal
#   S   bell-mouth nozzle (turbine.off) standing on its rim on a cradle block
#   SE  mounting bracket (anchor.off) on a foot plinth and a prop under its base plate
#   C   free-standing 3 m partition wall; crates NE; building wall along the north edge
# The parts' faces resting on their pedestals stay in the semantics (they cannot be seen).
name: scanned_parts
bounds: {min: [-15, -12, 0], max: [15, 12, 10]}
start: {x: -12.0, y: -9.0, z: 1.5, yaw_deg: 30}

objects:
  - name: ground
    class: ground
    transform: {translation: [0, 0, -0.1]}
    box: {size: [30, 24, 0.2]}

  # ---------------------------------------------------------------- semantics
  - name: coupling_1
    semantic: 1
    class: flange_coupling
    transform: {translation: [-8.0, 5.0, 1.838]}
    mesh: {file: meshes/scanned/couplingdown.off, scale: 3.5}     # 3.5 m dia, 1.28 m thick

  - name: fandisk_1
    semantic: 2
    class: casting
    transform: {translation: [3.0, 6.0, 1.767], rpy_deg: [-90, 0, 0]}
    mesh: {file: meshes/scanned/fandisk.off, scale: 3.0}          # 2.8 x 3.0 x 1.5 m, flat back down

  - name: nozzle_1
    semantic: 3
    class: bell_mouth_nozzle
    transform: {translation: [-4.0, -5.0, 2.47]}
    mesh: {file: meshes/scanned/turbine.off, scale: 3.0}          # 3 m flange, 0.69 m deep, axis x

  - name: bracket_1
    semantic: 4
    class: mounting_bracket
    transform: {translation: [8.0, -4.0, 1.885]}
    mesh: {file: meshes/scanned/anchor.off, scale: 3.0}           # 3.0 x 1.9 x 2.6 m

  # ---------------------------------------------------------------- stands
  - {name: coupling_pedestal, class: pedestal, transform: {translation: [-8.0, 5.0, 0.6]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: fandisk_pedestal, class: pedestal, transform: {translation: [3.0, 6.0, 0.5]}, box: {size: [1.2, 1.2, 1.0]}}
  - {name: nozzle_cradle, class: pedestal, transform: {translation: [-4.0, -5.0, 0.5]}, box: {size: [0.9, 1.2, 1.0]}}
  - {name: bracket_foot_plinth, class: pedestal, transform: {translation: [9.3125, -4.0, 0.3]}, box: {size: [0.5, 1.6, 0.6]}}
  - {name: bracket_prop, class: pedestal, transform: {translation: [6.75, -4.0, 0.7875]}, box: {size: [0.4, 0.4, 1.575]}}

  # ---------------------------------------------------------------- clutter
  - {name: building_wall, class: wall, transform: {translation: [0, 11.8, 4.0]}, box: {size: [30, 0.4, 8.0]}}
  - {name: partition_wall, class: wall, transform: {translation: [-1.0, 1.0, 1.5]}, box: {size: [6.0, 0.3, 3.0]}}
  - {name: crate_1, class: crate, transform: {translation: [11.0, 7.0, 0.6]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_2, class: crate, transform: {translation: [12.4, 7.1, 0.6], yaw_deg: 8}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_3, class: crate, transform: {translation: [11.7, 7.0, 1.8]}, box: {size: [1.2, 1.2, 1.2]}}
  - {name: crate_4, class: crate, transform: {translation: [12.0, -9.5, 0.5]}, box: {size: [2.0, 1.2, 1.0]}}
  - {name: drum_1, class: drum, transform: {translation: [-12.5, 8.5, 0.45]}, cylinder: {radius: 0.3, height: 0.9}}
  - {name: drum_2, class: drum, transform: {translation: [-11.8, 8.6, 0.45]}, cylinder: {radius: 0.3, height: 0.9}}
  - {name: drum_3, class: drum, transform: {translation: [-12.2, 9.2, 0.45]}, cylinder: {radius: 0.3, height: 0.9}}
  - {name: dunnage_1, class: timber, transform: {translation: [-11.0, -1.5, 0.1]}, box: {size: [3.0, 0.2, 0.2]}}
  - {name: dunnage_2, class: timber, transform: {translation: [-11.0, -0.9, 0.1]}, box: {size: [3.0, 0.2, 0.2]}}
  - {name: light_pole_1, class: pole, transform: {translation: [-13.5, 1.0, 5.0]}, cylinder: {radius: 0.1, height: 10}}
  - {name: light_pole_2, class: pole, transform: {translation: [13.5, -2.0, 5.0]}, cylinder: {radius: 0.1, height: 10}}
