#pragma once
// MCAP files (https://mcap.dev/spec, version 0): the recording format of rosbag2, eProsima's
// DDS Record & Replay and Foxglove. Written here from the specification because Debian ships no
// MCAP library. The writer produces what indexed readers need: messages in (compressed) chunks,
// a message index per channel after each chunk, and a summary (schemas, channels, statistics,
// chunk indexes, summary offsets) whose CRC the footer carries. The reader streams the data
// section, so a file cut off mid-write plays up to its last whole chunk.

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swap::mcap {

/// A file that is not MCAP, is corrupt (a CRC mismatch, a record that does not parse) or cannot be
/// read or written. The message names the byte offset where it applies.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression { kNone, kZstd, kLz4 };
/// "" (none), "zstd" or "lz4", as MCAP names them; parseCompression also takes "none".
std::string compressionName(Compression c);
std::optional<Compression> parseCompression(const std::string& name);

using Metadata = std::map<std::string, std::string>;

struct Schema {
  uint16_t id = 0;
  std::string name, encoding;
  std::string data;
};

struct Channel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  Metadata metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;  ///< [ns] since the Unix epoch
  std::vector<uint8_t> data;
};

struct WriterOptions {
  Compression compression = Compression::kZstd;
  std::size_t chunk_size = 1u << 20;  ///< [bytes] of uncompressed records per chunk
  int zstd_level = 3;                 ///< zstd's own default
  std::string profile;                ///< "" : no ROS profile (swap's own IDL types)
  std::string library = "swap";
};

/// Appends to a new MCAP file; every method is safe to call from several threads.
class Writer {
 public:
  /// Creates (truncates) `path` and writes the header; Error if it cannot.
  Writer(const std::string& path, WriterOptions options);
  ~Writer();  ///< closes (errors are swallowed: call close() to see them)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t addChannel(const std::string& topic, uint16_t schema_id, const std::string& message_encoding,
                      const Metadata& metadata);
  void write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data, std::size_t size);
  /// Writes the last chunk, the data end, the summary and the footer. Idempotent.
  void close();

  struct Totals {
    uint64_t messages = 0, message_bytes = 0, chunks = 0, file_bytes = 0;
  };
  Totals totals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable std::mutex mutex_;
};

/// What the summary section says about a file (absent: the writer never closed it).
struct Summary {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  uint64_t message_count = 0, message_start_time = 0, message_end_time = 0;
  uint32_t chunk_count = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
  std::vector<std::string> compressions;  ///< of the chunks, each once
};

/// Streams the messages of a file in the order they were written, with their schemas and channels.
class Reader {
 public:
  /// Opens `path` and checks the magic and header; Error if it is not MCAP.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// The next message; false at the data section's end or where the file is cut off (truncated()).
  /// Error on a CRC mismatch or a record that does not parse: nothing after it is returned.
  bool next(Message& message);
  const std::map<uint16_t, Schema>& schemas() const;
  const std::map<uint16_t, Channel>& channels() const;
  /// Why the file ended before its data end record ("" if it did not), e.g. "cut off in a chunk at byte 123".
  const std::string& truncated() const;
  /// The summary, read from the footer (nullopt if the file has none or was cut off).
  std::optional<Summary> summary();
  std::string profile() const;
  std::string library() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swap::mcap
