// The HTTP side over a real socket (cpp-httplib's client against WebServer on a free port).
#include "ground/web_server.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "core/temp_dir.hpp"

namespace swap::ground {
namespace {

TEST(GroundWebServer, CompressesWithGzipEvenWhenTheBrowserAcceptsBrotli) {
  // A browser's Accept-Encoding names br first; the library would brotli at quality 11 (seconds of
  // a core for three.js), so the server answers with gzip instead.
  const core::TempDir root("swap_web_server_test");
  std::string script;
  for (int i = 0; script.size() < 1'000'000; ++i)
    script += "export const v" + std::to_string(i) + " = " + std::to_string(i * 7 % 1000) + ";\n";
  std::ofstream(std::filesystem::path(root.path()) / "big.js") << script;
  std::ofstream(std::filesystem::path(root.path()) / "index.html") << "<!doctype html>";
  MissionView view;
  WebServerParams params;
  params.port = 0;
  params.web_root = root.path();
  WebServer server(params, view, [](const std::string&) { return CommandOutcome{}; });

  httplib::Client client("127.0.0.1", server.port());
  for (const char* accepted : {"gzip, deflate, br", "br;q=1.0, gzip;q=0.8", "gzip"}) {
    SCOPED_TRACE(accepted);
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = client.Get("/static/big.js", {{"Accept-Encoding", accepted}});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200);
    EXPECT_EQ(res->get_header_value("Content-Encoding"), "gzip");
    EXPECT_EQ(res->body, script);  // the client inflates it
    EXPECT_LT(s, 2.0);
  }
  // Brotli alone: sent as it is, not compressed at length.
  const auto res = client.Get("/api/state", {{"Accept-Encoding", "br"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Encoding"), "");
}

// A server on a free port with an empty page, counting the commands that reach the supervisor.
struct Served {
  Served() : root("swap_web_server_test") {
    std::ofstream(std::filesystem::path(root.path()) / "index.html") << "<!doctype html><html><head></head></html>";
    params.port = 0;
    params.web_root = root.path();
    server = std::make_unique<WebServer>(params, view, [this](const std::string&) {
      ++commands;
      CommandOutcome o;
      o.accepted = true;
      return o;
    });
  }
  core::TempDir root;
  MissionView view;
  WebServerParams params;
  std::atomic<int> commands{0};
  std::unique_ptr<WebServer> server;
};

TEST(GroundWebServer, ACommandNeedsThePagesTokenAndItsOwnOrigin) {
  Served s;
  httplib::Client client("127.0.0.1", s.server->port());
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_NE(page->body.find("<meta name=\"swap-csrf\" content=\"" + s.server->csrfToken() + "\">"), std::string::npos);
  const std::string body = R"({"command":"pause"})";
  auto res = client.Post("/api/command", body, "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 403);  // a form on another site could send exactly this
  res = client.Post("/api/command", {{"X-Swap-CSRF", "0123"}}, body, "application/json");
  EXPECT_EQ(res->status, 403);
  res = client.Post("/api/command", {{"X-Swap-CSRF", s.server->csrfToken()}, {"Origin", "http://evil.example"}}, body,
                    "application/json");
  EXPECT_EQ(res->status, 403);
  EXPECT_EQ(s.commands.load(), 0);
  res = client.Post("/api/command", {{"X-Swap-CSRF", s.server->csrfToken()}}, body, "application/json");
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(s.commands.load(), 1);
}

TEST(GroundWebServer, ARequestForAnotherHostNameIsRefusedAgainstDnsRebinding) {
  Served s;
  httplib::Client client("127.0.0.1", s.server->port());
  const auto port = std::to_string(s.server->port());
  for (const std::string& host : std::vector<std::string>{"evil.example:" + port, "evil.example", ""}) {
    SCOPED_TRACE(host);
    auto res = client.Get("/api/state", {{"Host", host}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 421);
  }
  for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + port, "localhost:" + port, "LOCALHOST"}) {
    auto res = client.Get("/api/state", {{"Host", host}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << host;
  }
}

// Opens an event stream on a raw socket and returns the fd and the response's status code.
std::pair<int, int> openEventStream(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return {fd, -1};
  const std::string req = "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  if (::send(fd, req.data(), req.size(), 0) < 0) return {fd, -1};
  char buf[64] = {};
  const auto n = ::recv(fd, buf, sizeof buf - 1, 0);
  if (n < 12) return {fd, -1};
  return {fd, std::atoi(buf + 9)};  // "HTTP/1.1 200 OK"
}

TEST(GroundWebServer, EventStreamsAreCappedSoThePageAndTheApiStayServed) {
  Served s;
  std::vector<int> fds;
  for (int i = 0; i < s.params.max_event_streams; ++i) {
    const auto [fd, status] = openEventStream(s.server->port());
    fds.push_back(fd);
    EXPECT_EQ(status, 200) << "stream " << i;
  }
  const auto [extra, status] = openEventStream(s.server->port());
  fds.push_back(extra);
  EXPECT_EQ(status, 503);
  httplib::Client client("127.0.0.1", s.server->port());
  client.set_read_timeout(3, 0);
  const auto res = client.Get("/api/state");
  ASSERT_TRUE(res) << "the API must still answer with every stream slot taken";
  EXPECT_EQ(res->status, 200);
  for (const int fd : fds) ::close(fd);
}

}  // namespace
}  // namespace swap::ground
