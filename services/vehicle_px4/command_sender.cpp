#include "vehicle_px4/command_sender.hpp"

#include "core/params.hpp"

namespace swap::px4 {

void CommandParams::validate() const {
  core::ParamCheck()
      .range("ack_timeout_s", ack_timeout_s, {0.05, 30})
      .range("attempts", attempts, {1, 20})
      .range("in_progress_s", in_progress_s, {0.1, 120})
      .done();
}

CommandSender::CommandSender(CommandParams params, Addressing addressing)
    : params_(params), addressing_(addressing) {
  params_.validate();
}

void CommandSender::start(const CommandRequest& request, double now_s) {
  request_ = request;
  sent_ = 0;
  next_send_s_ = now_s;
  last_answer_.clear();
  outcome_.reset();
}

std::optional<::px4::common::VehicleCommand_> CommandSender::due(double now_s) {
  if (!request_ || now_s < next_send_s_) return std::nullopt;
  if (sent_ >= params_.attempts) {
    finish(false, last_answer_.empty()
                      ? "no answer from PX4 to " + commandName(request_->command) + " (" + request_->label + ") after " +
                            std::to_string(sent_) + " attempts"
                      : "PX4 answered " + last_answer_ + " to " + commandName(request_->command) + " (" +
                            request_->label + ") " + std::to_string(sent_) + " times");
    return std::nullopt;
  }
  ++sent_;
  next_send_s_ = now_s + params_.ack_timeout_s;
  ::px4::common::VehicleCommand_ c;
  c.timestamp(0);  // PX4 stamps it on receipt: no dependence on the Agent's time sync
  c.command(request_->command);
  c.param1(request_->param1);
  c.param2(request_->param2);
  c.param3(request_->param3);
  c.param4(request_->param4);
  c.param5(request_->param5);
  c.param6(request_->param6);
  c.param7(request_->param7);
  c.target_system(addressing_.target_system);
  c.target_component(addressing_.target_component);
  c.source_system(addressing_.source_system);
  c.source_component(addressing_.source_component);
  c.confirmation(static_cast<uint8_t>(sent_ - 1));
  c.from_external(true);
  return c;
}

void CommandSender::onAck(const ::px4::common::VehicleCommandAck_& ack, double now_s) {
  if (!request_ || ack.command() != request_->command || ack.target_system() != addressing_.source_system ||
      ack.target_component() != addressing_.source_component)
    return;
  switch (ack.result()) {
    case kAccepted: finish(true, ""); break;
    case kInProgress: next_send_s_ = now_s + params_.in_progress_s; break;
    case kTemporarilyRejected:  // try again after the timeout, while attempts last
      last_answer_ = ackResultName(ack.result());
      break;
    default:
      finish(false, "PX4 answered " + ackResultName(ack.result()) + " to " + commandName(request_->command) + " (" +
                        request_->label + ")");
  }
}

void CommandSender::finish(bool accepted, std::string error) {
  outcome_ = CommandOutcome{*request_, accepted, std::move(error)};
  request_.reset();
}

std::optional<CommandOutcome> CommandSender::takeOutcome() {
  auto out = std::move(outcome_);
  outcome_.reset();
  return out;
}

}  // namespace swap::px4
