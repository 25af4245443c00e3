/* swap_cyclone_cloud_feeder: a third-party driver (Cyclone DDS, not swap's code) that feeds a
 * recorded scan to swap_mapping on swap/sensor/cloud, as INTEROP.md "Feeding swap your own
 * sensor" says a real driver and segmenter must (security off).
 *
 *   swap_cyclone_cloud_feeder --file SCAN.xyz [--scans N] [--rate HZ] [--sensor X,Y,Z]
 *                             [--max-range M] [--domain N] [--timeout S]
 *
 * SCAN.xyz: one point per line, "x y z" or "x y z label" in the world frame (label: the
 * semantic id, 0 = none); '#' starts a comment line. Each of the N scans (default 5) is the file,
 * stamped with the wall clock at sending (CLOCK_REALTIME, swap's wall clock), from the sensor
 * position --sensor (default 0,0,1, level orientation), at --rate scans per second (default 2),
 * once swap_mapping's reader has matched (within --timeout, default 30 s). Prints one JSON line
 * per scan and a summary; exit 0 when all were written, 1 otherwise, 2 on a usage error.
 */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sensor.h"

#define MAX_POINTS 262144

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static unsigned long long wall_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (unsigned long long)t.tv_sec * 1000000000ull + (unsigned long long)t.tv_nsec;
}

static void usage(void) {
  fprintf(stderr, "usage: swap_cyclone_cloud_feeder --file SCAN.xyz [--scans N] [--rate HZ] [--sensor X,Y,Z] "
                  "[--max-range M] [--domain N] [--timeout S]\n");
}

/* Reads "x y z [label]" lines; returns the point count, -1 on an unreadable or malformed file. */
static int read_scan(const char *path, float *xyz, uint16_t *labels) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[256];
  int n = 0;
  while (fgets(line, sizeof(line), f)) {
    if (line[0] == '#' || line[0] == '\n') continue;
    float x, y, z;
    unsigned label = 0;
    const int got = sscanf(line, "%f %f %f %u", &x, &y, &z, &label);
    if (got < 3 || n >= MAX_POINTS || label > 65535) {
      fclose(f);
      return -1;
    }
    xyz[3 * n] = x, xyz[3 * n + 1] = y, xyz[3 * n + 2] = z;
    labels[n++] = (uint16_t)label;
  }
  fclose(f);
  return n;
}

int main(int argc, char **argv) {
  const char *file = NULL, *env_domain = getenv("SWAP_DOMAIN_ID");
  int domain = env_domain ? atoi(env_domain) : 0, scans = 5;
  double rate = 2, timeout_s = 30, max_range = 50, sensor[3] = {0, 0, 1};
  for (int i = 1; i < argc; i += 2) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!v) return usage(), 2;
    if (strcmp(a, "--file") == 0) file = v;
    else if (strcmp(a, "--scans") == 0) scans = atoi(v);
    else if (strcmp(a, "--rate") == 0) rate = atof(v);
    else if (strcmp(a, "--timeout") == 0) timeout_s = atof(v);
    else if (strcmp(a, "--max-range") == 0) max_range = atof(v);
    else if (strcmp(a, "--domain") == 0) domain = atoi(v);
    else if (strcmp(a, "--sensor") == 0) {
      if (sscanf(v, "%lf,%lf,%lf", &sensor[0], &sensor[1], &sensor[2]) != 3) return usage(), 2;
    } else
      return usage(), 2;
  }
  if (!file || scans < 1 || rate <= 0 || max_range <= 0 || domain < 0 || domain > 232) return usage(), 2;
  float *xyz = malloc(sizeof(float) * 3 * MAX_POINTS);
  uint16_t *labels = malloc(sizeof(uint16_t) * MAX_POINTS);
  uint8_t *flags = calloc(MAX_POINTS, 1);
  const int n = xyz && labels && flags ? read_scan(file, xyz, labels) : -1;
  if (n <= 0) {
    fprintf(stderr, "swap_cyclone_cloud_feeder: %s: no points, unreadable or not \"x y z [label]\" lines\n", file);
    return 2;
  }

  dds_qos_t *pq = dds_create_qos();
  dds_qset_entity_name(pq, "swap_cyclone_cloud_feeder");
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, pq, NULL);
  dds_delete_qos(pq);
  const dds_entity_t topic =
      participant < 0 ? participant
                      : dds_create_topic(participant, &swap_msgs_sensor_SegmentedCloud_desc, "swap/sensor/cloud", NULL, NULL);
  /* reliable_queue_writer of config/dds/swap_profiles.xml: reliable, KEEP_ALL, plain CDR (XCDR1). */
  dds_qos_t *wq = dds_create_qos();
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(wq, 1, xcdr1);
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_SECS(5));
  dds_qset_durability(wq, DDS_DURABILITY_VOLATILE);
  dds_qset_history(wq, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t writer = topic < 0 ? topic : dds_create_writer(participant, topic, wq, NULL);
  dds_delete_qos(wq);
  if (writer < 0) {
    fprintf(stderr, "swap_cyclone_cloud_feeder: cannot create the writer on domain %d: %s\n", domain,
            dds_strretcode(writer));
    return 1;
  }
  const double deadline = now_s() + timeout_s;
  dds_publication_matched_status_t matched = {0};
  while (matched.current_count == 0 && now_s() < deadline) {
    dds_get_publication_matched_status(writer, &matched);
    if (matched.current_count == 0) dds_sleepfor(DDS_MSECS(50));
  }
  if (matched.current_count == 0) {
    fprintf(stderr, "swap_cyclone_cloud_feeder: no reader of swap/sensor/cloud within %.0f s\n", timeout_s);
    dds_delete(participant);
    return 1;
  }

  swap_msgs_sensor_SegmentedCloud c;
  memset(&c, 0, sizeof(c));
  c.header.frame_id = "world";
  c.sensor_pose.position.x = sensor[0], c.sensor_pose.position.y = sensor[1], c.sensor_pose.position.z = sensor[2];
  c.sensor_pose.orientation.w = 1.0;
  c.max_range = (float)max_range;
  c.xyz._buffer = xyz, c.xyz._length = c.xyz._maximum = (uint32_t)(3 * n);
  c.semantic._buffer = labels, c.semantic._length = c.semantic._maximum = (uint32_t)n;
  c.flags._buffer = flags, c.flags._length = c.flags._maximum = (uint32_t)n;
  int written = 0;
  for (int k = 1; k <= scans; ++k) {
    c.header.seq = (uint64_t)k;
    c.header.stamp_ns = wall_ns();
    const dds_return_t rc = dds_write(writer, &c);
    if (rc == DDS_RETCODE_OK) ++written;
    printf("{\"kind\":\"scan\",\"seq\":%d,\"points\":%d,\"written\":%s}\n", k, n, rc == DDS_RETCODE_OK ? "true" : "false");
    fflush(stdout);
    dds_sleepfor(DDS_SECS(1) / rate);
  }
  dds_sleepfor(DDS_SECS(1));  /* the last scan acknowledged before the participant goes */
  printf("{\"kind\":\"summary\",\"scans\":%d,\"written\":%d,\"points\":%d}\n", scans, written, n);
  dds_delete(participant);
  return written == scans ? 0 : 1;
}
