#include "vehicle_px4/format_check.hpp"

#include <cstdio>
#include <cstring>

namespace swap::px4 {
namespace {

std::string hex(uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof(s), "0x%08x", v);
  return s;
}

}  // namespace

FormatCheck::FormatCheck(const Interface& interface, double answer_timeout_s)
    : release_(interface.release), timeout_s_(answer_timeout_s) {
  for (const auto* t : interface.checkedTopics()) topics_.push_back(*t);
}

std::optional<::px4::common::MessageFormatRequest_> FormatCheck::due(double now_s) {
  if (state_ != State::kChecking || now_s < next_send_s_) return std::nullopt;
  if (next_send_s_ > 0) ++unanswered_;
  next_send_s_ = now_s + timeout_s_;
  ::px4::common::MessageFormatRequest_ r;
  r.timestamp(0);
  r.protocol_version(1);
  std::array<char, 50> name{};
  std::strncpy(name.data(), current().format_name.c_str(), name.size() - 1);
  r.topic_name(name);
  return r;
}

void FormatCheck::onResponse(const ::px4::common::MessageFormatResponse_& r) {
  if (state_ != State::kChecking) return;
  const auto& raw = r.topic_name();
  const std::string name(raw.data(), strnlen(raw.data(), raw.size()));
  if (name != current().format_name) return;  // an answer to another request (or another client's)
  if (r.protocol_version() != 1) {
    state_ = State::kFailed;
    error_ = "PX4's message format protocol is version " + std::to_string(r.protocol_version()) +
             ", swap speaks 1: the firmware is not px4_release " + releaseName(release_);
    return;
  }
  if (!r.success()) {
    state_ = State::kFailed;
    error_ = "the firmware does not know " + name + " (px4_release " + releaseName(release_) + " has it)";
    return;
  }
  if (r.message_hash() != current().format_hash) {
    state_ = State::kFailed;
    error_ = "the firmware's " + name + " differs from px4_release " + releaseName(release_) + "'s (hash " +
             hex(r.message_hash()) + ", expected " + hex(current().format_hash) +
             "): set px4_release to the flashed firmware's release";
    return;
  }
  unanswered_ = 0;
  next_send_s_ = 0;
  if (++next_ == topics_.size()) state_ = State::kPassed;
}

}  // namespace swap::px4
