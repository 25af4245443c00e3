// The Foxglove WebSocket server against a real WebSocket client (websocketpp's) on loopback.
#include "foxglove/ws_server.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <chrono>
#include <functional>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace swap::foxglove {
namespace {

using Client = websocketpp::client<websocketpp::config::asio_client>;
using json = nlohmann::json;

/// A client that keeps every text message (parsed) and binary frame it receives.
class TestClient {
 public:
  explicit TestClient(uint16_t port, const std::string& subprotocol = "foxglove.websocket.v1") {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio();
    client_.set_open_handler([this](websocketpp::connection_hdl h) { set(opened_, h); });
    client_.set_fail_handler([this](websocketpp::connection_hdl) { set(failed_, {}); });
    client_.set_close_handler([this](websocketpp::connection_hdl) { set(closed_, {}); });
    client_.set_message_handler([this](websocketpp::connection_hdl, Client::message_ptr m) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (m->get_opcode() == websocketpp::frame::opcode::text)
        texts_.push_back(json::parse(m->get_payload()));
      else
        binaries_.emplace_back(m->get_payload().begin(), m->get_payload().end());
    });
    websocketpp::lib::error_code ec;
    auto con = client_.get_connection("ws://127.0.0.1:" + std::to_string(port), ec);
    if (!subprotocol.empty()) con->add_subprotocol(subprotocol);
    client_.connect(con);
    thread_ = std::thread([this] { client_.run(); });
  }
  ~TestClient() {
    websocketpp::lib::error_code ec;
    if (opened_) client_.close(handle_, websocketpp::close::status::normal, "", ec);
    client_.stop();
    thread_.join();
  }
  bool waitOpen() {
    waitFor([this] {
      std::lock_guard<std::mutex> lock(mutex_);
      return opened_ || failed_;
    });
    std::lock_guard<std::mutex> lock(mutex_);
    return opened_;
  }
  /// Polls `done` (which may take this client's lock) for up to 5 s.
  static bool waitFor(const std::function<bool()>& done) {
    for (int i = 0; i < 500; ++i) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return done();
  }
  void send(const json& j) {
    websocketpp::lib::error_code ec;
    client_.send(handle_, j.dump(), websocketpp::frame::opcode::text, ec);
  }
  void sendBinary(const std::string& bytes) {
    websocketpp::lib::error_code ec;
    client_.send(handle_, bytes, websocketpp::frame::opcode::binary, ec);
  }
  std::vector<json> texts() {
    std::lock_guard<std::mutex> lock(mutex_);
    return texts_;
  }
  std::vector<std::vector<uint8_t>> binaries() {
    std::lock_guard<std::mutex> lock(mutex_);
    return binaries_;
  }
  std::size_t textCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return texts_.size();
  }
  std::size_t binaryCount() {
    std::lock_guard<std::mutex> lock(mutex_);
    return binaries_.size();
  }

 private:
  void set(bool& flag, websocketpp::connection_hdl h) {
    std::lock_guard<std::mutex> lock(mutex_);
    flag = true;
    if (!h.expired()) handle_ = h;
  }
  Client client_;
  std::thread thread_;
  std::mutex mutex_;
  websocketpp::connection_hdl handle_;
  bool opened_ = false, failed_ = false, closed_ = false;
  std::vector<json> texts_;
  std::vector<std::vector<uint8_t>> binaries_;
};

ServerOptions anyPort() {
  ServerOptions o;
  o.port = 0;
  return o;
}

TEST(FoxgloveServer, ServerInfoAndTheChannelsComeFirstThenSubscribedMessages) {
  Server server(anyPort());
  const uint32_t status = server.addChannel({"swap/mission/status", "cdr", "swap::msgs::mission::MissionStatus", "module swap {};"});
  TestClient client(server.port(), "foxglove.sdk.v1");
  ASSERT_TRUE(client.waitOpen());
  ASSERT_TRUE(client.waitFor([&] { return client.textCount() >= 2; }));
  auto texts = client.texts();
  EXPECT_EQ(texts[0]["op"], "serverInfo");
  EXPECT_EQ(texts[0]["name"], "swap");
  EXPECT_TRUE(texts[0]["capabilities"].empty());
  EXPECT_EQ(texts[1]["op"], "advertise");
  ASSERT_EQ(texts[1]["channels"].size(), 1u);
  EXPECT_EQ(texts[1]["channels"][0]["id"], status);
  EXPECT_EQ(texts[1]["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ(texts[1]["channels"][0]["encoding"], "cdr");

  // A channel added later is advertised to the connected client.
  const uint32_t scene = server.addChannel({"/scene/meshes", "cdr", "foxglove::SceneUpdate", "module foxglove {};"});
  ASSERT_TRUE(client.waitFor([&] { return client.textCount() >= 3; }));
  EXPECT_EQ(client.texts()[2]["channels"][0]["topic"], "/scene/meshes");

  const uint8_t payload[] = {0, 1, 0, 0, 42};
  server.publish(status, 7, payload, sizeof payload);  // nobody subscribed: nothing sent
  client.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 11}, {"channelId", status}}}}});
  ASSERT_TRUE(client.waitFor([&] { return server.subscribed(status); }) || server.subscribed(status));
  EXPECT_FALSE(server.subscribed(scene));
  server.publish(status, 123456789, payload, sizeof payload);
  ASSERT_TRUE(client.waitFor([&] { return client.binaryCount() >= 1; }));
  const auto frame = client.binaries()[0];
  ASSERT_EQ(frame.size(), 1u + 4 + 8 + sizeof payload);
  EXPECT_EQ(frame[0], 0x01);
  uint32_t sub;
  uint64_t t;
  std::memcpy(&sub, frame.data() + 1, 4);
  std::memcpy(&t, frame.data() + 5, 8);
  EXPECT_EQ(sub, 11u);
  EXPECT_EQ(t, 123456789u);
  EXPECT_EQ(frame.back(), 42);

  client.send({{"op", "unsubscribe"}, {"subscriptionIds", {11}}});
  ASSERT_TRUE(client.waitFor([&] { return !server.subscribed(status); }) || !server.subscribed(status));
}

TEST(FoxgloveServer, MalformedRequestsGetAStatusNotACrash) {
  Server server(anyPort());
  server.addChannel({"a", "cdr", "x::A", ""});
  TestClient client(server.port());
  ASSERT_TRUE(client.waitOpen());
  ASSERT_TRUE(client.waitFor([&] { return client.textCount() >= 2; }));
  client.send(json("not an object"));
  client.send({{"op", "subscribe"}, {"subscriptions", {{{"id", -1}, {"channelId", 1}}}}});
  client.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 999}}}}});
  client.send({{"op", "setParameters"}});
  ASSERT_TRUE(client.waitFor([&] { return client.textCount() >= 6; }));
  const auto texts = client.texts();
  for (std::size_t i = 2; i < 6; ++i) EXPECT_EQ(texts[i]["op"], "status") << texts[i].dump();
  EXPECT_NE(texts[4]["message"].get<std::string>().find("no channel 999"), std::string::npos);
  EXPECT_EQ(server.clients(), 1u);
}

std::string clientData(uint32_t channel, const std::string& payload) {
  std::string frame(5, '\0');
  frame[0] = 0x01;
  std::memcpy(&frame[1], &channel, 4);
  return frame + payload;
}

TEST(FoxgloveServer, ClientMessagesOnlyWhenClientPublishIsOnAndOnlyOnAdvertisedChannels) {
  {
    Server off(anyPort(), [](const ClientMessage&) { return ClientAnswer{"must not be called", true}; });
    TestClient client(off.port());
    ASSERT_TRUE(client.waitOpen());
    ASSERT_TRUE(TestClient::waitFor([&] { return client.textCount() >= 2; }));
    EXPECT_TRUE(client.texts()[0]["capabilities"].empty());
    client.sendBinary(clientData(1, "{}"));
    ASSERT_TRUE(TestClient::waitFor([&] { return client.textCount() >= 3; }));
    EXPECT_EQ(client.texts()[2]["level"], 2);
    EXPECT_NE(client.texts()[2]["message"].get<std::string>().find("no clientPublish"), std::string::npos);
  }
  ServerOptions o = anyPort();
  o.client_publish = true;
  std::mutex mutex;
  std::vector<ClientMessage> got;
  Server on(o, [&](const ClientMessage& m) {
    std::lock_guard<std::mutex> lock(mutex);
    got.push_back(m);
    return ClientAnswer{"taken", false};
  });
  TestClient client(on.port());
  ASSERT_TRUE(client.waitOpen());
  ASSERT_TRUE(TestClient::waitFor([&] { return client.textCount() >= 2; }));
  EXPECT_EQ(client.texts()[0]["capabilities"][0], "clientPublish");
  EXPECT_EQ(client.texts()[0]["supportedEncodings"][0], "json");
  client.sendBinary(clientData(5, "{\"command\": \"pause\"}"));  // not advertised yet
  ASSERT_TRUE(TestClient::waitFor([&] { return client.textCount() >= 3; }));
  EXPECT_NE(client.texts()[2]["message"].get<std::string>().find("not advertised"), std::string::npos);
  client.send({{"op", "advertise"}, {"channels", {{{"id", 5}, {"topic", "/swap/command"}, {"encoding", "json"}}}}});
  client.sendBinary(clientData(5, "{\"command\": \"pause\"}"));
  ASSERT_TRUE(TestClient::waitFor([&] { return client.textCount() >= 4; }));
  EXPECT_EQ(client.texts()[3]["message"], "taken");
  EXPECT_EQ(client.texts()[3]["level"], 0);
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].topic, "/swap/command");
    EXPECT_EQ(got[0].payload, "{\"command\": \"pause\"}");
  }
  client.send({{"op", "unadvertise"}, {"channelIds", {5}}});
  client.sendBinary(clientData(5, "{}"));
  ASSERT_TRUE(TestClient::waitFor([&] { return client.textCount() >= 5; }));
  EXPECT_NE(client.texts()[4]["message"].get<std::string>().find("not advertised"), std::string::npos);
}

TEST(FoxgloveServer, AClientWithoutTheSubprotocolIsRefused) {
  Server server(anyPort());
  TestClient client(server.port(), "");
  EXPECT_FALSE(client.waitOpen());
  EXPECT_EQ(server.clients(), 0u);
}

TEST(FoxgloveServer, APortInUseIsAnErrorNamingIt) {
  Server first(anyPort());
  ServerOptions same;
  same.port = first.port();
  try {
    Server second(same);
    FAIL() << "listened twice on " << same.port;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(same.port)), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swap::foxglove
