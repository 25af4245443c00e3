#pragma once
// swapctl record / play: every topic of swap, as the CDR bytes of each sample with its arrival
// time, so a mission can be replayed into the ground tools (swap_ground, swapctl) and into tests.
//
// File format, version 1 (all integers little-endian):
//   header   "SWAPREC\n" (8 bytes), u32 version = 1, u32 topic count N,
//            N x { u16 length, topic name; u16 length, type name }   (the table of topics)
//   records  until the end: u64 nanoseconds since the recording began, u16 topic (index into the
//            table), u32 size, size bytes: the sample as Fast DDS serializes it (the 4-byte
//            encapsulation header, then XCDR1 of the @final type; INTEROP.md)
// A recording cut off mid-record (the recorder was killed) plays up to its last whole record.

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
/// Plays a recording into the domain; returns a process exit code (2: not a readable recording).
int play(dds::Participant& participant, const PlayOptions& options, const volatile std::sig_atomic_t& stop);

}  // namespace swap::recording
