#include "core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace swap::core {

void initLogging(const std::string& service_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(service_name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

RateLimitedWarning::RateLimitedWarning(std::string what, std::chrono::milliseconds interval)
    : what_(std::move(what)), interval_(interval) {}

void RateLimitedWarning::record(const std::string& detail, uint64_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  total_ += n;
  pending_ += n;
  const auto now = std::chrono::steady_clock::now();
  if (logged_once_ && now - last_ < interval_) return;
  spdlog::warn("{}: {} ({} since last report, {} in total)", what_, detail, pending_, total_);
  pending_ = 0;
  last_ = now;
  logged_once_ = true;
}

uint64_t RateLimitedWarning::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

}  // namespace swap::core
