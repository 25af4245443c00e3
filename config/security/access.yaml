# swap DDS-Security access table: the one place that says who may publish and who may
# subscribe each topic. tools/pki/swap_pki.py turns it into one signed permissions document per
# identity (allow rules for exactly the topics listed here, everything else denied) and into
# the governance document (every topic access-controlled and encrypted). See tools/pki/README.md.
#
# Who:  NAME        one identity (its certificate says CN=NAME, OU=ROLE, O=swap)
#       ROLE/*      every identity of that role, named below or not
#       everyone    every identity of every role
#
# After changing this file, re-issue the identities whose rights change (swap_pki.py issue --force).

# The names an identity of each role may take. A name listed under one role is reserved for it;
# `any` admits every other name (for ground: a read-only observer; for operator: a person).
roles:
  robot: [sim, vehicle_px4, mapping, planner, supervisor]
  ground: [meshing, ground, foxglove, any]
  operator: [any]

topics:
  swap/sim/clock:
    publish: [sim]
    # every process of a simulation follows the mission clock (the simulator reads its own too)
    subscribe: [everyone]
  swap/vehicle/state:             # the simulator's vehicle, or the PX4 bridge
    publish: [sim, vehicle_px4]
    subscribe: [supervisor, ground/*]
  swap/vehicle/command:
    publish: [supervisor]
    subscribe: [sim, vehicle_px4]
  swap/sensor/cloud:             # the full lidar clouds stay on the robot
    publish: [sim]
    subscribe: [mapping]
  swap/sensor/camera:
    publish: [sim, vehicle_px4]
    subscribe: [meshing, planner]
  swap/semantic/points:          # what crosses the link instead: the semantic points only
    publish: [mapping]
    subscribe: [meshing, supervisor]   # the supervisor: which semantics exist before their mesh
  swap/map/update:
    publish: [mapping]
    subscribe: [meshing, planner, sim, ground/*]
  swap/map/snapshot:
    publish: [mapping]
    subscribe: [meshing, planner, ground/*, operator/*]
  swap/semantic/mesh:
    publish: [meshing]
    subscribe: [planner, supervisor, ground/*, operator/*]
  swap/planner/request:
    publish: [supervisor]
    subscribe: [planner, sim]
  swap/planner/result:
    publish: [planner]
    subscribe: [supervisor, sim, ground/*]   # ground: the planned path in swap_ground's view
  swap/mission/command:
    publish: [operator/*]
    subscribe: [supervisor, vehicle_px4]   # the PX4 bridge: an operator's resume gives it control back
  swap/mission/status:
    publish: [supervisor]
    subscribe: [vehicle_px4, ground/*, operator/*]   # the PX4 bridge: land or hold at the mission's end
  swap/health:
    # only swap's services beat (the supervisor also checks that a heartbeat's service name is
    # its sender's own identity): an observer or operator cannot fake or erase one
    publish: [sim, vehicle_px4, mapping, planner, supervisor, meshing, ground, foxglove]
    # every service that beats also reads the others' (self-healing discovery, dds/peer_watch.hpp);
    # the simulator waits only for a live planner
    subscribe: [supervisor, sim, vehicle_px4, mapping, planner, meshing, ground, foxglove, ground/*, operator/*]
  swap/eval/metrics:
    publish: [sim]
    subscribe: [supervisor, ground/*, operator/*]
