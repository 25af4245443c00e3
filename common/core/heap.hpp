// The heap of a process that allocates millions of small nodes (an OctoMap tree): glibc's
// transparent-huge-page heap, asked for through its documented tunable.
//
// Each page a growing tree first touches costs a fault, and in a virtual machine a costly one;
// glibc 2.35+ backs its heap with 2 MiB pages when GLIBC_TUNABLES holds glibc.malloc.hugetlb=1
// and the kernel's transparent_hugepage mode is "madvise". Tunables are read only when a program
// starts, so a process that wants them re-executes itself once, first thing in main().
#pragma once

#include <cstddef>
#include <string>

namespace swap::core {

/// Re-executes this program (/proc/self/exe, the same argv) with glibc.malloc.hugetlb=1 added to
/// GLIBC_TUNABLES, unless the environment already names that tunable (an explicit
/// glibc.malloc.hugetlb=0 opts out) or the kernel's mode is not "madvise" ("always" needs no
/// request, "never" grants none). Call before any thread starts. Returns when no re-execution
/// was needed or it failed; the process then runs as it was started.
void useHugePageHeap(char** argv);

/// Touches `bytes` of heap once and keeps them: a map growing later takes its nodes from pages
/// already faulted in instead of paying a page fault (in a virtual machine a costly one) inside
/// the scans. Split over `threads` arenas: the calling thread's, and those of threads-1 threads
/// started here together (each gets an arena of its own, which glibc hands to the next threads
/// started once they end: the integrator's workers). Freed memory is no longer given back to
/// the kernel and blocks up to 32 MiB come from the heap (mallopt's M_TRIM_THRESHOLD,
/// M_TOP_PAD and M_MMAP_THRESHOLD), so the process keeps its peak size. Returns the bytes
/// reserved: fewer if the heap could not grow that far.
std::size_t reserveHeap(std::size_t bytes, unsigned threads = 1);

/// One line for the log: whether this process's heap is backed by huge pages, and why not.
std::string hugePageHeapStatus();

}  // namespace swap::core
