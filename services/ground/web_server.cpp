#include "ground/web_server.hpp"

// Debian's compiled cpp-httplib: its pool has 8 threads; each open page holds one with its event stream.
#include <httplib.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <fstream>
#include <random>
#include <stdexcept>

namespace swap::ground {
namespace {

using nlohmann::json;

void error(httplib::Response& res, int status, const std::string& what) {
  res.status = status;
  res.set_content(toJson(json{{"error", what}}), "application/json");
}

std::string randomToken() {
  std::random_device rd;  // the kernel's CSPRNG on Linux
  std::string token;
  static const char* hex = "0123456789abcdef";
  for (int i = 0; i < 32; ++i) token += hex[rd() & 15];
  return token;
}

/// "name" of "name:port" or "[v6]:port", lower case.
std::string hostName(std::string host) {
  for (auto& c : host) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!host.empty() && host[0] == '[') return host.substr(0, host.find(']') + 1);
  return host.substr(0, host.find(':'));
}

}  // namespace

const std::vector<std::string>& commandNames() {
  static const std::vector<std::string> names{"start", "pause", "resume", "abort", "home"};
  return names;
}

std::optional<std::string> parseCommandBody(const std::string& body, std::string& error) {
  const auto j = json::parse(body, nullptr, false);
  if (j.is_discarded()) {
    error = "the body is not JSON";
    return std::nullopt;
  }
  if (!j.is_object() || !j.contains("command") || !j["command"].is_string()) {
    error = "expected {\"command\": \"start|pause|resume|abort|home\"}";
    return std::nullopt;
  }
  const auto command = j["command"].get<std::string>();
  for (const auto& name : commandNames())
    if (command == name) return command;
  error = "unknown command '" + command.substr(0, 32) + "' (start, pause, resume, abort, home)";
  return std::nullopt;
}

WebServer::WebServer(WebServerParams params, MissionView& view, CommandSender send_command)
    : params_(std::move(params)), view_(view), send_command_(std::move(send_command)),
      server_(std::make_unique<httplib::Server>()), csrf_token_(randomToken()) {
  auto& s = *server_;
  s.set_payload_max_length(params_.max_body_bytes);  // larger bodies: 413 before the handler runs
  s.set_read_timeout(5, 0);
  s.set_write_timeout(5, 0);
  s.set_keep_alive_timeout(5);
  s.set_keep_alive_max_count(100);
  filterRequests();
  if (!s.set_mount_point("/static", params_.web_root.string()))
    throw std::runtime_error("web root " + params_.web_root.string() + " is not a directory");
  s.set_file_extension_and_mimetype_mapping("js", "text/javascript");
  s.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");

  routePage();
  routeApi();
  routeEvents();
  routeCommand();
  handleErrors();

  port_ = params_.port == 0 ? s.bind_to_any_port(params_.bind_address)
                            : (s.bind_to_port(params_.bind_address, params_.port) ? params_.port : -1);
  if (port_ <= 0)
    throw std::runtime_error("cannot listen on " + params_.bind_address + ":" + std::to_string(params_.port) +
                             " (in use, or not an address of this host)");
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

void WebServer::filterRequests() {
  // The library prefers brotli whenever a browser accepts it, at quality 11: 6.7 s of a core for
  // three.js here, and every map poll pays it again. Gzip takes 0.19 s for the same file, so "br"
  // is struck from Accept-Encoding before the library reads it. (The request object is the
  // library's own, non-const; the hook merely hands it over as const.)
  server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!hostAllowed(req.get_header_value("Host"))) {
      error(res, 421, "Host '" + req.get_header_value("Host").substr(0, 100) +
                          "' is not this ground station's (ground.yaml allowed_hosts)");
      return httplib::Server::HandlerResponse::Handled;
    }
    auto& headers = const_cast<httplib::Request&>(req).headers;  // a case-insensitive multimap
    bool brotli = false, gzip = false;
    for (auto [it, end] = headers.equal_range("Accept-Encoding"); it != end; ++it) {
      brotli = brotli || it->second.find("br") != std::string::npos;
      gzip = gzip || it->second.find("gzip") != std::string::npos;
    }
    if (brotli) {
      headers.erase("Accept-Encoding");
      if (gzip) headers.emplace("Accept-Encoding", "gzip");
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
}

void WebServer::routePage() {
  const auto index = params_.web_root / "index.html";
  server_->Get("/", [this, index](const httplib::Request&, httplib::Response& res) {
    std::ifstream in(index, std::ios::binary);
    if (!in) return error(res, 500, "index.html missing from the web root");
    std::string page(std::istreambuf_iterator<char>(in), {});
    // The page reads its command token from here; other sites' pages cannot read this response.
    const auto head = page.find("<head>");
    if (head != std::string::npos)
      page.insert(head + 6, "\n<meta name=\"swap-csrf\" content=\"" + csrf_token_ + "\">");
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Frame-Options", "DENY");
    res.set_content(page, "text/html; charset=utf-8");
  });
}

void WebServer::routeApi() {
  auto& s = *server_;
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(toJson(view_.state(std::chrono::steady_clock::now())), "application/json");
  });
  s.Get("/api/map", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(view_.mapJson(), "application/json");
  });
  s.Get("/api/meshes", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(view_.meshesJson(), "application/json");
  });
}

void WebServer::routeEvents() {
  server_->Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    // Each stream holds one of the server's threads for as long as the page is open.
    if (event_streams_.fetch_add(1) >= params_.max_event_streams) {
      event_streams_.fetch_sub(1);
      res.set_header("Retry-After", "5");
      return error(res, 503, "too many open event streams (" + std::to_string(params_.max_event_streams) +
                                 "): close another page of this ground station");
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider("text/event-stream", [this](size_t, httplib::DataSink& sink) {
      // One provider call per client, looping here: each change is sent as it happens, at most
      // five times a second (vehicle states come at 10 Hz and more).
      Versions seen{~0ULL, ~0ULL, ~0ULL};
      while (!view_.closed() && sink.is_writable()) {
        const auto now = view_.waitForChange(seen, std::chrono::seconds(params_.keepalive_s));
        std::string chunk;
        if (now != seen) {
          chunk = "event: change\ndata: " +
                  toJson(json{{"state", now.state}, {"map", now.map}, {"meshes", now.meshes}}) + "\n\n";
          seen = now;
        } else {
          chunk = ": keepalive\n\n";
        }
        if (!sink.write(chunk.data(), chunk.size())) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
      sink.done();
      return true;
    }, [this](bool) { event_streams_.fetch_sub(1); });
  });
}

void WebServer::routeCommand() {
  server_->Post("/api/command", [this](const httplib::Request& req, httplib::Response& res) {
    const auto origin = req.get_header_value("Origin");
    if (!origin.empty() && origin != "http://" + req.get_header_value("Host"))
      return error(res, 403, "a command from another site's page (Origin " + origin.substr(0, 100) + ")");
    if (req.get_header_value("X-Swap-CSRF") != csrf_token_)
      return error(res, 403, "a command without this page's token (X-Swap-CSRF): reload the page");
    std::string why;
    const auto command = parseCommandBody(req.body, why);
    if (!command) return error(res, 400, why);
    const auto outcome = send_command_(*command);
    if (outcome.http_status != 200) return error(res, outcome.http_status, outcome.reason);
    spdlog::info("command {} from the web page: {}{}", *command, outcome.accepted ? "accepted" : "rejected: ",
                 outcome.accepted ? "" : outcome.reason);
    res.set_content(toJson(json{{"command", *command}, {"command_id", outcome.command_id},
                                {"accepted", outcome.accepted}, {"reason", outcome.reason}, {"issuer", outcome.issuer}}),
                    "application/json");
  });
}

void WebServer::handleErrors() {
  auto& s = *server_;
  // Unknown paths and wrong methods: a JSON 404/405 instead of the library's empty page.
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.status == 404) error(res, 404, "no such path: " + req.path.substr(0, 200));
    else if (res.status == 413) error(res, 413, "request body too large");
    else if (res.body.empty()) error(res, res.status, "request refused");
  });
  s.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("http {} {}: {}", req.method, req.path.substr(0, 200), what);
    error(res, 500, "internal error");
  });
}

bool WebServer::hostAllowed(const std::string& host) const {
  const auto name = hostName(host);
  if (name.empty()) return false;  // HTTP/1.1 requires a Host
  static const char* loopback[] = {"localhost", "127.0.0.1", "[::1]"};
  for (const char* l : loopback)
    if (name == l) return true;
  if (name == hostName(params_.bind_address)) return true;
  for (const auto& allowed : params_.allowed_hosts)
    if (name == hostName(allowed)) return true;
  return false;
}

WebServer::~WebServer() {
  view_.close();  // ends the event streams, so stop() can join their threads
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace swap::ground
