#include "mcap/mcap.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <fstream>
#include <set>

namespace swap::mcap {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr std::size_t kRecordHead = 9;         // opcode u8, content length u64
constexpr std::size_t kFooterRecord = 9 + 20;  // summary_start, summary_offset_start, summary_crc
// Larger than any chunk this writer makes (a chunk holds at least one sample; dds/bounds.hpp caps
// a map snapshot at 512 MiB), small enough that a hostile length cannot exhaust memory.
constexpr uint64_t kMaxChunkBytes = 1ull << 30;

uint32_t crc32Of(uint32_t crc, const uint8_t* data, std::size_t n) {
  while (n > 0) {  // zlib takes uInt lengths
    const auto step = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = static_cast<uint32_t>(::crc32(crc, data, step));
    data += step;
    n -= step;
  }
  return crc;
}

/// Little-endian serialization of MCAP's primitives (every host swap builds for is little-endian).
struct Bytes {
  std::vector<uint8_t> b;
  template <class T>
  void put(T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof v);
  }
  void str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const void* data, std::size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    b.insert(b.end(), p, p + n);
  }
  void stringMap(const Metadata& m) {
    Bytes body;
    for (const auto& [k, v] : m) body.str(k), body.str(v);
    put<uint32_t>(static_cast<uint32_t>(body.b.size()));
    raw(body.b.data(), body.b.size());
  }
  void countMap(const std::map<uint16_t, uint64_t>& m) {
    put<uint32_t>(static_cast<uint32_t>(m.size() * 10));
    for (const auto& [k, v] : m) put<uint16_t>(k), put<uint64_t>(v);
  }
};

Bytes record(uint8_t op, const Bytes& content) {
  Bytes r;
  r.put<uint8_t>(op);
  r.put<uint64_t>(content.b.size());
  r.raw(content.b.data(), content.b.size());
  return r;
}

Bytes schemaContent(const Schema& s) {
  Bytes c;
  c.put<uint16_t>(s.id);
  c.str(s.name);
  c.str(s.encoding);
  c.str(s.data);  // bytes: u32 length, then the text
  return c;
}

Bytes channelContent(const Channel& ch) {
  Bytes c;
  c.put<uint16_t>(ch.id);
  c.put<uint16_t>(ch.schema_id);
  c.str(ch.topic);
  c.str(ch.message_encoding);
  c.stringMap(ch.metadata);
  return c;
}

/// Reads MCAP's primitives from a byte range; every error names the file offset.
class Cursor {
 public:
  Cursor(const uint8_t* data, std::size_t size, uint64_t file_offset, const char* what)
      : p_(data), n_(size), base_(file_offset), what_(what) {}
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, p_ + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string str() {
    const auto n = get<uint32_t>();
    need(n);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), n);
    pos_ += n;
    return s;
  }
  Metadata stringMap() {
    Cursor body = sub(get<uint32_t>());
    Metadata m;
    while (!body.done()) {
      std::string k = body.str();
      m[k] = body.str();
    }
    return m;
  }
  std::map<uint16_t, uint64_t> countMap() {
    Cursor body = sub(get<uint32_t>());
    std::map<uint16_t, uint64_t> m;
    while (!body.done()) {
      const auto k = body.get<uint16_t>();
      m[k] = body.get<uint64_t>();
    }
    return m;
  }
  Cursor sub(uint64_t n) {
    need(n);
    Cursor c(p_ + pos_, n, base_ + pos_, what_);
    pos_ += n;
    return c;
  }
  const uint8_t* here() const { return p_ + pos_; }
  std::size_t left() const { return n_ - pos_; }
  bool done() const { return pos_ == n_; }
  uint64_t offset() const { return base_ + pos_; }

 private:
  void need(uint64_t k) const {
    if (k > n_ - pos_)
      throw Error(std::string(what_) + " at byte " + std::to_string(base_) + ": a field runs past its end (byte " +
                  std::to_string(base_ + pos_) + ")");
  }
  const uint8_t* p_;
  std::size_t n_, pos_ = 0;
  uint64_t base_;
  const char* what_;
};

Schema parseSchema(Cursor c) {
  Schema s;
  s.id = c.get<uint16_t>();
  s.name = c.str();
  s.encoding = c.str();
  s.data = c.str();
  if (s.id == 0) throw Error("schema at byte " + std::to_string(c.offset()) + ": id 0 is reserved");
  return s;
}

Channel parseChannel(Cursor c) {
  Channel ch;
  ch.id = c.get<uint16_t>();
  ch.schema_id = c.get<uint16_t>();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  ch.metadata = c.stringMap();
  return ch;
}

Message parseMessage(Cursor c) {
  Message m;
  m.channel_id = c.get<uint16_t>();
  m.sequence = c.get<uint32_t>();
  m.log_time = c.get<uint64_t>();
  m.publish_time = c.get<uint64_t>();
  m.data.assign(c.here(), c.here() + c.left());
  return m;
}

std::vector<uint8_t> compress(Compression how, int level, const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out;
  if (how == Compression::kZstd) {
    out.resize(ZSTD_compressBound(in.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), level);
    if (ZSTD_isError(n)) throw Error(std::string("zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (how == Compression::kLz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = in.size();
    out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
    if (LZ4F_isError(n)) throw Error(std::string("lz4: ") + LZ4F_getErrorName(n));
    out.resize(n);
  } else {
    out = in;
  }
  return out;
}

void decompress(const std::string& how, const uint8_t* in, std::size_t n, std::vector<uint8_t>& out, uint64_t at) {
  const std::string where = "chunk at byte " + std::to_string(at) + ": ";
  if (how.empty()) {
    if (n != out.size()) throw Error(where + "uncompressed records of " + std::to_string(n) + " bytes, header says " +
                                     std::to_string(out.size()));
    std::memcpy(out.data(), in, n);
  } else if (how == "zstd") {
    const std::size_t got = ZSTD_decompress(out.data(), out.size(), in, n);
    if (ZSTD_isError(got)) throw Error(where + "zstd: " + ZSTD_getErrorName(got));
    if (got != out.size()) throw Error(where + "zstd gave " + std::to_string(got) + " bytes, header says " +
                                       std::to_string(out.size()));
  } else if (how == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw Error(where + "lz4: no context");
    std::size_t dst = out.size(), src = n;
    const std::size_t r = LZ4F_decompress(ctx, out.data(), &dst, in, &src, nullptr);
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(r)) throw Error(where + "lz4: " + LZ4F_getErrorName(r));
    if (dst != out.size() || src != n || r != 0)
      throw Error(where + "lz4 gave " + std::to_string(dst) + " bytes, header says " + std::to_string(out.size()));
  } else {
    throw Error(where + "unsupported compression '" + how + "'");
  }
}

}  // namespace

std::string compressionName(Compression c) {
  return c == Compression::kZstd ? "zstd" : c == Compression::kLz4 ? "lz4" : "";
}

std::optional<Compression> parseCompression(const std::string& name) {
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  if (name.empty() || name == "none") return Compression::kNone;
  return std::nullopt;
}

// ------------------------------------------------------------------------------------------ writer

struct Writer::Impl {
  struct ChunkIndex {
    uint64_t start = 0, end = 0, offset = 0, length = 0;
    std::map<uint16_t, uint64_t> index_offsets;
    uint64_t index_length = 0, compressed = 0, uncompressed = 0;
  };

  WriterOptions options;
  std::FILE* file = nullptr;
  std::string path;
  uint64_t offset = 0;
  uint32_t crc = 0;  // of everything written since the last reset (data section, then summary)
  bool closed = false;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::map<uint16_t, uint32_t> sequences;
  std::map<uint16_t, uint64_t> channel_counts;
  // The open chunk: its records, their times and per-channel (log time, offset) index.
  std::vector<uint8_t> chunk;
  uint64_t chunk_start = UINT64_MAX, chunk_end = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index;
  std::vector<ChunkIndex> chunk_indexes;
  uint64_t message_start = UINT64_MAX, message_end = 0;
  Totals totals;

  void out(const uint8_t* data, std::size_t n) {
    if (std::fwrite(data, 1, n, file) != n)
      throw Error(path + ": write failed at byte " + std::to_string(offset) + ": " + std::strerror(errno));
    crc = crc32Of(crc, data, n);
    offset += n;
  }
  void out(const Bytes& bytes) { out(bytes.b.data(), bytes.b.size()); }

  void flushChunk() {
    if (chunk.empty()) return;
    // The records go out as they are (no compression) or compressed, without further copies.
    std::vector<uint8_t> compressed;
    if (options.compression != Compression::kNone) compressed = compress(options.compression, options.zstd_level, chunk);
    const std::vector<uint8_t>& packed = options.compression == Compression::kNone ? chunk : compressed;
    const std::string how = compressionName(options.compression);
    Bytes head;
    head.put<uint8_t>(kChunk);
    head.put<uint64_t>(8 + 8 + 8 + 4 + 4 + how.size() + 8 + packed.size());
    head.put<uint64_t>(chunk_start);
    head.put<uint64_t>(chunk_end);
    head.put<uint64_t>(chunk.size());
    head.put<uint32_t>(crc32Of(0, chunk.data(), chunk.size()));
    head.str(how);
    head.put<uint64_t>(packed.size());
    ChunkIndex ix{chunk_start, chunk_end, offset, head.b.size() + packed.size(), {}, 0, packed.size(), chunk.size()};
    out(head);
    out(packed.data(), packed.size());
    const uint64_t indexes_start = offset;
    for (const auto& [channel, entries] : chunk_index) {
      Bytes m;
      m.put<uint16_t>(channel);
      m.put<uint32_t>(static_cast<uint32_t>(entries.size() * 16));
      for (const auto& [t, at] : entries) m.put<uint64_t>(t), m.put<uint64_t>(at);
      ix.index_offsets[channel] = offset;
      out(record(kMessageIndex, m));
    }
    ix.index_length = offset - indexes_start;
    chunk_indexes.push_back(std::move(ix));
    chunk.clear();
    chunk_index.clear();
    chunk_start = UINT64_MAX;
    chunk_end = 0;
    ++totals.chunks;
  }

  // The summary: copies of schemas and channels, statistics and the chunk indexes, each group
  // found by a summary offset; the footer's CRC covers it all up to its own CRC field.
  void writeSummaryAndFooter() {
    const uint64_t summary_start = offset;
    crc = 0;
    std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
    const auto group = [&](uint8_t op, auto&& write_records) {
      const uint64_t start = offset;
      write_records();
      if (offset > start) groups.emplace_back(op, start, offset - start);
    };
    group(kSchema, [&] {
      for (const auto& [id, s] : schemas) out(record(kSchema, schemaContent(s)));
    });
    group(kChannel, [&] {
      for (const auto& [id, ch] : channels) out(record(kChannel, channelContent(ch)));
    });
    group(kStatistics, [&] {
      Bytes s;
      s.put<uint64_t>(totals.messages);
      s.put<uint16_t>(static_cast<uint16_t>(schemas.size()));
      s.put<uint32_t>(static_cast<uint32_t>(channels.size()));
      s.put<uint32_t>(0);  // attachments
      s.put<uint32_t>(0);  // metadata
      s.put<uint32_t>(static_cast<uint32_t>(chunk_indexes.size()));
      s.put<uint64_t>(totals.messages ? message_start : 0);
      s.put<uint64_t>(totals.messages ? message_end : 0);
      s.countMap(channel_counts);
      out(record(kStatistics, s));
    });
    group(kChunkIndex, [&] {
      for (const auto& ix : chunk_indexes) {
        Bytes c;
        c.put<uint64_t>(ix.start);
        c.put<uint64_t>(ix.end);
        c.put<uint64_t>(ix.offset);
        c.put<uint64_t>(ix.length);
        c.countMap(ix.index_offsets);
        c.put<uint64_t>(ix.index_length);
        c.str(compressionName(options.compression));
        c.put<uint64_t>(ix.compressed);
        c.put<uint64_t>(ix.uncompressed);
        out(record(kChunkIndex, c));
      }
    });
    const uint64_t summary_offset_start = offset;
    for (const auto& [op, start, length] : groups) {
      Bytes o;
      o.put<uint8_t>(op);
      o.put<uint64_t>(start);
      o.put<uint64_t>(length);
      out(record(kSummaryOffset, o));
    }
    Bytes footer;
    footer.put<uint8_t>(kFooter);
    footer.put<uint64_t>(20);
    footer.put<uint64_t>(summary_start);
    footer.put<uint64_t>(summary_offset_start);
    out(footer);
    Bytes tail;
    tail.put<uint32_t>(crc);
    tail.raw(kMagic, sizeof kMagic);
    out(tail);
  }
};

Writer::Writer(const std::string& path, WriterOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->path = path;
  impl_->file = std::fopen(path.c_str(), "wb");
  if (!impl_->file) throw Error(path + ": cannot write: " + std::strerror(errno));
  Bytes magic;
  magic.raw(kMagic, sizeof kMagic);
  impl_->out(magic);
  Bytes header;
  header.str(impl_->options.profile);
  header.str(impl_->options.library);
  impl_->out(record(kHeader, header));
}

Writer::~Writer() {
  try {
    close();
  } catch (const Error&) {  // the caller that cares calls close() itself
  }
}

uint16_t Writer::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto id = static_cast<uint16_t>(impl_->schemas.size() + 1);
  Schema s{id, name, encoding, data};
  // Outside the chunks, at once: a streaming reader meets it before any message that uses it.
  impl_->out(record(kSchema, schemaContent(s)));
  impl_->schemas[id] = std::move(s);
  return id;
}

uint16_t Writer::addChannel(const std::string& topic, uint16_t schema_id, const std::string& message_encoding,
                            const Metadata& metadata) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (schema_id != 0 && !impl_->schemas.count(schema_id))
    throw Error("channel " + topic + ": no schema " + std::to_string(schema_id));
  const auto id = static_cast<uint16_t>(impl_->channels.size() + 1);
  Channel ch{id, schema_id, topic, message_encoding, metadata};
  impl_->out(record(kChannel, channelContent(ch)));
  impl_->channels[id] = std::move(ch);
  return id;
}

void Writer::write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const uint8_t* data,
                   std::size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& w = *impl_;
  if (w.closed) throw Error(w.path + ": write after close");
  if (!w.channels.count(channel_id)) throw Error("write to unknown channel " + std::to_string(channel_id));
  Bytes m;
  m.put<uint8_t>(kMessage);
  m.put<uint64_t>(2 + 4 + 8 + 8 + size);
  m.put<uint16_t>(channel_id);
  m.put<uint32_t>(++w.sequences[channel_id]);
  m.put<uint64_t>(log_time);
  m.put<uint64_t>(publish_time);
  w.chunk_index[channel_id].emplace_back(log_time, w.chunk.size());
  w.chunk.insert(w.chunk.end(), m.b.begin(), m.b.end());
  w.chunk.insert(w.chunk.end(), data, data + size);
  w.chunk_start = std::min(w.chunk_start, log_time);
  w.chunk_end = std::max(w.chunk_end, log_time);
  w.message_start = std::min(w.message_start, log_time);
  w.message_end = std::max(w.message_end, log_time);
  ++w.channel_counts[channel_id];
  ++w.totals.messages;
  w.totals.message_bytes += size;
  if (w.chunk.size() >= w.options.chunk_size) w.flushChunk();
}

void Writer::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  auto& w = *impl_;
  if (w.closed) return;
  w.closed = true;
  w.flushChunk();
  Bytes end;
  end.put<uint32_t>(w.crc);  // every byte before this record, the magic included
  w.out(record(kDataEnd, end));
  w.writeSummaryAndFooter();
  w.totals.file_bytes = w.offset;
  const bool ok = std::fflush(w.file) == 0;
  const bool closed_ok = std::fclose(w.file) == 0;
  w.file = nullptr;
  if (!ok || !closed_ok) throw Error(w.path + ": closing failed: " + std::strerror(errno));
}

Writer::Totals Writer::totals() const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto t = impl_->totals;
  t.file_bytes = impl_->offset;
  return t;
}

// ------------------------------------------------------------------------------------------ reader

struct Reader::Impl {
  std::string path;
  std::ifstream in;
  uint64_t size = 0, offset = 0;
  uint32_t crc = 0;  // of every byte read so far (the data section's CRC)
  std::string profile, library, truncated;
  bool ended = false;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::deque<Message> pending;  // of the chunk read last

  /// Reads n bytes at the current offset; false (and nothing consumed) if the file ends first.
  bool read(std::vector<uint8_t>& buf, uint64_t n) {
    if (n > size - offset) return false;
    buf.resize(n);
    if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(n)))
      throw Error(path + ": read failed at byte " + std::to_string(offset));
    crc = crc32Of(crc, buf.data(), n);
    offset += n;
    return true;
  }

  void addChannel(Channel ch, uint64_t at) {
    if (ch.schema_id != 0 && !schemas.count(ch.schema_id))
      throw Error("channel at byte " + std::to_string(at) + ": schema " + std::to_string(ch.schema_id) +
                  " not defined before it");
    channels[ch.id] = std::move(ch);
  }

  Message checked(Message m, uint64_t at) {
    if (!channels.count(m.channel_id))
      throw Error("message at byte " + std::to_string(at) + ": channel " + std::to_string(m.channel_id) +
                  " not defined before it");
    return m;
  }

  void readChunk(const std::vector<uint8_t>& content, uint64_t at) {
    Cursor c(content.data(), content.size(), at + kRecordHead, "chunk");
    c.get<uint64_t>();  // start time
    c.get<uint64_t>();  // end time
    const auto uncompressed = c.get<uint64_t>();
    const auto stored_crc = c.get<uint32_t>();
    const std::string compression = c.str();
    const auto records_size = c.get<uint64_t>();
    Cursor packed = c.sub(records_size);
    if (uncompressed > kMaxChunkBytes)
      throw Error("chunk at byte " + std::to_string(at) + ": " + std::to_string(uncompressed) +
                  " bytes uncompressed, more than this reader takes (" + std::to_string(kMaxChunkBytes) + ")");
    std::vector<uint8_t> records(uncompressed);
    decompress(compression, packed.here(), packed.left(), records, at);
    const uint32_t computed = crc32Of(0, records.data(), records.size());
    if (stored_crc != 0 && stored_crc != computed)
      throw Error("chunk at byte " + std::to_string(at) + ": CRC mismatch (stored " + std::to_string(stored_crc) +
                  ", computed " + std::to_string(computed) + "): the file is corrupt");
    Cursor r(records.data(), records.size(), 0, "record in chunk");
    while (!r.done()) {
      const auto op = r.get<uint8_t>();
      Cursor body = r.sub(r.get<uint64_t>());
      if (op == kSchema) {
        Schema s = parseSchema(body);
        schemas[s.id] = std::move(s);
      } else if (op == kChannel) {
        addChannel(parseChannel(body), at);
      } else if (op == kMessage) {
        pending.push_back(checked(parseMessage(body), at));
      } else if (op < 0x80) {
        throw Error("chunk at byte " + std::to_string(at) + ": record opcode " + std::to_string(op) +
                    " is not allowed in a chunk");
      }
    }
  }
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  auto& r = *impl_;
  r.path = path;
  r.in.open(path, std::ios::binary);
  if (!r.in) throw Error(path + ": cannot read");
  r.in.seekg(0, std::ios::end);
  r.size = static_cast<uint64_t>(r.in.tellg());
  r.in.seekg(0);
  std::vector<uint8_t> buf;
  if (!r.read(buf, sizeof kMagic) || std::memcmp(buf.data(), kMagic, sizeof kMagic) != 0)
    throw Error(path + ": not an MCAP file (no MCAP0 magic)");
  if (!r.read(buf, kRecordHead) || buf[0] != kHeader) throw Error(path + ": not an MCAP file (no header record)");
  uint64_t n;
  std::memcpy(&n, buf.data() + 1, 8);
  if (!r.read(buf, n)) throw Error(path + ": cut off in its header");
  Cursor c(buf.data(), buf.size(), sizeof kMagic + kRecordHead, "header");
  r.profile = c.str();
  r.library = c.str();
}

Reader::~Reader() = default;

bool Reader::next(Message& message) {
  auto& r = *impl_;
  std::vector<uint8_t> head, content;
  while (r.pending.empty()) {
    if (r.ended || !r.truncated.empty()) return false;
    const uint64_t at = r.offset;
    const uint32_t crc_before = r.crc;
    if (!r.read(head, kRecordHead)) {
      r.truncated = "cut off at byte " + std::to_string(at);
      return false;
    }
    const uint8_t op = head[0];
    uint64_t n;
    std::memcpy(&n, head.data() + 1, 8);
    if (!r.read(content, n)) {
      r.truncated = "cut off in a record (opcode " + std::to_string(op) + ") at byte " + std::to_string(at);
      return false;
    }
    if (op == kDataEnd || op == kFooter) {  // a file without a data end record ends at its footer
      r.ended = true;
      uint32_t stored = 0;
      if (op == kDataEnd) stored = Cursor(content.data(), n, at, "data end").get<uint32_t>();
      if (stored != 0 && stored != crc_before)
        throw Error("data section CRC mismatch (stored " + std::to_string(stored) + ", computed " +
                    std::to_string(crc_before) + "): the file is corrupt");
      return false;
    }
    if (op == kSchema) {
      Schema s = parseSchema(Cursor(content.data(), n, at, "schema"));
      r.schemas[s.id] = std::move(s);
    } else if (op == kChannel) {
      r.addChannel(parseChannel(Cursor(content.data(), n, at, "channel")), at);
    } else if (op == kMessage) {
      r.pending.push_back(r.checked(parseMessage(Cursor(content.data(), n, at, "message")), at));
    } else if (op == kChunk) {
      r.readChunk(content, at);
    } else if (op == 0) {
      throw Error("record at byte " + std::to_string(at) + ": opcode 0 is invalid");
    }  // message indexes, attachments, metadata and private records: not needed to play
  }
  message = std::move(r.pending.front());
  r.pending.pop_front();
  return true;
}

const std::map<uint16_t, Schema>& Reader::schemas() const { return impl_->schemas; }
const std::map<uint16_t, Channel>& Reader::channels() const { return impl_->channels; }
const std::string& Reader::truncated() const { return impl_->truncated; }
std::string Reader::profile() const { return impl_->profile; }
std::string Reader::library() const { return impl_->library; }

std::optional<Summary> Reader::summary() {
  const auto& r = *impl_;
  if (r.size < sizeof kMagic * 2 + kFooterRecord) return std::nullopt;
  std::ifstream in(r.path, std::ios::binary);
  const uint64_t footer_at = r.size - sizeof kMagic - kFooterRecord;
  std::vector<uint8_t> tail(kFooterRecord + sizeof kMagic);
  in.seekg(static_cast<std::streamoff>(footer_at));
  if (!in.read(reinterpret_cast<char*>(tail.data()), static_cast<std::streamsize>(tail.size()))) return std::nullopt;
  if (std::memcmp(tail.data() + kFooterRecord, kMagic, sizeof kMagic) != 0 || tail[0] != kFooter) return std::nullopt;
  Cursor f(tail.data() + kRecordHead, 20, footer_at + kRecordHead, "footer");
  const auto summary_start = f.get<uint64_t>();
  const auto offsets_start = f.get<uint64_t>();
  const auto stored_crc = f.get<uint32_t>();
  if (summary_start == 0) return std::nullopt;
  if (summary_start > footer_at || (offsets_start != 0 && (offsets_start < summary_start || offsets_start > footer_at)))
    throw Error(r.path + ": footer points outside the file (summary at byte " + std::to_string(summary_start) + ")");
  std::vector<uint8_t> bytes(footer_at - summary_start);
  in.seekg(static_cast<std::streamoff>(summary_start));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    throw Error(r.path + ": cannot read the summary");
  const uint32_t computed = crc32Of(crc32Of(0, bytes.data(), bytes.size()), tail.data(), kRecordHead + 16);
  if (stored_crc != 0 && stored_crc != computed)
    throw Error(r.path + ": summary CRC mismatch (stored " + std::to_string(stored_crc) + ", computed " +
                std::to_string(computed) + "): the file is corrupt");
  Summary s;
  std::set<std::string> compressions;
  Cursor c(bytes.data(), (offsets_start ? offsets_start : footer_at) - summary_start, summary_start, "summary");
  while (!c.done()) {
    const uint64_t at = c.offset();
    const auto op = c.get<uint8_t>();
    Cursor body = c.sub(c.get<uint64_t>());
    if (op == kSchema) {
      Schema sc = parseSchema(body);
      s.schemas[sc.id] = std::move(sc);
    } else if (op == kChannel) {
      Channel ch = parseChannel(body);
      s.channels[ch.id] = std::move(ch);
    } else if (op == kStatistics) {
      s.message_count = body.get<uint64_t>();
      body.get<uint16_t>(), body.get<uint32_t>(), body.get<uint32_t>(), body.get<uint32_t>();
      s.chunk_count = body.get<uint32_t>();
      s.message_start_time = body.get<uint64_t>();
      s.message_end_time = body.get<uint64_t>();
      s.channel_message_counts = body.countMap();
    } else if (op == kChunkIndex) {
      for (int i = 0; i < 4; ++i) body.get<uint64_t>();
      body.countMap();
      body.get<uint64_t>();
      compressions.insert(body.str());
    } else if (op == kMessage || op == kChunk) {
      throw Error("summary record at byte " + std::to_string(at) + ": opcode " + std::to_string(op) +
                  " does not belong in a summary");
    }
  }
  s.compressions.assign(compressions.begin(), compressions.end());
  return s;
}

}  // namespace swap::mcap
