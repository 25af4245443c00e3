#pragma once
// A mission command as every operator tool sends it: swapctl, swap_ground's page, swap_foxglove.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <string>

#include "swap_msgs/mission.h"

namespace swap::dds {

/// The commands an operator sends by name: start, pause, resume, abort, home (COMMAND_RETURN_HOME).
const std::map<std::string, msgs::mission::CommandKind>& missionCommandKinds();

/// A MissionCommand of `kind` from `tool` (e.g. "swapctl"): its id unique across processes,
/// hosts' tools and restarts (pid << 32 ^ wall-clock nanoseconds), the issuer "TOOL@HOST" (what
/// the tool says; the supervisor also records the sender's authenticated identity).
msgs::mission::MissionCommand missionCommand(msgs::mission::CommandKind kind, const std::string& tool);

/// Writes `command` and waits on `cv` (with `lock` held) until `answered()` or the timeout,
/// writing it again every second: a command written before the supervisor's reader matched the
/// writer is lost (the topic is volatile), and the supervisor acts on each command id once.
/// False when the timeout passed unanswered.
template <class Writer>
bool sendUntilAnswered(Writer& writer, const msgs::mission::MissionCommand& command, std::unique_lock<std::mutex>& lock,
                       std::condition_variable& cv, const std::function<bool()>& answered,
                       std::chrono::duration<double> timeout) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(timeout);
  while (true) {
    lock.unlock();
    writer.write(command);
    lock.lock();
    const auto next = std::min(deadline, std::chrono::steady_clock::now() + std::chrono::seconds(1));
    if (cv.wait_until(lock, next, answered)) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
  }
}

}  // namespace swap::dds
