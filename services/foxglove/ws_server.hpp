#pragma once
// The Foxglove WebSocket protocol (v1: subprotocol `foxglove.websocket.v1`, and `foxglove.sdk.v1`,
// which Foxglove's current app asks for and which is the same protocol), server side, on
// websocketpp: on connect a `serverInfo` and an `advertise` of every channel; clients
// `subscribe` / `unsubscribe` by channel id and get binary Message Data frames (opcode 1,
// subscription id, log time in ns, the message bytes). No parameters or services are offered;
// client publishing (capability `clientPublish`, JSON messages) only when `client_publish` is
// set: each message a client sends on a channel it advertised goes to `on_client_message`,
// whose answer comes back to that client as a status.
//
// A client that does not read fast enough loses messages, never the server's memory: a message
// that would push its queued bytes past `send_buffer_limit` is dropped and the client gets a
// warning status (at most one per second).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace swap::foxglove {

struct ChannelInfo {
  std::string topic;
  std::string encoding = "cdr";          ///< message encoding
  std::string schema_name;               ///< e.g. swap::msgs::mission::MissionStatus, foxglove::SceneUpdate
  std::string schema;                    ///< the schema's text
  std::string schema_encoding = "omgidl";
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 8765;                         ///< 0: any free port (port() says which)
  std::size_t send_buffer_limit = 10u << 20;    ///< [bytes] queued per client before messages drop
  std::size_t max_clients = 8;
  std::string name = "swap";
  bool client_publish = false;  ///< accept client channels and their messages (JSON only)
};

/// A client's message on one of its channels: topic and payload; returns the status to send back
/// ("" for none) and whether it is an error.
struct ClientMessage {
  std::string topic;
  std::string payload;
};
struct ClientAnswer {
  std::string message;
  bool error = false;
};
using ClientMessageHandler = std::function<ClientAnswer(const ClientMessage&)>;

class Server {
 public:
  /// Listens at once; std::runtime_error naming the address and port if it cannot.
  explicit Server(ServerOptions options, ClientMessageHandler on_client_message = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Adds a channel and advertises it to every connected client; returns its id.
  uint32_t addChannel(const ChannelInfo& channel);
  /// Sends a message to the channel's subscribers (thread-safe; cheap when there are none).
  void publish(uint32_t channel, uint64_t log_time_ns, const uint8_t* data, std::size_t size);
  bool subscribed(uint32_t channel) const;
  uint16_t port() const;
  std::size_t clients() const;
  uint64_t dropped() const;  ///< messages not sent because a client's buffer was full

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swap::foxglove
