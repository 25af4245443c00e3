#pragma once
// PX4's message format check (v1.15 and later): the bridge asks the firmware, topic by topic,
// for the hash of the message definition it was built with, and compares it with the pinned
// release's (idl/px4/). A difference means the layouts differ and decoding would be garbage:
// the bridge refuses to fly, naming the topic. PX4 answers on fmu/out/message_format_response;
// until it does (it may still be booting) the bridge keeps asking.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "px4/px4_interface.hpp"

namespace swap::px4 {

class FormatCheck {
 public:
  enum class State { kChecking, kPassed, kFailed };

  FormatCheck(const Interface& interface, double answer_timeout_s = 1.0);

  /// The request to write now, if any.
  std::optional<::px4::common::MessageFormatRequest_> due(double now_s);
  void onResponse(const ::px4::common::MessageFormatResponse_& response);

  State state() const { return state_; }
  /// Why the firmware is refused (state kFailed).
  const std::string& error() const { return error_; }
  /// Requests sent without an answer so far (PX4 silent).
  int unanswered() const { return unanswered_; }
  std::size_t checked() const { return next_; }

 private:
  const InterfaceTopic& current() const { return topics_[next_]; }

  Release release_;
  std::vector<InterfaceTopic> topics_;
  double timeout_s_;
  std::size_t next_ = 0;
  double next_send_s_ = 0;
  int unanswered_ = 0;
  State state_ = State::kChecking;
  std::string error_;
};

}  // namespace swap::px4
