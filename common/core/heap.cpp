#include "core/heap.hpp"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <future>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

namespace swap::core {
namespace {

constexpr const char* kTunable = "glibc.malloc.hugetlb";

/// The kernel's transparent-huge-page mode: "always", "madvise", "never", or "" if unknown.
std::string thpMode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);  // e.g. "always [madvise] never"
  const auto open = line.find('['), close = line.find(']');
  if (open == std::string::npos || close == std::string::npos || close < open) return "";
  return line.substr(open + 1, close - open - 1);
}

std::string tunables() {
  const char* value = std::getenv("GLIBC_TUNABLES");
  return value ? value : "";
}

/// Allocates `bytes` from this thread's arena in blocks, writes one byte per page, frees them.
std::size_t touchArena(std::size_t bytes) {
  constexpr std::size_t kBlock = std::size_t(16) << 20;  // below the mmap threshold
  const auto page = std::size_t(sysconf(_SC_PAGESIZE));
  std::vector<char*> blocks;
  blocks.reserve(bytes / kBlock + 1);
  std::size_t touched = 0;
  while (touched < bytes) {
    auto* block = static_cast<char*>(std::malloc(kBlock));
    if (block == nullptr) break;
    for (std::size_t i = 0; i < kBlock; i += page) static_cast<volatile char*>(block)[i] = 0;
    blocks.push_back(block);
    touched += kBlock;
  }
  for (char* block : blocks) std::free(block);  // back into the arena, which keeps them
  return touched;
}

}  // namespace

void useHugePageHeap(char** argv) {
  const std::string current = tunables();
  if (current.find(kTunable) != std::string::npos || thpMode() != "madvise") return;
  const std::string wanted = (current.empty() ? "" : current + ":") + kTunable + "=1";
  if (setenv("GLIBC_TUNABLES", wanted.c_str(), 1) != 0) return;
  // By the executable's own path: exec'd as /proc/self/exe, the process would be named "exe"
  // (ps, top, pkill and the journal go by that name).
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n > 0) {
    self[n] = '\0';
    execv(self, argv);
  }
  execv("/proc/self/exe", argv);
  // Not re-executed (no /proc, say): run on as we are, without claiming the tunable.
  if (current.empty()) {
    unsetenv("GLIBC_TUNABLES");
  } else {
    setenv("GLIBC_TUNABLES", current.c_str(), 1);
  }
}

std::size_t reserveHeap(std::size_t bytes, unsigned threads) {
  if (bytes == 0) return 0;
  mallopt(M_TRIM_THRESHOLD, -1);        // never trim the main arena's top
  mallopt(M_TOP_PAD, 64 << 20);         // a thread arena's heap (64 MiB) is never unmapped when free
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest, where its dynamic threshold ends
  threads = std::max(threads, 1u);
  const std::size_t share = bytes / threads;
  std::vector<std::size_t> reserved(threads, 0);
  std::vector<std::thread> others;
  std::vector<std::future<void>> touched;
  std::promise<void> release;  // alive together until all have touched, so each has an arena of its own
  const std::shared_future<void> released = release.get_future().share();
  for (unsigned t = 1; t < threads; ++t) {
    std::promise<void> done;
    touched.push_back(done.get_future());
    others.emplace_back(
        [&reserved, share, t, released](std::promise<void> done) {
          reserved[t] = touchArena(share);
          done.set_value();
          released.wait();
        },
        std::move(done));
  }
  reserved[0] = touchArena(share);
  for (auto& f : touched) f.wait();
  release.set_value();
  for (auto& thread : others) thread.join();
  return std::accumulate(reserved.begin(), reserved.end(), std::size_t(0));
}

std::string hugePageHeapStatus() {
  const std::string mode = thpMode();
  if (mode == "always") return "heap on huge pages (the kernel's transparent_hugepage mode is 'always')";
  const std::string current = tunables();
  if (mode == "madvise" && current.find(std::string(kTunable) + "=1") != std::string::npos) {
    return "heap on huge pages (GLIBC_TUNABLES " + current + ")";
  }
  if (mode != "madvise") return "heap on ordinary pages (transparent_hugepage mode '" + mode + "')";
  return "heap on ordinary pages (GLIBC_TUNABLES '" + current + "' does not ask for huge pages)";
}

}  // namespace swap::core
