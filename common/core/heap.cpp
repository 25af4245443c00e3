#include "core/heap.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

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
