// A pool for the small blocks an OctoMap tree is made of, in place of malloc's.
//
// A tree node is a 16-byte object and an inner node's child array 64 bytes; glibc's malloc puts a
// header on each (a 32- and an 80-byte chunk), so a growing map faults in nearly twice the pages
// its nodes take, and every node walks malloc's bins. A program that links swap::block_pool has
// global operator new / delete that, once enableBlockPool() has run, serve requests of up to 64
// bytes from four size classes (16, 32, 48 and 64 bytes), carved without headers out of one
// reserved address range: each thread keeps free lists per class (two of at most 16 384 blocks:
// it hands fuller ones to a depot, so a thread that frees what others allocate keeps little)
// and carves 2 MiB at a time; a thread that ends hands its lists to the next. Blocks are never
// given back to the kernel. Larger requests, requests made before enableBlockPool(), and all of
// them in sanitizer builds (whose allocator checks would otherwise be bypassed) go to malloc. Do
// not fork while other threads allocate (a child could inherit the pool's lock held).
#pragma once

#include <cstddef>
#include <string>

namespace swap::core {

/// Reserves the pool's address range (MAP_NORESERVE: no memory until used) and from then on
/// serves small operator new requests from it. Returns false, leaving malloc in charge, in a
/// sanitizer build or if the range could not be reserved (strict overcommit, say). Idempotent;
/// safe while other threads allocate.
bool enableBlockPool();

/// Whether `p` is a block of the pool (false for anything malloc handed out).
bool blockPoolOwns(const void* p);

/// Faults in, without changing them, the next `bytes` of the class of blocks of `block_size`
/// bytes (1..64) that have not been handed to a thread yet: the blocks the map will take next
/// then cost no page fault inside a scan. Returns the bytes faulted in (0 if the pool is off).
std::size_t reserveBlocks(std::size_t block_size, std::size_t bytes);

/// Reserves `bytes` for an OctoMap tree to grow into: in the pool, when it is enabled, over its
/// nodes' (16 B) and child arrays' (64 B) classes as a tree of lidar scans takes them (4 : 3);
/// else in malloc's arenas of `threads` threads (core::reserveHeap). Returns the bytes reserved.
std::size_t reserveTreeHeap(std::size_t bytes, unsigned threads);

/// Bytes of the class of `block_size` bytes handed to threads so far (in use or in free lists).
std::size_t blockPoolCarvedBytes(std::size_t block_size);

/// One line for the log: whether the pool serves this process's small blocks, and why not.
std::string blockPoolStatus();

}  // namespace swap::core
