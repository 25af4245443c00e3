#pragma once
// Declared, validated service configuration read from YAML.
//
// A service reads its parameters through a Config, naming each key with its type, range and
// (optionally) default. Every problem - a malformed file, a missing key, a value of the wrong
// type or out of range, a key nobody declared - is a ConfigError whose message names the file
// and the key, so a bad config stops the service at start, never mid-flight.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace swap::core {

/// A configuration problem; what() is one line: "<file>: key '<key>': <problem>".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& problem);
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// Inclusive numeric range for a parameter.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

/// One YAML document with typed, range-checked accessors. Keys are dotted paths ("camera.hfov_deg").
class Config {
 public:
  /// Parses a file; throws ConfigError (key "") when it cannot be read or is not valid YAML.
  static Config fromFile(const std::filesystem::path& file);
  /// Parses YAML text; `origin` names it in error messages.
  static Config fromString(const std::string& yaml, const std::string& origin = "<string>");

  Config(const Config&);
  Config& operator=(const Config&);
  ~Config();

  const std::string& origin() const { return origin_; }
  bool has(const std::string& key) const;

  double getDouble(const std::string& key, Range range = {}) const;
  double getDouble(const std::string& key, double fallback, Range range = {}) const;
  int64_t getInt(const std::string& key, Range range = {}) const;
  int64_t getInt(const std::string& key, int64_t fallback, Range range = {}) const;
  /// A whole number >= 0 that fits 32 bits (a count); its range is the parameter's validate()'s.
  uint32_t getCount(const std::string& key) const;
  /// A whole number that fits an int; its range is the parameter's validate()'s.
  int getWhole(const std::string& key) const;
  bool getBool(const std::string& key) const;
  bool getBool(const std::string& key, bool fallback) const;
  std::string getString(const std::string& key) const;
  std::string getString(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string getChoice(const std::string& key, const std::vector<std::string>& choices,
                        std::optional<std::string> fallback = std::nullopt) const;
  std::vector<double> getDoubles(const std::string& key, size_t count, Range range = {}) const;
  /// A list of strings (`[a, b]`); `fallback` when the key is absent.
  std::vector<std::string> getStrings(const std::string& key, const std::vector<std::string>& fallback) const;

  /// Throws for the first key present in the file that no accessor asked for (typos).
  void rejectUnknownKeys() const;
  /// Sets `key` to the YAML scalar `value` as if the file said so (a command-line option such
  /// as `--duration 60` for `duration_s`): the accessors check it as any other value, and an
  /// error about it names `source` instead of the file. With a `list_separator`, `value` is a
  /// list (`--gimbal -90:30` sets `[-90, 30]`).
  void override(const std::string& key, const std::string& value, const std::string& source,
                char list_separator = 0);

  /// Throws a ConfigError for `key` with this file's name (for cross-key checks).
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

 private:
  Config(std::unique_ptr<YAML::Node> root, std::string origin);
  std::optional<YAML::Node> find(const std::string& key) const;
  template <typename T>
  T scalar(const std::string& key, const char* type_name) const;

  std::unique_ptr<YAML::Node> root_;
  std::string origin_;
  mutable std::set<std::string> used_;
  std::map<std::string, std::string> overridden_;  // key -> the option that set it
};

/// The environment variable `name`, or `fallback` when it is unset or empty.
std::string envOr(const char* name, const std::string& fallback);

/// A service's short name: "swap_mapping" -> "mapping" (its config file, its default identity).
std::string serviceShortName(const std::string& service_name);

/// Where a service's config file is looked for, first hit wins: the explicit path (command
/// line), $SWAP_<NAME>_CONFIG, /etc/swap/<name>.yaml (installed binaries), dataDir()/<name>.yaml.
std::filesystem::path resolveConfigPath(const std::string& service_name,
                                        const std::optional<std::filesystem::path>& explicit_path);

/// swap's read-only data (default configs, DDS profiles, worlds): $SWAP_DATA_DIR, else
/// <directory of the executable>/../share/swap, resolved at run time. Installed that is
/// /usr/share/swap; in a build tree, a link to the source tree's config/.
std::filesystem::path dataDir();

/// A data file: `relative` under /etc/swap if present there (a site override), else under dataDir().
std::filesystem::path dataFile(const std::filesystem::path& relative);

/// A data path given by the user (a world file): as given if absolute or present relative to the
/// working directory, else dataFile(path).
std::filesystem::path resolveDataPath(const std::filesystem::path& path);

/// Whether /etc/swap counts (installed binaries): not for a build tree (its data dir is a link to
/// the source's config/) nor with $SWAP_DATA_DIR set, so tests never read a package's conffiles.
bool siteConfigApplies();

}  // namespace swap::core
