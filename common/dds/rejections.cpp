#include "dds/rejections.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace swap::dds {

namespace {
constexpr auto kLogInterval = std::chrono::seconds(5);
constexpr std::size_t kMaxEntries = 1024;  // senders x topics remembered; later ones count in total only
}  // namespace

Rejections& Rejections::process() {
  static Rejections registry;
  return registry;
}

void Rejections::record(std::string_view topic, const std::string& sender, const std::string& why) {
  uint64_t skipped = 0;
  bool log = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++total_;
    const auto key = std::make_pair(std::string(topic), sender);
    auto it = entries_.find(key);
    if (it == entries_.end() && entries_.size() < kMaxEntries)
      it = entries_.emplace(key, Entry{key.first, key.second, 0, ""}).first;
    if (it != entries_.end()) {
      ++it->second.count;
      it->second.last_reason = why;
    }
    const auto now = std::chrono::steady_clock::now();
    auto last = last_log_.find(topic);
    if (last == last_log_.end() || now - last->second >= kLogInterval) {
      last_log_[std::string(topic)] = now;
      skipped = std::exchange(unlogged_[std::string(topic)], 0);
      log = true;
    } else {
      ++unlogged_[std::string(topic)];
    }
  }
  if (log)
    spdlog::warn("refused a sample on {} from {}: {}{}", topic, sender, why,
                 skipped ? " (" + std::to_string(skipped) + " more refused on this topic since the last report)" : "");
}

std::vector<Rejections::Entry> Rejections::top(std::size_t n) const {
  std::vector<Entry> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [key, entry] : entries_) out.push_back(entry);
  }
  std::stable_sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) { return a.count > b.count; });
  if (out.size() > n) out.resize(n);
  return out;
}

uint64_t Rejections::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

void Rejections::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
  last_log_.clear();
  unlogged_.clear();
  total_ = 0;
}

}  // namespace swap::dds
