#pragma once
// The ground station's HTTP side (cpp-httplib): the page and its files, the JSON of MissionView,
// Server-Sent Events on change, and mission commands.
//
//   GET  /                 the page (index.html of the web root)
//   GET  /static/...       the page's files and the vendored three.js (web root)
//   GET  /api/state        MissionView::state
//   GET  /api/map          occupied voxels
//   GET  /api/meshes       semantic meshes
//   GET  /api/events       text/event-stream: "event: change" with the versions whenever one grows
//   POST /api/command      {"command": "start|pause|resume|abort|home"} -> the supervisor's answer
//
// Bad requests get a JSON error with a 4xx status ({"error": "..."}), never a crash: unknown
// paths 404, malformed command JSON 400, bodies over max_body_bytes 413, commands that cannot be
// sent (replay, no supervisor, no permission) 409/503/403.
//
// Against other web pages in the operator's browser: every request must name this server in its
// Host header (a loopback name or address, the bind address, or one of allowed_hosts), so a
// DNS-rebinding page is refused (421); a command must carry the page's CSRF token (a random one
// per start, in the page's <meta name="swap-csrf">) in X-Swap-CSRF, and an Origin, when the
// browser sends one, must be this server's (403). Event streams are capped (503 beyond), and
// every JSON answer is valid UTF-8 whatever the samples carried.

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "ground/mission_view.hpp"

namespace httplib {
class Server;
}

namespace swap::ground {

/// What sending a mission command came to.
struct CommandOutcome {
  int http_status = 200;  ///< 200 answered (accepted or rejected by the supervisor), else why not sent
  bool accepted = false;
  std::string reason;     ///< the supervisor's reason, or why the command was not sent
  std::string issuer;     ///< as the supervisor recorded it
  uint64_t command_id = 0;
};

/// Sends one mission command ("start", "pause", "resume", "abort", "home") and waits for the answer.
using CommandSender = std::function<CommandOutcome(const std::string& command)>;

struct WebServerParams {
  std::string bind_address = "127.0.0.1";
  int port = 8080;                      ///< 0: any free port (see WebServer::port())
  std::filesystem::path web_root;       ///< index.html, app.js, vendor/three.module.js, ...
  size_t max_body_bytes = 4096;
  int keepalive_s = 15;                 ///< SSE comment line this often, so proxies keep the stream
  std::vector<std::string> allowed_hosts;  ///< Host names the page may be reached by, besides loopback and the bind address
  int max_event_streams = 4;            ///< open /api/events streams at most (the server has 8 threads)
};

/// The mission command names the page may send, in order.
const std::vector<std::string>& commandNames();
/// Parses a POST /api/command body; returns the command or sets `error`.
std::optional<std::string> parseCommandBody(const std::string& body, std::string& error);

class WebServer {
 public:
  /// Binds (throws std::runtime_error naming address and port when it cannot) and serves on its own threads.
  WebServer(WebServerParams params, MissionView& view, CommandSender send_command);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const { return port_; }
  /// The token a command must carry (X-Swap-CSRF); the page has it in its <meta name="swap-csrf">.
  const std::string& csrfToken() const { return csrf_token_; }

 private:
  // The constructor's parts, each registering its handlers on server_ (in this order).
  void filterRequests();  // Host check, Accept-Encoding without brotli
  void routePage();       // GET /
  void routeApi();        // GET /api/state, /api/map, /api/meshes
  void routeEvents();     // GET /api/events
  void routeCommand();    // POST /api/command
  void handleErrors();    // JSON errors and exceptions
  bool hostAllowed(const std::string& host) const;
  WebServerParams params_;
  MissionView& view_;
  CommandSender send_command_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::string csrf_token_;
  std::atomic<int> event_streams_{0};
};

}  // namespace swap::ground
