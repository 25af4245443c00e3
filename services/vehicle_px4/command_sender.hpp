#pragma once
// VehicleCommands to PX4 with their acks, one in flight at a time as commander answers them: a
// command is sent again when its ack does not come within `ack_timeout_s` (or after a
// TEMPORARILY_REJECTED), up to `attempts` times; a refusal ends it at once. The outcome names
// the command and PX4's answer, for the operator.

#include <cstdint>
#include <optional>
#include <string>

#include "px4/px4_interface.hpp"
#include "px4/px4_types.hpp"

namespace swap::px4 {

struct CommandParams {
  double ack_timeout_s = 0.5;  ///< [s] wait this long for an ack before sending again
  int attempts = 3;            ///< sends of one command at most
  double in_progress_s = 5.0;  ///< [s] an IN_PROGRESS ack extends the wait to this
  void validate() const;
};

/// One command: its MAVLink id, parameters and what it does in words ("arm", "offboard mode").
struct CommandRequest {
  uint32_t command = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  double param5 = 0, param6 = 0;
  float param7 = 0;
  std::string label;
};

struct CommandOutcome {
  CommandRequest request;
  bool accepted = false;
  std::string error;  ///< why not, e.g. "PX4 answered DENIED to ARM_DISARM (arm)"
};

class CommandSender {
 public:
  CommandSender(CommandParams params, Addressing addressing);

  /// Starts `request` now, dropping any command in flight.
  void start(const CommandRequest& request, double now_s);
  /// The message to write now (the first send, or a retry), if any.
  std::optional<::px4::common::VehicleCommand_> due(double now_s);
  /// An ack from PX4; those for other commands or other senders are ignored.
  void onAck(const ::px4::common::VehicleCommandAck_& ack, double now_s);
  /// The finished command's outcome, once (then the sender is idle).
  std::optional<CommandOutcome> takeOutcome();
  bool busy() const { return request_.has_value(); }
  const Addressing& addressing() const { return addressing_; }

 private:
  void finish(bool accepted, std::string error);

  CommandParams params_;
  Addressing addressing_;
  std::optional<CommandRequest> request_;
  int sent_ = 0;
  double next_send_s_ = 0;
  std::string last_answer_;
  std::optional<CommandOutcome> outcome_;
};

}  // namespace swap::px4
