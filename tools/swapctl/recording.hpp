#pragma once
// swapctl record / play / info: every topic of swap in an MCAP file (common/mcap), so a mission
// is replayed into the ground tools (swap_ground, swapctl) and into tests, and opened by MCAP's
// and Foxglove's own readers.
//
// One channel per topic, its DDS QoS in the channel's metadata; its schema is the type's IDL,
// flattened (`omgidl`, idl/swap_idl.py schemas), its messages the CDR bytes exactly as they came
// off the wire (`cdr`: the 4-byte encapsulation, then XCDR1 of the @final type; INTEROP.md).
// log_time is the recorder's reception time, publish_time the writer's source timestamp, both
// in nanoseconds since the Unix epoch. Beside the topics, the 3D scene swap_foxglove serves
// (/scene/meshes, /scene/paths, /scene/camera, /scene/map, /tf in Foxglove's schemas), drawn from
// the recorded samples, so that the file opened in Foxglove shows the mission in 3D. A recording cut off (the recorder was killed) plays up to
// its last whole chunk.

#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

#include "dds/participant.hpp"

namespace swap::recording {

struct RecordOptions {
  std::string path;
  double duration_s = 0;              ///< stop after this many seconds (0: until interrupted)
  bool until_done = false;            ///< stop once the mission status says done or aborted
  std::vector<std::string> exclude;   ///< topic names not recorded (e.g. swap/sensor/cloud: 1 MB per scan)
  std::string compression = "zstd";   ///< of the chunks: zstd, lz4 or none
  bool scene = true;                  ///< also the 3D scene (/scene/*, /tf), drawn from the recorded topics
};

struct PlayOptions {
  std::string path;
  double rate = 1.0;           ///< recorded seconds per wall second; 0 = as fast as the writers take them
  double discovery_s = 2.0;    ///< wait this long for readers before the first sample
  double linger_s = 0.0;       ///< stay this long after the last sample: latched topics (status,
                               ///< meshes, map snapshot) stay readable for tools started late
};

/// The topic names the recorder knows (every topic of common/dds/topics.hpp).
std::vector<std::string> topicNames();

/// Records until `stop` is set (or duration / until_done); returns a process exit code.
int record(dds::Participant& participant, const RecordOptions& options, const volatile std::sig_atomic_t& stop);
/// Plays a recording into the domain; returns a process exit code (2: not a readable recording,
/// or corrupt: what was before the corruption has been played).
int play(dds::Participant& participant, const PlayOptions& options, const volatile std::sig_atomic_t& stop);
/// Prints a recording's channels, message counts and duration (JSON with `json`); exit code.
int info(const std::string& path, bool json);

}  // namespace swap::recording
