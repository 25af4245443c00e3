// The HTTP side over a real socket (cpp-httplib's client against WebServer on a free port).
#include "ground/web_server.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <fstream>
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

}  // namespace
}  // namespace swap::ground
