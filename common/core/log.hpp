#pragma once
// Logging: spdlog to stderr, one logger per process named after the service, plus a
// rate-limited counter for warnings about bad input (a flood of NaN points must not flood the log).

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace swap::core {

/// Sets up the process logger ("[time] [service] [level] message" on stderr).
void initLogging(const std::string& service_name, const std::string& level = "info");

/// Counts events and logs at most one warning per interval with the count since the last one.
class RateLimitedWarning {
 public:
  explicit RateLimitedWarning(std::string what, std::chrono::milliseconds interval = std::chrono::seconds(5));
  /// Records `n` events; logs "<what>: <detail> (<k> since last report, <total> in total)" when due.
  void record(const std::string& detail, uint64_t n = 1);
  uint64_t total() const;

 private:
  std::string what_;
  std::chrono::milliseconds interval_;
  mutable std::mutex mutex_;
  uint64_t total_ = 0;
  uint64_t pending_ = 0;
  std::chrono::steady_clock::time_point last_{};
  bool logged_once_ = false;
};

}  // namespace swap::core
