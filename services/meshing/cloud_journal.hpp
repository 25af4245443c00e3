#pragma once
// Crash-safe persistence of the accumulated semantic clouds: an append-only journal of accepted
// batches plus a periodic checkpoint of every semantic's stored cloud. After a crash, the
// checkpoint is loaded and the journal replayed; a torn last record (the crash hit mid-write) is
// detected by its CRC and cut off. A checkpoint atomically replaces the previous one and then
// empties the journal, so the journal stays small.

#include <Eigen/Core>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "meshing/subsampler.hpp"

namespace swap::meshing {

class CloudJournal {
 public:
  /// Opens (creating) `dir`/clouds.journal and `dir`/clouds.checkpoint.
  explicit CloudJournal(std::filesystem::path dir);
  ~CloudJournal();

  /// Calls `restore(semantic_id, cloud)` for the checkpoint's clouds, then for every intact
  /// journal record; returns the number of points restored. Cuts a torn tail off the journal.
  size_t replay(const std::function<void(uint32_t, const OrientedCloud&)>& restore);
  /// Appends one batch (flushed to the OS; fsync'd every `sync_every` records and on checkpoint).
  void append(uint32_t semantic_id, const OrientedCloud& batch);
  /// Writes all clouds as the new checkpoint and empties the journal.
  void checkpoint(const std::map<uint32_t, OrientedCloud>& clouds);
  size_t journalBytes() const { return journal_bytes_; }

 private:
  void openJournal(bool truncate);

  std::filesystem::path dir_;
  std::FILE* journal_ = nullptr;
  size_t journal_bytes_ = 0;
  size_t unsynced_ = 0;
};

}  // namespace swap::meshing
