#pragma once
// Samples a process refused on receipt, per topic and sender: every Reader records here what it
// drops (dds/validation.hpp), and so do handlers that refuse a well-formed sample by their own
// rules (a map snapshot the replica cannot use). The service's heartbeat carries the counts, so
// `swapctl status` and the ground page show who sends what is refused, and why.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swap::dds {

class Rejections {
 public:
  struct Entry {
    std::string topic, sender;
    uint64_t count = 0;
    std::string last_reason;
  };

  /// The process's one registry.
  static Rejections& process();

  /// Counts one refused sample; logs it at a limited rate per topic (the first at once).
  void record(std::string_view topic, const std::string& sender, const std::string& why);
  /// The `n` entries with the most refusals, the most first.
  std::vector<Entry> top(std::size_t n) const;
  uint64_t total() const;
  void clear();

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, std::string>, Entry> entries_;
  std::map<std::string, std::chrono::steady_clock::time_point, std::less<>> last_log_;
  std::map<std::string, uint64_t, std::less<>> unlogged_;
  uint64_t total_ = 0;
};

}  // namespace swap::dds
