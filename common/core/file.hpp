// Crash-safe writes of persisted state: a service's previous good file survives any failure.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace swap::core {

/// A state file could not be written; the message names the file and the system error.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `bytes` to `path` crash-safely: a temporary file in the same directory, every write
/// and close checked, fsync, rename over `path`, fsync of the directory. On any failure (a full
/// disk, say) the temporary file is removed, `path` keeps its previous contents, and FileError
/// says what failed.
void writeFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace swap::core
