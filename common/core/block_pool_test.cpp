#include "core/block_pool.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <new>
#include <random>
#include <thread>
#include <vector>

namespace {

using swap::core::blockPoolCarvedBytes;
using swap::core::blockPoolOwns;
using swap::core::enableBlockPool;
using swap::core::reserveBlocks;

#define SKIP_WITHOUT_POOL() \
  if (!enableBlockPool()) GTEST_SKIP() << swap::core::blockPoolStatus()

struct Node16 {  // the size of an OctoMap node
  void* children;
  float value;
};
static_assert(sizeof(Node16) == 16);

TEST(BlockPool, SmallRequestsComeFromThePoolWithoutHeadersAndLargeOnesFromMalloc) {
  SKIP_WITHOUT_POOL();
  EXPECT_TRUE(enableBlockPool());  // idempotent
  std::vector<std::unique_ptr<Node16>> nodes;
  for (int i = 0; i < 1000; ++i) nodes.push_back(std::make_unique<Node16>());
  std::vector<std::uintptr_t> addresses;
  for (const auto& node : nodes) {
    ASSERT_TRUE(blockPoolOwns(node.get()));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(node.get()) % 16, 0u);
    addresses.push_back(reinterpret_cast<std::uintptr_t>(node.get()));
  }
  std::sort(addresses.begin(), addresses.end());
  // Carved one after the other: no header between two nodes (malloc's chunks are 32 bytes apart).
  size_t packed = 0;
  for (size_t i = 1; i < addresses.size(); ++i) packed += addresses[i] - addresses[i - 1] == 16;
  EXPECT_GE(packed, 990u);

  auto* children = new void*[8];  // an inner node's child array
  EXPECT_TRUE(blockPoolOwns(children));
  delete[] children;
  auto* larger = new char[65];
  EXPECT_FALSE(blockPoolOwns(larger));
  delete[] larger;
  void* from_malloc = std::malloc(16);
  EXPECT_FALSE(blockPoolOwns(from_malloc));
  std::free(from_malloc);
  auto* empty = new char[0];
  EXPECT_TRUE(blockPoolOwns(empty));
  delete[] empty;
  auto* nothrow = new (std::nothrow) Node16();
  EXPECT_TRUE(blockPoolOwns(nothrow));
  delete nothrow;

  // A freed block is the next one handed out in its class.
  Node16* first = nodes.front().get();
  nodes.front().reset();
  EXPECT_EQ(new Node16(), first);
  delete first;
}

TEST(BlockPool, BlocksKeepTheirContentWhileThreadsAllocateAndFreeEachOthers) {
  SKIP_WITHOUT_POOL();
  constexpr unsigned kThreads = 4;
  constexpr size_t kBlocks = 50000;
  struct Block {
    unsigned char* p;
    size_t size;
    unsigned char tag;
  };
  std::vector<std::vector<Block>> owned(kThreads);
  const auto fill = [](std::vector<Block>& blocks, unsigned seed) {
    std::mt19937 rng(seed);
    for (size_t i = 0; i < kBlocks; ++i) {
      const size_t size = 1 + rng() % 64;
      const auto tag = static_cast<unsigned char>(rng());
      auto* p = new unsigned char[size];
      std::memset(p, tag, size);
      blocks.push_back({p, size, tag});
    }
  };
  const auto intact = [](const Block& b) {
    return std::all_of(b.p, b.p + b.size, [&](unsigned char c) { return c == b.tag; });
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < kThreads; ++t) threads.emplace_back([&, t] { fill(owned[t], t + 1); });
  for (auto& thread : threads) thread.join();
  threads.clear();
  // Each thread checks and frees its neighbour's blocks, then allocates as many again.
  std::vector<size_t> damaged(kThreads, 0);
  for (unsigned t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      std::vector<Block>& theirs = owned[(t + 1) % kThreads];
      for (const Block& b : theirs) {
        damaged[t] += !intact(b);
        delete[] b.p;
      }
      theirs.clear();
      fill(theirs, 100 + t);
    });
  }
  for (auto& thread : threads) thread.join();
  std::vector<unsigned char*> all;
  for (unsigned t = 0; t < kThreads; ++t) {
    EXPECT_EQ(damaged[t], 0u) << "thread " << t;
    for (const Block& b : owned[t]) {
      EXPECT_TRUE(blockPoolOwns(b.p));
      EXPECT_TRUE(intact(b));
      all.push_back(b.p);
    }
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end()) << "a block handed out twice";
  for (auto& blocks : owned) {
    for (const Block& b : blocks) delete[] b.p;
  }
}

TEST(BlockPool, AThreadThatEndsHandsItsBlocksToTheNext) {
  SKIP_WITHOUT_POOL();
  using Block32 = std::array<char, 32>;  // a class no other test here uses much
  constexpr size_t kCount = 200000;      // 6 MiB
  const auto churn = [] {
    std::vector<Block32*> blocks;
    for (size_t i = 0; i < kCount; ++i) blocks.push_back(new Block32());
    for (Block32* b : blocks) delete b;
  };
  std::thread(churn).join();
  const size_t carved = blockPoolCarvedBytes(32);
  EXPECT_GE(carved, kCount * 32);
  // The integrator starts its workers anew for every scan: each takes what the last left.
  for (int i = 0; i < 5; ++i) std::thread(churn).join();
  EXPECT_LE(blockPoolCarvedBytes(32), carved + (size_t(2) << 20));  // without: 5 x 6 MiB more

  // Blocks freed by a thread other than the one that allocated them go back as well.
  std::vector<Block32*> blocks;
  for (size_t i = 0; i < kCount; ++i) blocks.push_back(new Block32());
  std::thread([&] {
    for (Block32* b : blocks) delete b;
  }).join();
  std::thread(churn).join();
  EXPECT_LE(blockPoolCarvedBytes(32), carved + (size_t(4) << 20));
}

TEST(BlockPool, BlocksFreedByAnotherLiveThreadGoBackToTheOneThatAllocates) {
  SKIP_WITHOUT_POOL();
  // A producer allocates what a consumer frees, both alive throughout (a DDS listener and the
  // thread taking its samples): the consumer must not keep what it frees.
  using Block64 = std::array<char, 64>;
  constexpr size_t kBatch = 100000;  // 6.4 MB
  constexpr int kRounds = 40;
  std::mutex mutex;
  std::condition_variable handed;
  std::vector<Block64*> batch;
  bool stop = false;
  std::thread consumer([&] {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      handed.wait(lock, [&] { return stop || !batch.empty(); });
      if (batch.empty()) return;
      for (Block64* b : batch) delete b;
      batch.clear();
      handed.notify_all();
    }
  });
  size_t carved_early = 0;
  std::thread producer([&] {
    for (int round = 0; round < kRounds; ++round) {
      std::vector<Block64*> made(kBatch);
      for (Block64*& b : made) b = new Block64();
      std::unique_lock<std::mutex> lock(mutex);
      batch.swap(made);
      handed.notify_all();
      handed.wait(lock, [&] { return batch.empty(); });
      if (round == 2) carved_early = blockPoolCarvedBytes(64);
    }
    const std::lock_guard<std::mutex> lock(mutex);
    stop = true;
    handed.notify_all();
  });
  producer.join();
  consumer.join();
  // Without the hand-back, every round carves its 6.4 MB anew (240 MB over the rounds).
  EXPECT_LE(blockPoolCarvedBytes(64), carved_early + (size_t(8) << 20));
}

long minorFaults() {  // of this thread
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

TEST(BlockPool, ReservedBlocksAreTakenWithoutPageFaults) {
  SKIP_WITHOUT_POOL();
  using Block48 = std::array<char, 48>;
  const size_t bytes = size_t(64) << 20;
  EXPECT_EQ(reserveBlocks(48, 0), 0u);
  EXPECT_EQ(reserveBlocks(65, bytes), 0u);
  ASSERT_GE(reserveBlocks(48, bytes), bytes - 4096);
  const size_t count = bytes * 9 / 10 / 48;
  long faults = -1;
  std::thread([&] {                       // a thread of its own, so that it carves fresh chunks from the reserve
    std::vector<Block48*> blocks(count);  // its pages faulted in here
    const long before = minorFaults();
    for (Block48*& block : blocks) {
      block = new Block48();
      (*block)[0] = 1;
    }
    faults = minorFaults() - before;
    for (Block48* b : blocks) delete b;
  })
      .join();
  // Without the reserve: one fault per page, 14 400 of 4 KiB or 29 of 2 MiB.
  EXPECT_LT(faults, 8) << count << " blocks";
}

}  // namespace
