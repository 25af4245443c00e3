#include "mcap/mcap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "core/temp_dir.hpp"

namespace mc = swap::mcap;

namespace {

std::vector<uint8_t> payload(int i) {
  const std::string text = "PAYLOAD-" + std::to_string(10000 + i) + std::string(static_cast<std::size_t>(i % 97), 'x');
  return {text.begin(), text.end()};
}

/// Writes `n` messages alternating over two channels, small chunks so that there are many.
void writeFile(const std::string& path, mc::Compression how, int n, bool close = true) {
  mc::WriterOptions o;
  o.compression = how;
  o.chunk_size = 4096;
  mc::Writer w(path, o);
  const auto s1 = w.addSchema("swap::msgs::sim::Clock", "omgidl", "module swap { };");
  const auto s2 = w.addSchema("swap::msgs::health::Heartbeat", "omgidl", "module swap { };");
  const auto c1 = w.addChannel("swap/clock", s1, "cdr", {{"qos", "sensor"}});
  const auto c2 = w.addChannel("swap/health", s2, "cdr", {});
  for (int i = 0; i < n; ++i) {
    const auto p = payload(i);
    w.write(i % 2 ? c2 : c1, 1000u + static_cast<uint64_t>(i), 500u + static_cast<uint64_t>(i), p.data(), p.size());
  }
  if (close) w.close();
}

std::vector<mc::Message> readAll(mc::Reader& r) {
  std::vector<mc::Message> all;
  mc::Message m;
  while (r.next(m)) all.push_back(m);
  return all;
}

std::vector<uint8_t> bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void writeBytes(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

}  // namespace

class McapRoundTrip : public ::testing::TestWithParam<mc::Compression> {};

TEST_P(McapRoundTrip, EveryMessageComesBackInOrderWithItsChannel) {
  swap::core::TempDir dir;
  const auto path = dir.file("a.mcap");
  writeFile(path, GetParam(), 2000);
  mc::Reader r(path);
  EXPECT_EQ(r.library(), "swap");
  const auto all = readAll(r);
  ASSERT_EQ(all.size(), 2000u);
  EXPECT_TRUE(r.truncated().empty());
  for (int i = 0; i < 2000; ++i) {
    EXPECT_EQ(all[static_cast<std::size_t>(i)].data, payload(i));
    EXPECT_EQ(all[static_cast<std::size_t>(i)].log_time, 1000u + static_cast<uint64_t>(i));
    EXPECT_EQ(all[static_cast<std::size_t>(i)].publish_time, 500u + static_cast<uint64_t>(i));
  }
  EXPECT_EQ(all[1].sequence, 1u);  // per channel, from 1
  EXPECT_EQ(all[3].sequence, 2u);
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(1).topic, "swap/clock");
  EXPECT_EQ(r.channels().at(1).metadata.at("qos"), "sensor");
  EXPECT_EQ(r.schemas().at(2).name, "swap::msgs::health::Heartbeat");

  const auto s = r.summary();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->message_count, 2000u);
  EXPECT_EQ(s->channel_message_counts.at(1), 1000u);
  EXPECT_EQ(s->message_start_time, 1000u);
  EXPECT_EQ(s->message_end_time, 2999u);
  EXPECT_GT(s->chunk_count, 10u);
  ASSERT_EQ(s->compressions.size(), 1u);
  EXPECT_EQ(s->compressions[0], mc::compressionName(GetParam()));
  EXPECT_EQ(s->channels.at(2).topic, "swap/health");
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(mc::Compression::kNone, mc::Compression::kZstd, mc::Compression::kLz4));

TEST(Mcap, AnEmptyRecordingIsValid) {
  swap::core::TempDir dir;
  writeFile(dir.file("e.mcap"), mc::Compression::kZstd, 0);
  mc::Reader r(dir.file("e.mcap"));
  EXPECT_TRUE(readAll(r).empty());
  EXPECT_TRUE(r.truncated().empty());
  ASSERT_TRUE(r.summary());
  EXPECT_EQ(r.summary()->message_count, 0u);
}

TEST(Mcap, ACutOffFilePlaysUpToItsLastWholeChunk) {
  swap::core::TempDir dir;
  const auto path = dir.file("t.mcap");
  writeFile(path, mc::Compression::kZstd, 2000);
  const auto whole = bytesOf(path);
  std::size_t previous = 0;
  for (const double keep : {0.9, 0.5, 0.1}) {
    auto cut = whole;
    cut.resize(static_cast<std::size_t>(keep * static_cast<double>(whole.size())));
    writeBytes(path, cut);
    mc::Reader r(path);
    const auto all = readAll(r);
    EXPECT_FALSE(r.truncated().empty()) << keep;
    EXPECT_FALSE(r.summary()) << keep;
    EXPECT_GT(all.size(), 0u) << keep;
    EXPECT_LT(all.size(), 2000u) << keep;
    for (std::size_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i].data, payload(static_cast<int>(i)));
    if (previous) {
      EXPECT_LT(all.size(), previous);
    }
    previous = all.size();
  }
}

TEST(Mcap, ACorruptChunkIsACrcError) {
  swap::core::TempDir dir;
  const auto path = dir.file("c.mcap");
  writeFile(path, mc::Compression::kNone, 200);
  auto b = bytesOf(path);
  const std::string needle = "PAYLOAD-10150";
  const auto at = std::search(b.begin(), b.end(), needle.begin(), needle.end());
  ASSERT_NE(at, b.end());
  at[8] = '9';
  writeBytes(path, b);
  mc::Reader r(path);
  mc::Message m;
  std::size_t good = 0;
  try {
    while (r.next(m)) ++good;
    FAIL() << "no error";
  } catch (const mc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("CRC mismatch"), std::string::npos) << e.what();
  }
  EXPECT_LT(good, 150u);  // nothing of the corrupt chunk came out
}

TEST(Mcap, ACorruptSummaryIsACrcError) {
  swap::core::TempDir dir;
  const auto path = dir.file("s.mcap");
  writeFile(path, mc::Compression::kZstd, 100);
  auto b = bytesOf(path);
  const std::string needle = "swap/health";
  const auto last = std::find_end(b.begin(), b.end(), needle.begin(), needle.end());  // the summary's copy
  ASSERT_NE(last, b.end());
  last[0] = 'S';
  writeBytes(path, b);
  mc::Reader r(path);
  EXPECT_THROW(r.summary(), mc::Error);
}

TEST(Mcap, ForeignFilesAreRefusedByName) {
  swap::core::TempDir dir;
  writeBytes(dir.file("x"), {'S', 'W', 'A', 'P', 'R', 'E', 'C', '\n', 1, 0, 0, 0});
  try {
    mc::Reader r(dir.file("x"));
    FAIL();
  } catch (const mc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos);
  }
  writeBytes(dir.file("empty"), {});
  EXPECT_THROW(mc::Reader(dir.file("empty")), mc::Error);
  EXPECT_THROW(mc::Reader(dir.file("absent")), mc::Error);
}

TEST(Mcap, AChunkClaimingHugeSizesIsRefusedWithoutAllocating) {
  swap::core::TempDir dir;
  const auto path = dir.file("h.mcap");
  writeFile(path, mc::Compression::kNone, 10);
  auto b = bytesOf(path);
  // The first chunk: opcode 6 right after the header, schemas and channels.
  const std::string needle = "PAYLOAD-10000";
  const auto payload_at = static_cast<std::size_t>(std::search(b.begin(), b.end(), needle.begin(), needle.end()) - b.begin());
  std::size_t chunk = payload_at;
  while (chunk > 0 && b[chunk] != 0x06) --chunk;
  ASSERT_GT(chunk, 0u);
  const uint64_t huge = 1ull << 40;
  std::memcpy(&b[chunk + 9 + 16], &huge, 8);  // uncompressed_size
  writeBytes(path, b);
  mc::Reader r(path);
  mc::Message m;
  EXPECT_THROW(r.next(m), mc::Error);
}

TEST(Mcap, FlippedBytesGiveAnErrorOrMessagesNeverACrash) {
  swap::core::TempDir dir;
  const auto path = dir.file("f.mcap");
  writeFile(path, mc::Compression::kZstd, 300);
  const auto whole = bytesOf(path);
  std::mt19937 rng(7);
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto b = whole;
    for (int k = 0; k < 4; ++k) b[rng() % b.size()] ^= static_cast<uint8_t>(1u + rng() % 255);
    writeBytes(path, b);
    try {
      mc::Reader r(path);
      mc::Message m;
      while (r.next(m)) {
      }
      r.summary();
    } catch (const mc::Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 0);
}

TEST(Mcap, CompressionNames) {
  EXPECT_EQ(mc::parseCompression("none"), mc::Compression::kNone);
  EXPECT_EQ(mc::parseCompression("lz4"), mc::Compression::kLz4);
  EXPECT_FALSE(mc::parseCompression("gzip"));
}
