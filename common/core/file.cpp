#include "core/file.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace swap::core {

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  std::string tmp = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw FileError("save " + path + ": cannot create temp file: " + std::strerror(errno));
  const auto fail = [&](const std::string& why, bool close_fd) {
    const std::string err = std::strerror(errno);
    if (close_fd) ::close(fd);
    ::unlink(tmp.c_str());
    throw FileError("save " + path + ": " + why + ": " + err);
  };
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed", true);
    }
    done += size_t(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("chmod failed", true);
  if (::fsync(fd) != 0) fail("fsync failed", true);
  if (::close(fd) != 0) fail("close failed", false);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename failed", false);
  // Make the rename itself durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace swap::core
