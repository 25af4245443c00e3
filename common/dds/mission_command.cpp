#include "dds/mission_command.hpp"

#include <unistd.h>

#include <chrono>

namespace swap::dds {

const std::map<std::string, msgs::mission::CommandKind>& missionCommandKinds() {
  static const std::map<std::string, msgs::mission::CommandKind> kinds{
      {"start", msgs::mission::COMMAND_START},   {"pause", msgs::mission::COMMAND_PAUSE},
      {"resume", msgs::mission::COMMAND_RESUME}, {"abort", msgs::mission::COMMAND_ABORT},
      {"home", msgs::mission::COMMAND_RETURN_HOME}};
  return kinds;
}

msgs::mission::MissionCommand missionCommand(msgs::mission::CommandKind kind, const std::string& tool) {
  msgs::mission::MissionCommand c;
  c.header().stamp_ns(0);
  c.header().frame_id("world");
  c.header().seq(1);
  c.command_id((static_cast<uint64_t>(getpid()) << 32) ^
               static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()));
  c.kind(kind);
  char host[128] = {};
  gethostname(host, sizeof(host) - 1);
  c.issuer(tool + "@" + host);
  return c;
}

}  // namespace swap::dds
