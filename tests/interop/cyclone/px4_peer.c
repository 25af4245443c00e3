/* swap_cyclone_px4_peer: a Cyclone DDS program in the place of PX4's Micro XRCE-DDS Agent, to
 * prove that swap_vehicle_px4 speaks PX4's wire: the topic names (rt/fmu/...), the type names
 * (px4_msgs::msg::dds_::<Name>_, from the bridge's own IDL with its modules renamed, as px4_msgs
 * declares them), the layouts and PX4's QoS (best effort; PX4's writers transient local).
 *
 *   swap_cyclone_px4_peer [--domain N] [--timeout S] --hash TOPIC=HASH...
 *
 * It plays a PX4 v1.16 autopilot that stands 2 m above its origin facing north, disarmed: it
 * publishes VehicleOdometry (50 Hz) and VehicleStatus (5 Hz), answers MessageFormatRequest with
 * the hashes given (--hash fmu/out/vehicle_odometry=0x3af07476 ...), and acks DO_SET_MODE and
 * ARM as PX4's commander does (addressed to the sender, nav_state and arming state changed). Once
 * the bridge's swap/vehicle/state shows the pose, it sends the bridge one path (swap's
 * PathCommand: 3 m east, facing east) and reads the bridge's stream.
 *
 * Checked (one JSON line per check, then a summary): the bridge's vehicle state is the pose in
 * swap's frame (ENU (0, 0, 2), yaw pi/2); OffboardControlMode streamed before DO_SET_MODE asked
 * for offboard (p1 1, p2 6), then ARM; every command addressed to system 1/1, from_external;
 * TrajectorySetpoints in NED: the reference moves east (y) from the vehicle, holds x and z, and
 * the yaw turns to east (pi/2 in NED). Exit 0 when all hold, 1 otherwise or at the timeout.
 */
#include <dds/dds.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "px4_v1_16.h"
#include "vehicle.h"

#define MAX_HASHES 16

typedef px4_msgs_msg_dds__VehicleOdometry_ Odometry;
typedef px4_msgs_msg_dds__VehicleStatus_ Status;
typedef px4_msgs_msg_dds__VehicleCommand_ Command;
typedef px4_msgs_msg_dds__VehicleCommandAck_ Ack;
typedef px4_msgs_msg_dds__OffboardControlMode_ OffboardMode;
typedef px4_msgs_msg_dds__TrajectorySetpoint_ Setpoint;
typedef px4_msgs_msg_dds__MessageFormatRequest_ FormatRequest;
typedef px4_msgs_msg_dds__MessageFormatResponse_ FormatResponse;

static struct {
  char topic[64];
  unsigned long hash;
} hashes[MAX_HASHES];
static int n_hashes = 0;
static int failures = 0;

static void result(const char *check, int ok, const char *detail) {
  printf("{\"check\":\"%s\",\"ok\":%s,\"detail\":\"%s\"}\n", check, ok ? "true" : "false", detail);
  fflush(stdout);
  failures += !ok;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* PX4's QoS: every endpoint best effort; PX4's writers (fmu/out) transient local. XCDR1, as the
 * Agent passes plain CDR through. */
static dds_qos_t *px4_qos(int px4_writer) {
  dds_qos_t *q = dds_create_qos();
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, xcdr1);
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q, px4_writer ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, px4_writer ? 1 : 8);
  return q;
}

static dds_entity_t endpoint(dds_entity_t p, const dds_topic_descriptor_t *type, const char *name, int writer,
                             dds_qos_t *q) {
  const dds_entity_t topic = dds_create_topic(p, type, name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "px4_peer: topic %s: %s\n", name, dds_strretcode(topic));
    exit(2);
  }
  const dds_entity_t e = writer ? dds_create_writer(p, topic, q, NULL) : dds_create_reader(p, topic, q, NULL);
  dds_delete_qos(q);
  if (e < 0) {
    fprintf(stderr, "px4_peer: endpoint %s: %s\n", name, dds_strretcode(e));
    exit(2);
  }
  return e;
}

static void answer_formats(dds_entity_t requests, dds_entity_t responses) {
  void *samples[1] = {NULL};
  FormatRequest buf;
  samples[0] = &buf;
  dds_sample_info_t info;
  while (dds_take(requests, samples, &info, 1, 1) > 0) {
    if (!info.valid_data) continue;
    FormatResponse r;
    memset(&r, 0, sizeof r);
    r.protocol_version = 1;
    memcpy(r.topic_name, buf.topic_name, sizeof r.topic_name);
    for (int i = 0; i < n_hashes; ++i)
      if (strncmp(hashes[i].topic, buf.topic_name, sizeof buf.topic_name) == 0) {
        r.success = true;
        r.message_hash = (uint32_t)hashes[i].hash;
      }
    dds_write(responses, &r);
  }
}

struct autopilot {
  int nav_state, armed;
  unsigned long modes_before_offboard, modes, setpoints, commands;
  int asked_offboard, asked_arm, addressing_ok;
  double max_east, max_abs_north_err, max_abs_down_err, last_yaw;
  int yaw_reached, setpoint_nan;
};

static void take_commands(dds_entity_t reader, dds_entity_t acks, struct autopilot *ap) {
  Command c;
  void *samples[1] = {&c};
  dds_sample_info_t info;
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    if (!info.valid_data) continue;
    ++ap->commands;
    ap->addressing_ok &= c.target_system == 1 && c.target_component == 1 && c.from_external;
    Ack a;
    memset(&a, 0, sizeof a);
    a.command = c.command;
    a.target_system = c.source_system;
    a.target_component = c.source_component;
    a.result = 3; /* UNSUPPORTED */
    if (c.command == 176 && c.param1 == 1 && c.param2 == 6) { /* DO_SET_MODE offboard */
      ap->asked_offboard = 1;
      ap->modes_before_offboard = ap->modes;
      ap->nav_state = 14;
      a.result = 0;
    } else if (c.command == 400 && c.param1 == 1) { /* ARM */
      ap->asked_arm = ap->asked_offboard;
      ap->armed = 1;
      a.result = 0;
    } else if (c.command == 1000) { /* the gimbal manager */
      a.result = 0;
    }
    dds_write(acks, &a);
  }
}

static void take_stream(dds_entity_t modes, dds_entity_t setpoints, struct autopilot *ap) {
  OffboardMode m;
  void *ms[1] = {&m};
  dds_sample_info_t info;
  while (dds_take(modes, ms, &info, 1, 1) > 0)
    if (info.valid_data && m.position) ++ap->modes;
  Setpoint s;
  void *ss[1] = {&s};
  while (dds_take(setpoints, ss, &info, 1, 1) > 0) {
    if (!info.valid_data || ap->nav_state != 14) continue;
    ++ap->setpoints;
    if (!isfinite(s.position[0]) || !isfinite(s.position[1]) || !isfinite(s.position[2]) || !isfinite(s.yaw)) {
      ap->setpoint_nan = 1;
      continue;
    }
    if (s.position[1] > ap->max_east) ap->max_east = s.position[1];
    if (fabs(s.position[0]) > ap->max_abs_north_err) ap->max_abs_north_err = fabs(s.position[0]);
    if (fabs(s.position[2] + 2.0) > ap->max_abs_down_err) ap->max_abs_down_err = fabs(s.position[2] + 2.0);
    ap->last_yaw = s.yaw;
    if (fabs(s.yaw - M_PI / 2) < 0.05) ap->yaw_reached = 1;
  }
}

static void publish_px4(dds_entity_t odometry, dds_entity_t status, const struct autopilot *ap, int with_status) {
  Odometry o;
  memset(&o, 0, sizeof o);
  o.pose_frame = 1; /* NED */
  o.velocity_frame = 1;
  o.position[2] = -2.0f; /* 2 m up */
  o.q[0] = 1.0f;         /* level, facing north */
  o.quality = 100;
  dds_write(odometry, &o);
  if (!with_status) return;
  Status s;
  memset(&s, 0, sizeof s);
  s.nav_state = (uint8_t)ap->nav_state;
  s.nav_state_user_intention = (uint8_t)ap->nav_state;
  s.arming_state = ap->armed ? 2 : 1;
  s.pre_flight_checks_pass = true;
  s.system_id = 1;
  s.component_id = 1;
  dds_write(status, &s);
}

/* The bridge's swap/vehicle/state: the peer's pose in swap's frame. */
static int state_seen(dds_entity_t reader, int *pose_ok) {
  swap_msgs_vehicle_VehicleState *samples[1] = {NULL};
  dds_sample_info_t info;
  int seen = 0;
  while (dds_take(reader, (void **)samples, &info, 1, 1) > 0) {
    if (!info.valid_data) continue;
    const swap_msgs_vehicle_VehicleState *v = samples[0];
    *pose_ok = fabs(v->pose.position.x) < 1e-3 && fabs(v->pose.position.y) < 1e-3 &&
               fabs(v->pose.position.z - 2.0) < 1e-3 && fabs(v->yaw - M_PI / 2) < 1e-3;
    seen = 1;
    dds_return_loan(reader, (void **)samples, 1);
  }
  return seen;
}

static void send_path(dds_entity_t writer) {
  swap_msgs_vehicle_Waypoint w = {.x = 3.0, .y = 0.0, .z = 2.0, .yaw = 0.0, .camera_pitch = 0.0};
  swap_msgs_vehicle_PathCommand c;
  memset(&c, 0, sizeof c);
  c.header.frame_id = "world";
  c.path_id = 7;
  c.mode = swap_msgs_vehicle_PATH_REPLACE;
  c.waypoints._buffer = &w;
  c.waypoints._length = c.waypoints._maximum = 1;
  dds_write(writer, &c);
}

int main(int argc, char **argv) {
  int domain = getenv("SWAP_DOMAIN_ID") ? atoi(getenv("SWAP_DOMAIN_ID")) : 0;
  double timeout = 60;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--domain") && i + 1 < argc) {
      domain = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--timeout") && i + 1 < argc) {
      timeout = atof(argv[++i]);
    } else if (!strcmp(argv[i], "--hash") && i + 1 < argc && n_hashes < MAX_HASHES) {
      const char *arg = argv[++i], *eq = strchr(arg, '=');
      if (!eq || eq - arg >= 63) return 2;
      memcpy(hashes[n_hashes].topic, arg, (size_t)(eq - arg));
      hashes[n_hashes].hash = strtoul(eq + 1, NULL, 0);
      ++n_hashes;
    } else {
      fprintf(stderr, "usage: swap_cyclone_px4_peer [--domain N] [--timeout S] --hash TOPIC=HASH...\n");
      return 2;
    }
  }
  const dds_entity_t p = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (p < 0) return 2;
  const dds_entity_t odometry =
      endpoint(p, &px4_msgs_msg_dds__VehicleOdometry__desc, "rt/fmu/out/vehicle_odometry", 1, px4_qos(1));
  const dds_entity_t status =
      endpoint(p, &px4_msgs_msg_dds__VehicleStatus__desc, "rt/fmu/out/vehicle_status_v1", 1, px4_qos(1));
  const dds_entity_t acks =
      endpoint(p, &px4_msgs_msg_dds__VehicleCommandAck__desc, "rt/fmu/out/vehicle_command_ack", 1, px4_qos(1));
  const dds_entity_t responses = endpoint(p, &px4_msgs_msg_dds__MessageFormatResponse__desc,
                                          "rt/fmu/out/message_format_response", 1, px4_qos(1));
  const dds_entity_t modes =
      endpoint(p, &px4_msgs_msg_dds__OffboardControlMode__desc, "rt/fmu/in/offboard_control_mode", 0, px4_qos(0));
  const dds_entity_t setpoints =
      endpoint(p, &px4_msgs_msg_dds__TrajectorySetpoint__desc, "rt/fmu/in/trajectory_setpoint", 0, px4_qos(0));
  const dds_entity_t commands =
      endpoint(p, &px4_msgs_msg_dds__VehicleCommand__desc, "rt/fmu/in/vehicle_command", 0, px4_qos(0));
  const dds_entity_t requests = endpoint(p, &px4_msgs_msg_dds__MessageFormatRequest__desc,
                                         "rt/fmu/in/message_format_request", 0, px4_qos(0));
  /* swap's side (config/dds/swap_profiles.xml): the path command reliable, the state best effort. */
  dds_qos_t *stream = dds_create_qos();
  dds_qset_reliability(stream, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(stream, DDS_HISTORY_KEEP_LAST, 32);
  const dds_entity_t paths = endpoint(p, &swap_msgs_vehicle_PathCommand_desc, "swap/vehicle/command", 1, stream);
  dds_qos_t *latest = dds_create_qos();
  dds_qset_reliability(latest, DDS_RELIABILITY_BEST_EFFORT, 0);
  const dds_entity_t states = endpoint(p, &swap_msgs_vehicle_VehicleState_desc, "swap/vehicle/state", 0, latest);

  struct autopilot ap = {.nav_state = 2, .addressing_ok = 1, .max_east = -1e9};
  int pose_ok = 0, state = 0, path_sent = 0;
  const double start = now_s();
  double path_at = 0;
  for (unsigned long tick = 0; now_s() - start < timeout; ++tick) {
    publish_px4(odometry, status, &ap, tick % 10 == 0);
    answer_formats(requests, responses);
    take_commands(commands, acks, &ap);
    take_stream(modes, setpoints, &ap);
    if (state_seen(states, &pose_ok)) state = 1;
    if (state && pose_ok && !path_sent) {
      send_path(paths);
      path_sent = 1;
      path_at = now_s();
    }
    if (path_sent && now_s() - path_at > 1.0 && !ap.setpoints) send_path(paths); /* a late match */
    if (ap.setpoints >= 60 && ap.yaw_reached) break;
    dds_sleepfor(DDS_MSECS(20));
  }
  char detail[200];
  result("vehicle_state_is_the_pose_in_swaps_frame", state && pose_ok, state ? "ENU (0, 0, 2), yaw pi/2" : "no state");
  snprintf(detail, sizeof detail, "%lu OffboardControlMode before DO_SET_MODE", ap.modes_before_offboard);
  result("stream_before_offboard", ap.asked_offboard && ap.modes_before_offboard >= 10, detail);
  result("armed_after_offboard", ap.asked_arm, ap.asked_arm ? "ARM after DO_SET_MODE(1, 6)" : "no ARM");
  result("commands_addressed_to_px4", ap.commands > 0 && ap.addressing_ok, "target 1/1, from_external");
  snprintf(detail, sizeof detail, "%lu setpoints; east up to %.2f m, north off %.3f m, down off %.3f m, yaw %.3f",
           ap.setpoints, ap.max_east, ap.max_abs_north_err, ap.max_abs_down_err, ap.last_yaw);
  result("setpoints_in_ned_towards_the_waypoint",
         ap.setpoints >= 60 && !ap.setpoint_nan && ap.max_east > 0.3 && ap.max_east < 1.5 &&
             ap.max_abs_north_err < 0.05 && ap.max_abs_down_err < 0.05 && ap.yaw_reached,
         detail);
  printf("{\"summary\":true,\"failures\":%d}\n", failures);
  dds_delete(p);
  return failures == 0 ? 0 : 1;
}
