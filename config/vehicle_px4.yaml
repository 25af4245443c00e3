# swap_vehicle_px4: swap's vehicle on a PX4 autopilot, through its offboard mode over PX4's own
# DDS interface (the Micro XRCE-DDS Agent). README "Fly a PX4 drone" walks through the bring-up.
px4_release: v1.16               # the flashed firmware's release: v1.15 | v1.16 (message layouts, topic names; --px4-release)
px4:
  domain_id: -1                  # PX4's DDS domain, its UXRCE_DDS_DOM_ID (PX4's default: 0); -1 = swap's (--px4-domain)
  namespace: ""                  # the Agent's topic namespace (uxrce_dds_client start -n NS), "" = none
  check_formats: true            # ask PX4 for its message format hashes; a firmware whose layouts differ is refused
  target_system: 1               # MAV_SYS_ID of the vehicle (0: any); PX4 drops commands for other systems unanswered
  target_component: 1            # MAV_COMP_ID of the autopilot (0: any)
  source_system: 1               # swap's MAVLink ids; PX4's acks are addressed to them
  source_component: 191          # MAV_COMP_ID_ONBOARD_COMPUTER (below 1000: not a mode executor)
stream_rate_hz: 20               # OffboardControlMode and TrajectorySetpoint, while swap has control
state_rate_hz: 20                # swap/vehicle/state
pre_stream_s: 1.0                # stream this long before asking PX4 for offboard
engage_timeout_s: 10             # offboard and armed within this, or the path fails with PX4's answer
odometry_timeout_s: 0.3          # no valid odometry this long: hold
status_timeout_s: 2.0            # no VehicleStatus this long: hold
on_mission_end: land             # land | return | hold, when the mission is done (an aborted one: hold) (--on-mission-end)
commands:
  ack_timeout_s: 0.5             # a VehicleCommand without an ack this long is sent again
  attempts: 3
  in_progress_s: 5.0             # an IN_PROGRESS ack waits this long
follower:                        # the setpoint stream along swap's paths
  speed_mps: 1.5                 # cruise (a path's max_speed caps it)
  max_speed_mps: 2.0             # never faster, whatever a path asks
  acceleration_mps2: 1.0
  yaw_rate_dps: 60
  acceptance_radius_m: 0.3       # a waypoint is reached this close
  yaw_tolerance_deg: 5           # the last waypoint's yaw, this close
  max_lead_m: 1.0                # the setpoint waits for a vehicle this far behind it
safety:
  max_speed_mps: 2.5             # independent limit on every setpoint (>= follower.max_speed_mps)
geofence:                        # independent limit: every setpoint and the vehicle stay inside
  bounds_world: ""               # the bounds of this world file (simulation; --bounds-world), else min/max
  min: [-50, -50, 0]             # [m] swap's world (PX4's local frame at start, ENU)
  max: [50, 50, 30]
  margin_m: 1.0                  # the fence is the bounds grown by this
camera:                          # the inspection camera, for swap/sensor/camera (as swap_sim's)
  horizontal_fov_deg: 120
  vertical_fov_deg: 90
  image_width_px: 2592
  image_height_px: 1496
  max_range_m: 7
  rate_hz: 5
  gimbal_pitch_range_deg: [-90, 30]
  gimbal_rate_dps: 120
