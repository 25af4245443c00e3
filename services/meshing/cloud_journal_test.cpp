#include "meshing/cloud_journal.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <fstream>

namespace swap::meshing {
namespace {

OrientedCloud cloudOf(int n, float offset) {
  OrientedCloud c;
  for (int i = 0; i < n; ++i) {
    c.points.emplace_back(offset + i, 2.0f * i, -1.0f);
    c.view_dirs.emplace_back(0.0f, 0.0f, 1.0f);
  }
  return c;
}

std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("swap_journal_" + name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(CloudJournal, ReplaysWhatWasAppended) {
  const auto dir = freshDir("replay");
  {
    CloudJournal j(dir);
    j.replay([](uint32_t, const OrientedCloud&) { FAIL() << "empty journal replayed something"; });
    j.append(3, cloudOf(10, 0));
    j.append(5, cloudOf(4, 100));
  }
  std::map<uint32_t, size_t> got;
  CloudJournal again(dir);
  EXPECT_EQ(again.replay([&](uint32_t id, const OrientedCloud& c) { got[id] += c.size(); }), 14u);
  EXPECT_EQ(got[3], 10u);
  EXPECT_EQ(got[5], 4u);
}

// A 16-byte journal with a valid magic and a count of 2^26 points took start-up to 1.66 GB.
TEST(CloudJournal, CorruptCountLongerThanTheFileEndsTheReplay) {
  const auto dir = freshDir("count");
  std::filesystem::create_directories(dir);
  {
    const uint32_t header[4] = {0x53574A31, 7, 1u << 26, 0};
    std::ofstream(dir / "clouds.journal", std::ios::binary).write(reinterpret_cast<const char*>(header), sizeof(header));
  }
  CloudJournal j(dir);
  EXPECT_EQ(j.replay([](uint32_t, const OrientedCloud&) { FAIL() << "replayed a corrupt record"; }), 0u);
  EXPECT_EQ(std::filesystem::file_size(dir / "clouds.journal"), 0u);  // the bad tail is cut
}

// A checkpoint that cannot be written completely (here: the file size limit, as a full disk)
// throws and leaves the previous checkpoint and the journal as they were.
TEST(CloudJournal, FailedCheckpointKeepsThePreviousState) {
  const auto dir = freshDir("full");
  {
    CloudJournal j(dir);
    j.replay([](uint32_t, const OrientedCloud&) {});
    j.checkpoint({{1, cloudOf(10, 0)}});
    j.append(2, cloudOf(5, 50));
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit small = old;
    small.rlim_cur = 4096;
    setrlimit(RLIMIT_FSIZE, &small);
    EXPECT_THROW(j.checkpoint({{1, cloudOf(10000, 0)}}), std::runtime_error);
    setrlimit(RLIMIT_FSIZE, &old);
    EXPECT_FALSE(std::filesystem::exists(dir / "clouds.checkpoint.tmp"));
  }
  std::map<uint32_t, size_t> got;
  CloudJournal again(dir);
  EXPECT_EQ(again.replay([&](uint32_t id, const OrientedCloud& c) { got[id] += c.size(); }), 15u);
  EXPECT_EQ(got[1], 10u);
  EXPECT_EQ(got[2], 5u);
}

TEST(CloudJournal, CheckpointReplacesTheJournal) {
  const auto dir = freshDir("checkpoint");
  {
    CloudJournal j(dir);
    j.replay([](uint32_t, const OrientedCloud&) {});
    j.append(1, cloudOf(50, 0));
    j.checkpoint({{1, cloudOf(20, 0)}});  // the mesher's compacted store
    EXPECT_EQ(j.journalBytes(), 0u);
    j.append(1, cloudOf(5, 7));
  }
  size_t points = 0;
  CloudJournal again(dir);
  again.replay([&](uint32_t, const OrientedCloud& c) { points += c.size(); });
  EXPECT_EQ(points, 25u);
}

TEST(CloudJournal, TornTailIsCutAndEverythingBeforeSurvives) {
  const auto dir = freshDir("torn");
  {
    CloudJournal j(dir);
    j.replay([](uint32_t, const OrientedCloud&) {});
    j.append(2, cloudOf(8, 0));
    j.append(2, cloudOf(8, 50));
  }
  // A crash in the middle of the third record: half of it reached the disk.
  {
    std::ofstream out(dir / "clouds.journal", std::ios::binary | std::ios::app);
    const uint32_t header[4] = {0x53574A31, 2, 1000, 0};
    out.write(reinterpret_cast<const char*>(header), sizeof(header));
    out.write("garbage", 7);
  }
  size_t points = 0;
  {
    CloudJournal again(dir);
    again.replay([&](uint32_t, const OrientedCloud& c) { points += c.size(); });
    again.append(2, cloudOf(1, 9));
  }
  EXPECT_EQ(points, 16u);
  points = 0;
  CloudJournal third(dir);
  third.replay([&](uint32_t, const OrientedCloud& c) { points += c.size(); });
  EXPECT_EQ(points, 17u);  // appending after the cut continues a valid journal
}

}  // namespace
}  // namespace swap::meshing
