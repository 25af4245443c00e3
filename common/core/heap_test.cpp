#include "core/heap.hpp"

#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>

#include <cstdlib>
#include <thread>
#include <vector>

namespace {

long minorFaults() {  // of this thread
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

/// Page faults while `count` 16-byte nodes are allocated and written (then freed).
long faultsAllocating(std::size_t count) {
  std::vector<void*> nodes;
  nodes.reserve(count);
  const long before = minorFaults();
  for (std::size_t i = 0; i < count; ++i) {
    nodes.push_back(std::malloc(16));
    static_cast<volatile char*>(nodes.back())[0] = 1;
  }
  const long faults = minorFaults() - before;
  for (void* node : nodes) std::free(node);
  return faults;
}

TEST(Heap, ReservedMemoryStaysInTheHeapAndLaterAllocationsTakeItWithoutPageFaults) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator is not glibc's";
#endif
  const std::size_t bytes = std::size_t(96) << 20;
  EXPECT_EQ(swap::core::reserveHeap(0, 2), 0u);
  ASSERT_GE(swap::core::reserveHeap(bytes, 2), bytes);
  // Kept by the arenas (this thread's and the one another thread will be handed), not given back.
  EXPECT_GE(mallinfo2().fordblks, bytes * 9 / 10);

  // A tree's worth of small nodes in each share: this thread's, and a worker's started later
  // (as the integrator starts one per scan). Their pages are already there.
  const std::size_t count = (bytes / 2) * 8 / 10 / 32;
  EXPECT_LT(faultsAllocating(count), 200) << "this thread, " << count << " nodes";
  long worker_faults = -1;
  std::thread([&] { worker_faults = faultsAllocating(count); }).join();
  // Without the reserve, each of the ~9800 pages the nodes take would fault once (4 KiB pages).
  EXPECT_LT(worker_faults, 200) << "a worker thread, " << count << " nodes";
}

}  // namespace
