#include "foxglove/ws_server.hpp"

#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace swap::foxglove {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using json = nlohmann::json;
constexpr const char* kSubprotocols[] = {"foxglove.sdk.v1", "foxglove.websocket.v1"};

json advertiseOf(uint32_t id, const ChannelInfo& c) {
  return {{"id", id},
          {"topic", c.topic},
          {"encoding", c.encoding},
          {"schemaName", c.schema_name},
          {"schema", c.schema},
          {"schemaEncoding", c.schema_encoding}};
}

}  // namespace

struct Server::Impl {
  struct Client {
    std::map<uint32_t, uint32_t> subscriptions;  // subscription id -> channel id
    std::map<uint32_t, std::string> channels;    // the client's own channels: id -> topic
    std::chrono::steady_clock::time_point last_warning{};
  };

  ServerOptions options;
  ClientMessageHandler on_client_message;
  WsServer server;
  std::thread thread;
  mutable std::mutex mutex;
  std::map<uint32_t, ChannelInfo> channels;
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  std::map<uint32_t, std::size_t> subscribers;  // channel id -> subscriptions
  uint32_t next_channel = 1;
  uint16_t port = 0;
  std::atomic<uint64_t> dropped{0};
  std::string session = std::to_string(std::random_device{}());

  void sendText(Handle h, const json& j) {
    websocketpp::lib::error_code ec;
    server.send(h, j.dump(-1, ' ', false, json::error_handler_t::replace), websocketpp::frame::opcode::text, ec);
  }
  void status(Handle h, int level, const std::string& message) {
    sendText(h, {{"op", "status"}, {"level", level}, {"message", message}});
  }

  bool validate(Handle h) {
    auto con = server.get_con_from_hdl(h);
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (clients.size() >= options.max_clients) {
        con->set_status(websocketpp::http::status_code::service_unavailable);
        return false;
      }
    }
    for (const auto& offered : con->get_requested_subprotocols())
      for (const char* ours : kSubprotocols)
        if (offered == ours) {
          con->select_subprotocol(offered);
          return true;
        }
    con->set_status(websocketpp::http::status_code::bad_request);
    return false;  // not a Foxglove client
  }

  void open(Handle h) {
    json advertise = {{"op", "advertise"}, {"channels", json::array()}};
    {
      std::lock_guard<std::mutex> lock(mutex);
      clients[h] = Client{};
      for (const auto& [id, c] : channels) advertise["channels"].push_back(advertiseOf(id, c));
    }
    sendText(h, {{"op", "serverInfo"},
                 {"name", options.name},
                 {"capabilities", options.client_publish ? json::array({"clientPublish"}) : json::array()},
                 {"supportedEncodings", options.client_publish ? json::array({"json"}) : json::array()},
                 {"metadata", json::object()},
                 {"sessionId", session}});
    sendText(h, advertise);
  }

  void close(Handle h) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    for (const auto& [sub, channel] : it->second.subscriptions) --subscribers[channel];
    clients.erase(it);
  }

  // Client Message Data (opcode 1): u32 client channel id, then the payload.
  void clientData(Handle h, const std::string& frame) {
    if (!options.client_publish || !on_client_message) {
      status(h, 2, "this server takes no client messages (no clientPublish capability)");
      return;
    }
    if (frame.size() < 5 || static_cast<uint8_t>(frame[0]) != 0x01) {
      status(h, 2, "malformed client message (opcode 1, u32 channel id, payload)");
      return;
    }
    uint32_t channel = 0;
    std::memcpy(&channel, frame.data() + 1, 4);
    std::string topic;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const auto& mine = clients[h].channels;
      if (const auto it = mine.find(channel); it != mine.end()) topic = it->second;
    }
    if (topic.empty()) {
      status(h, 2, "client channel " + std::to_string(channel) + " was not advertised");
      return;
    }
    const ClientAnswer answer = on_client_message({topic, frame.substr(5)});
    if (!answer.message.empty()) status(h, answer.error ? 2 : 0, answer.message);
  }

  // A client's advertise / unadvertise of its own channels; the problem, or "".
  std::string clientChannels(Client& client, const std::string& op, const json& request) {
    if (!options.client_publish) return "this server takes no client channels (no clientPublish capability)";
    if (op == "unadvertise") {
      if (!request.contains("channelIds") || !request["channelIds"].is_array()) return "unadvertise needs channelIds";
      for (const auto& id : request["channelIds"])
        if (id.is_number_unsigned()) client.channels.erase(id.get<uint32_t>());
      return "";
    }
    if (!request.contains("channels") || !request["channels"].is_array()) return "advertise needs channels";
    std::string problem;
    for (const auto& c : request["channels"]) {
      if (!c.is_object() || !c.contains("id") || !c["id"].is_number_unsigned() || !c.contains("topic") ||
          !c["topic"].is_string() || !c.contains("encoding") || c["encoding"] != "json") {
        problem = "a client channel needs an unsigned id, a topic and encoding \"json\"";
        continue;
      }
      client.channels[c["id"].get<uint32_t>()] = c["topic"].get<std::string>();
    }
    return problem;
  }

  void message(Handle h, WsServer::message_ptr m) {
    if (m->get_opcode() != websocketpp::frame::opcode::text) {
      clientData(h, m->get_payload());
      return;
    }
    const json request = json::parse(m->get_payload(), nullptr, false);
    if (request.is_discarded() || !request.is_object() || !request.contains("op") || !request["op"].is_string()) {
      status(h, 2, "not a JSON object with an \"op\"");
      return;
    }
    const std::string op = request["op"];
    std::string problem;
    {
      std::lock_guard<std::mutex> lock(mutex);
      auto& client = clients[h];
      if (op == "subscribe" && request.contains("subscriptions") && request["subscriptions"].is_array()) {
        for (const auto& s : request["subscriptions"]) {
          if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
              !s["channelId"].is_number_unsigned()) {
            problem = "a subscription needs an unsigned id and channelId";
            continue;
          }
          const uint32_t id = s["id"], channel = s["channelId"];
          if (!channels.count(channel)) {
            problem = "no channel " + std::to_string(channel);
          } else if (client.subscriptions.count(id)) {
            problem = "subscription id " + std::to_string(id) + " is in use";
          } else {
            client.subscriptions[id] = channel;
            ++subscribers[channel];
          }
        }
      } else if (op == "unsubscribe" && request.contains("subscriptionIds") && request["subscriptionIds"].is_array()) {
        for (const auto& s : request["subscriptionIds"]) {
          const auto it = s.is_number_unsigned() ? client.subscriptions.find(s.get<uint32_t>()) : client.subscriptions.end();
          if (it == client.subscriptions.end()) continue;
          --subscribers[it->second];
          client.subscriptions.erase(it);
        }
      } else if (op == "advertise" || op == "unadvertise") {
        problem = clientChannels(client, op, request);
      } else {
        problem = "unsupported or malformed operation \"" + op + "\"";
      }
    }
    if (!problem.empty()) status(h, 1, problem);
  }
};

Server::Server(ServerOptions options, ClientMessageHandler on_client_message) : impl_(std::make_unique<Impl>()) {
  auto& s = impl_->server;
  impl_->options = std::move(options);
  impl_->on_client_message = std::move(on_client_message);
  s.clear_access_channels(websocketpp::log::alevel::all);
  s.clear_error_channels(websocketpp::log::elevel::all);
  s.init_asio();
  s.set_reuse_addr(true);
  s.set_validate_handler([this](Handle h) { return impl_->validate(h); });
  s.set_open_handler([this](Handle h) { impl_->open(h); });
  s.set_close_handler([this](Handle h) { impl_->close(h); });
  s.set_fail_handler([this](Handle h) { impl_->close(h); });
  s.set_message_handler([this](Handle h, WsServer::message_ptr m) { impl_->message(h, std::move(m)); });
  websocketpp::lib::asio::error_code asio_ec;  // the transport's (Boost) error codes
  const auto address = websocketpp::lib::asio::ip::make_address(impl_->options.address, asio_ec);
  if (asio_ec) throw std::runtime_error("foxglove: address '" + impl_->options.address + "': " + asio_ec.message());
  websocketpp::lib::error_code ec;
  s.listen(websocketpp::lib::asio::ip::tcp::endpoint(address, impl_->options.port), ec);
  if (ec)
    throw std::runtime_error("foxglove: cannot listen on " + impl_->options.address + ":" +
                             std::to_string(impl_->options.port) + ": " + ec.message());
  impl_->port = s.get_local_endpoint(asio_ec).port();
  s.start_accept(ec);
  if (ec) throw std::runtime_error("foxglove: cannot accept connections: " + ec.message());
  impl_->thread = std::thread([this] {
    try {
      impl_->server.run();
    } catch (const std::exception& e) {
      spdlog::error("foxglove server stopped: {}", e.what());
    }
  });
}

Server::~Server() {
  websocketpp::lib::error_code ec;
  impl_->server.stop_listening(ec);
  std::vector<Handle> open;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (const auto& [h, c] : impl_->clients) open.push_back(h);
  }
  for (const auto& h : open) impl_->server.close(h, websocketpp::close::status::going_away, "server stopping", ec);
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

uint32_t Server::addChannel(const ChannelInfo& channel) {
  uint32_t id;
  std::vector<Handle> open;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    id = impl_->next_channel++;
    impl_->channels[id] = channel;
    for (const auto& [h, c] : impl_->clients) open.push_back(h);
  }
  const json advertise = {{"op", "advertise"}, {"channels", json::array({advertiseOf(id, channel)})}};
  for (const auto& h : open) impl_->sendText(h, advertise);
  return id;
}

void Server::publish(uint32_t channel, uint64_t log_time_ns, const uint8_t* data, std::size_t size) {
  std::vector<std::pair<Handle, uint32_t>> targets;  // client, subscription id
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    const auto n = impl_->subscribers.find(channel);
    if (n == impl_->subscribers.end() || n->second == 0) return;
    for (const auto& [h, c] : impl_->clients)
      for (const auto& [sub, ch] : c.subscriptions)
        if (ch == channel) targets.emplace_back(h, sub);
  }
  std::vector<uint8_t> frame(1 + 4 + 8 + size);
  frame[0] = 0x01;  // Message Data
  std::memcpy(frame.data() + 5, &log_time_ns, 8);
  if (size) std::memcpy(frame.data() + 13, data, size);
  const auto now = std::chrono::steady_clock::now();
  for (const auto& [h, sub] : targets) {
    websocketpp::lib::error_code ec;
    auto con = impl_->server.get_con_from_hdl(h, ec);
    if (ec || !con) continue;
    if (con->get_buffered_amount() + frame.size() > impl_->options.send_buffer_limit) {
      ++impl_->dropped;
      bool warn = false;
      {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        auto it = impl_->clients.find(h);
        if (it != impl_->clients.end() && now - it->second.last_warning > std::chrono::seconds(1)) {
          it->second.last_warning = now;
          warn = true;
        }
      }
      if (warn) impl_->status(h, 1, "send buffer limit reached: messages dropped (the connection is too slow)");
      continue;
    }
    std::memcpy(frame.data() + 1, &sub, 4);
    impl_->server.send(h, frame.data(), frame.size(), websocketpp::frame::opcode::binary, ec);
  }
}

bool Server::subscribed(uint32_t channel) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const auto n = impl_->subscribers.find(channel);
  return n != impl_->subscribers.end() && n->second > 0;
}

uint16_t Server::port() const { return impl_->port; }

std::size_t Server::clients() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

uint64_t Server::dropped() const { return impl_->dropped.load(); }

}  // namespace swap::foxglove
