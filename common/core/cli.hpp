// Command lines: CLI11 with swap's exit codes. Link CLI11::CLI11 where this is included.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace swap::core {

/// Exit code of a usage error, as of a config error: the command line is fixed, not retried.
constexpr int kExitUsage = 2;

/// A finite number > 0 (CLI11's PositiveNumber quotes a 300-digit bound in its message).
inline CLI::Validator positiveNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v)) return "'" + text + "' is not a finite number";
        return v > 0 ? std::string() : "must be > 0 (got " + text + ")";
      },
      "> 0");
}

/// A finite number >= 0.
inline CLI::Validator nonNegativeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v)) return "'" + text + "' is not a finite number";
        return v >= 0 ? std::string() : "must be >= 0 (got " + text + ")";
      },
      ">= 0");
}

/// Parses arguments given as a vector (without the program name), as the offline modes' tests
/// do; throws CLI::ParseError (CLI::CallForHelp for --help).
inline void parseArguments(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  app.parse(reversed);
}

/// Parses; on --help (help printed) returns 0, on a usage error (message printed) kExitUsage,
/// and nullopt when the program goes on.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  // One line that names the program, as the services' config errors do.
  app.failure_message([](const CLI::App* failed, const CLI::Error& e) {
    std::string name = failed->get_name();
    for (const CLI::App* parent = failed->get_parent(); parent; parent = parent->get_parent())
      name = parent->get_name() + " " + name;
    return name + ": " + e.what() + " (run with --help for usage)\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace swap::core
