#include "core/block_pool.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>

#include "core/heap.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SWAP_BLOCK_POOL_OFF 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define SWAP_BLOCK_POOL_OFF 1
#endif
#endif

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14
#endif

namespace swap::core {
namespace {

constexpr unsigned kClasses = 4;  // 16, 32, 48, 64 bytes
constexpr std::size_t kMaxBlock = 16 * kClasses;
constexpr std::size_t kClassBytes = std::size_t(1) << 36;  // 64 GiB of address space each
constexpr std::size_t kChunk = std::size_t(2) << 20;       // carved per refill: one huge page
constexpr std::size_t kRange = kClassBytes * kClasses;

constexpr unsigned classOf(std::size_t n) { return unsigned((n == 0 ? 0 : n - 1) >> 4); }
constexpr std::size_t blockBytes(unsigned k) { return 16 * std::size_t(k + 1); }

// Published once (after g_next); a pointer inside [base, base + kRange) is a pool block. An
// acquire load (a plain load on x86) that sees it also sees g_next set.
std::atomic<std::uintptr_t> g_base{0};
std::atomic<char*> g_next[kClasses];  // each class's first block not carved yet; past its end: exhausted

/// Where class k's part of the range begins and ends.
std::uintptr_t classBegin(unsigned k) { return g_base.load(std::memory_order_relaxed) + k * kClassBytes; }
std::uintptr_t classEnd(unsigned k) { return classBegin(k + 1); }

// The depot: blocks that threads handed back, linked through the blocks (no allocation under
// the lock). Free lists are chained by their heads' second word, and a list's length is kept in
// the second word of its second block (a list without one has length 1); partly carved chunks are
// chained by their first block ({end, next}).
std::mutex g_mutex;
void* g_lists[kClasses];
void* g_ranges[kClasses];

// A thread keeps at most two lists of a class: the one it takes from and frees to, and a full
// one of kMagazine blocks. A thread that frees what others allocated (a consumer of a producer's
// messages) hands its full lists to the depot, where the producer takes them: no thread hoards.
constexpr std::size_t kMagazine = 16384;

struct ClassCache {
  void* free = nullptr;   // the list this thread takes from and frees to
  std::size_t count = 0;  // its length
  void* full = nullptr;   // a list of kMagazine blocks, or none
  char* bump = nullptr;   // the rest of the chunk being carved
  char* end = nullptr;
};
struct ThreadCache {
  ClassCache classes[kClasses];
  bool registered = false;  // its flush at thread exit is registered
  bool flushed = false;     // set once this thread's cache went back (thread exit): use the lock
};
// Trivially destructible and constant-initialized: its accesses need no guard.
thread_local ThreadCache t_cache;

void** link(void* block) { return static_cast<void**>(block); }

/// Puts a list of `count` >= 1 blocks in the depot; the caller holds the lock.
void depositLocked(unsigned k, void* list, std::size_t count) {
  if (count >= 2) link(link(list)[0])[1] = reinterpret_cast<void*>(count);
  link(list)[1] = g_lists[k];
  g_lists[k] = list;
}

void deposit(unsigned k, void* list, std::size_t count) {
  const std::lock_guard<std::mutex> lock(g_mutex);
  depositLocked(k, list, count);
}

/// Gives this thread's blocks back to the pool; runs when the thread ends.
void flushThreadCache() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  for (unsigned k = 0; k < kClasses; ++k) {
    ClassCache& c = t_cache.classes[k];
    if (c.free != nullptr) depositLocked(k, c.free, c.count);
    if (c.full != nullptr) depositLocked(k, c.full, kMagazine);
    if (c.end != nullptr && std::size_t(c.end - c.bump) >= blockBytes(k)) {
      link(c.bump)[0] = c.end;
      link(c.bump)[1] = g_ranges[k];
      g_ranges[k] = c.bump;
    }
    c = ClassCache{};
  }
  t_cache.flushed = true;
}

struct Flusher {
  ~Flusher() { flushThreadCache(); }
};

/// Has this thread's blocks given back when it ends (on its first refill or free).
[[gnu::noinline]] void registerThread() {
  static thread_local Flusher flusher;
  (void)flusher;
  t_cache.registered = true;
}

void* carve(ClassCache& c, unsigned k) {
  if (c.bump == nullptr || std::size_t(c.end - c.bump) < blockBytes(k)) return nullptr;
  void* p = c.bump;
  c.bump += blockBytes(k);
  return p;
}

void* pop(ClassCache& c) {
  void* p = c.free;
  c.free = link(p)[0];
  --c.count;
  return p;
}

/// The slow path: this thread's lists of class k are empty and its chunk carved.
[[gnu::noinline]] void* refill(unsigned k) {
  ThreadCache& t = t_cache;
  if (t.flushed) return nullptr;  // in a thread's teardown: malloc serves it
  if (!t.registered) registerThread();
  ClassCache& c = t.classes[k];
  {
    const std::lock_guard<std::mutex> lock(g_mutex);
    if (void* list = g_lists[k]) {
      g_lists[k] = link(list)[1];
      c.free = list;
      c.count = link(list)[0] != nullptr ? reinterpret_cast<std::size_t>(link(link(list)[0])[1]) : 1;
      return pop(c);
    }
    if (void* range = g_ranges[k]) {
      g_ranges[k] = link(range)[1];
      c.bump = static_cast<char*>(range);
      c.end = static_cast<char*>(link(range)[0]);
      return carve(c, k);
    }
  }
  const auto class_end = reinterpret_cast<char*>(classEnd(k));
  if (g_next[k].load(std::memory_order_relaxed) + kChunk > class_end) return nullptr;  // exhausted
  char* chunk = g_next[k].fetch_add(kChunk, std::memory_order_relaxed);
  if (chunk + kChunk > class_end) return nullptr;
  c.bump = chunk;
  c.end = chunk + kChunk;
  return carve(c, k);
}

inline bool owns(const void* p) {
  const std::uintptr_t base = g_base.load(std::memory_order_acquire);
  return base != 0 && reinterpret_cast<std::uintptr_t>(p) - base < kRange;
}

inline void* take(std::size_t n) {
  if (n > kMaxBlock || g_base.load(std::memory_order_acquire) == 0) return nullptr;
  const unsigned k = classOf(n);
  ClassCache& c = t_cache.classes[k];
  if (c.free != nullptr) return pop(c);
  if (c.full != nullptr) {
    c.free = c.full;
    c.count = kMagazine;
    c.full = nullptr;
    return pop(c);
  }
  if (void* p = carve(c, k)) return p;
  return refill(k);
}

inline void give(void* p) {
  const unsigned k =
      unsigned((reinterpret_cast<std::uintptr_t>(p) - g_base.load(std::memory_order_relaxed)) / kClassBytes);
  ThreadCache& t = t_cache;
  if (t.flushed) {  // a block freed in a thread's teardown
    link(p)[0] = nullptr;
    deposit(k, p, 1);
    return;
  }
  if (!t.registered) registerThread();
  ClassCache& c = t.classes[k];
  if (c.count == kMagazine) {  // full: it becomes the spare, an earlier spare goes to the depot
    if (c.full != nullptr) deposit(k, c.full, kMagazine);
    c.full = c.free;
    c.free = nullptr;
    c.count = 0;
  }
  link(p)[0] = c.free;
  c.free = p;
  ++c.count;
}

void* allocate(std::size_t n) {
  if (void* p = take(n)) return p;
  for (;;) {
    if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void release(void* p) noexcept {
  if (owns(p)) {
    give(p);
  } else {
    std::free(p);
  }
}

}  // namespace

bool enableBlockPool() {
#ifdef SWAP_BLOCK_POOL_OFF
  return false;
#else
  static std::once_flag once;
  std::call_once(once, [] {
    // One huge page of slack to align the classes to huge pages.
    void* range =
        mmap(nullptr, kRange + kChunk, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (range == MAP_FAILED) return;
    const std::uintptr_t base = (reinterpret_cast<std::uintptr_t>(range) + kChunk - 1) & ~(kChunk - 1);
    madvise(reinterpret_cast<void*>(base), kRange, MADV_HUGEPAGE);  // as glibc.malloc.hugetlb=1 (core/heap.hpp)
    for (unsigned k = 0; k < kClasses; ++k) g_next[k].store(reinterpret_cast<char*>(base + k * kClassBytes));
    g_base.store(base);
  });
  return g_base.load() != 0;
#endif
}

bool blockPoolOwns(const void* p) { return owns(p); }

std::size_t reserveBlocks(std::size_t block_size, std::size_t bytes) {
  const std::uintptr_t base = g_base.load();
  if (base == 0 || block_size == 0 || block_size > kMaxBlock || bytes == 0) return 0;
  const unsigned k = classOf(block_size);
  const auto page = std::size_t(sysconf(_SC_PAGESIZE));
  const auto start = reinterpret_cast<std::uintptr_t>(g_next[k].load()) & ~(page - 1);
  const std::uintptr_t end = std::min(start + bytes, classEnd(k));
  if (start >= end) return 0;
  if (madvise(reinterpret_cast<void*>(start), end - start, MADV_POPULATE_WRITE) != 0) {
    if (errno != EINVAL) return 0;  // no memory for it
    // A kernel before 5.14: a write fault that changes nothing, atomic against a thread using the block.
    for (std::uintptr_t p = start; p < end; p += page) {
      reinterpret_cast<std::atomic<char>*>(p)->fetch_add(0, std::memory_order_relaxed);
    }
  }
  return end - start;
}

std::size_t reserveTreeHeap(std::size_t bytes, unsigned threads) {
  if (g_base.load() == 0) return reserveHeap(bytes, threads);
  // The split of the mapping bench's trees: 516 and 384 MiB unbounded, 66 and 42 MiB in the bounds.
  const std::size_t nodes = bytes / 7 * 4;
  return reserveBlocks(16, nodes) + reserveBlocks(8 * sizeof(void*), bytes - nodes);
}

std::size_t blockPoolCarvedBytes(std::size_t block_size) {
  const std::uintptr_t base = g_base.load();
  if (base == 0 || block_size == 0 || block_size > kMaxBlock) return 0;
  const unsigned k = classOf(block_size);
  const auto next = reinterpret_cast<std::uintptr_t>(g_next[k].load());
  return std::min(next, classEnd(k)) - classBegin(k);
}

std::string blockPoolStatus() {
#ifdef SWAP_BLOCK_POOL_OFF
  return "small blocks from malloc (sanitizer build: the block pool is compiled out)";
#else
  if (g_base.load() == 0)
    return "small blocks from malloc (the block pool is not enabled or could not reserve its range)";
  return "small blocks (<= 64 B) from the block pool";
#endif
}

}  // namespace swap::core

#ifndef SWAP_BLOCK_POOL_OFF
// The replaceable global allocation functions ([new.delete]); the aligned ones stay libstdc++'s
// (aligned_alloc and free: never a pool block).
void* operator new(std::size_t n) { return swap::core::allocate(n); }
void* operator new[](std::size_t n) { return swap::core::allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return swap::core::allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept { return operator new(n, tag); }
void operator delete(void* p) noexcept { swap::core::release(p); }
void operator delete[](void* p) noexcept { swap::core::release(p); }
void operator delete(void* p, std::size_t) noexcept { swap::core::release(p); }
void operator delete[](void* p, std::size_t) noexcept { swap::core::release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { swap::core::release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { swap::core::release(p); }
#endif
