// A private temporary directory for tests and benchmarks.
#pragma once

#include <stdlib.h>

#include <cerrno>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace swap::core {

/// A new directory of its own under the system's temporary directory (mkdtemp: unique even
/// between instances of one process), removed with everything in it when this goes, however
/// the scope is left.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "swap")
      : path_((std::filesystem::temp_directory_path() / (prefix + ".XXXXXX")).string()) {
    if (::mkdtemp(path_.data()) == nullptr)
      throw std::runtime_error("cannot create a temporary directory " + path_ + ": " +
                               std::error_code(errno, std::generic_category()).message());
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  /// The path of `name` inside the directory.
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace swap::core
