#include "core/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>

namespace swap::core {

namespace {

std::string formatRange(Range r) {
  std::ostringstream s;
  s << "[" << r.min << ", " << r.max << "]";
  return s.str();
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void collectLeafKeys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const auto key = kv.first.as<std::string>();
      collectLeafKeys(kv.second, prefix.empty() ? key : prefix + "." + key, out);
    }
  } else {
    out.push_back(prefix);
  }
}

}  // namespace

ConfigError::ConfigError(const std::string& file, const std::string& key, const std::string& problem)
    : std::runtime_error(key.empty() ? file + ": " + problem : file + ": key '" + key + "': " + problem),
      key_(key) {}

Config::Config(std::unique_ptr<YAML::Node> root, std::string origin)
    : root_(std::move(root)), origin_(std::move(origin)) {}
Config::Config(const Config& o)
    : root_(std::make_unique<YAML::Node>(YAML::Clone(*o.root_))),
      origin_(o.origin_),
      used_(o.used_),
      overridden_(o.overridden_) {}
Config& Config::operator=(const Config& o) {
  if (this != &o) {
    root_ = std::make_unique<YAML::Node>(YAML::Clone(*o.root_));
    origin_ = o.origin_;
    used_ = o.used_;
    overridden_ = o.overridden_;
  }
  return *this;
}
Config::~Config() = default;

Config Config::fromString(const std::string& yaml, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, "", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(origin, "", "top level must be a mapping of keys to values");
  return Config(std::make_unique<YAML::Node>(root), origin);
}

Config Config::fromFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), "", "cannot open config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromString(buffer.str(), file.string());
}

std::optional<YAML::Node> Config::find(const std::string& key) const {
  // Dotted path lookup; YAML::Node assignment rebinds, so walk with fresh nodes.
  std::function<std::optional<YAML::Node>(const YAML::Node&, size_t)> walk =
      [&](const YAML::Node& node, size_t pos) -> std::optional<YAML::Node> {
    const auto dot = key.find('.', pos);
    const auto part = key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (!node.IsMap()) return std::nullopt;
    const YAML::Node child = node[part];
    if (!child.IsDefined()) return std::nullopt;
    if (dot == std::string::npos) return child;
    return walk(child, dot + 1);
  };
  return walk(*root_, 0);
}

bool Config::has(const std::string& key) const { return find(key).has_value(); }

void Config::fail(const std::string& key, const std::string& problem) const {
  const auto it = overridden_.find(key);
  throw ConfigError(it == overridden_.end() ? origin_ : "command line " + it->second, key, problem);
}

void Config::override(const std::string& key, const std::string& value, const std::string& source,
                      char list_separator) {
  // yaml-cpp handles alias each other and `a = b` rebinds, so only ever assign through operator[].
  std::function<void(YAML::Node, size_t)> set = [&](YAML::Node node, size_t pos) {
    const auto dot = key.find('.', pos);
    const auto part = key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (dot == std::string::npos) {
      if (list_separator == 0) {
        node[part] = value;
        return;
      }
      YAML::Node list(YAML::NodeType::Sequence);
      for (size_t from = 0;;) {
        const auto end = value.find(list_separator, from);
        list.push_back(value.substr(from, end == std::string::npos ? std::string::npos : end - from));
        if (end == std::string::npos) break;
        from = end + 1;
      }
      node[part] = list;
      return;
    }
    if (!node[part].IsMap()) node[part] = YAML::Node(YAML::NodeType::Map);
    set(node[part], dot + 1);
  };
  if (!root_->IsMap()) *root_ = YAML::Node(YAML::NodeType::Map);
  set(*root_, 0);
  overridden_[key] = source;
}

template <typename T>
T Config::scalar(const std::string& key, const char* type_name) const {
  used_.insert(key);
  const auto node = find(key);
  if (!node) fail(key, "missing (required)");
  if (!node->IsScalar()) fail(key, std::string("must be a ") + type_name);
  try {
    return node->as<T>();
  } catch (const YAML::Exception&) {
    fail(key, std::string("must be a ") + type_name + " (got '" + node->Scalar() + "')");
  }
}

double Config::getDouble(const std::string& key, Range range) const {
  const double v = scalar<double>(key, "number");
  if (!std::isfinite(v)) fail(key, "must be finite");
  if (v < range.min || v > range.max)
    fail(key, "must be in " + formatRange(range) + " (got " + find(key)->Scalar() + ")");
  return v;
}

double Config::getDouble(const std::string& key, double fallback, Range range) const {
  used_.insert(key);
  return has(key) ? getDouble(key, range) : fallback;
}

int64_t Config::getInt(const std::string& key, Range range) const {
  const auto v = scalar<int64_t>(key, "whole number");
  if (static_cast<double>(v) < range.min || static_cast<double>(v) > range.max)
    fail(key, "must be in " + formatRange(range) + " (got " + std::to_string(v) + ")");
  return v;
}

int64_t Config::getInt(const std::string& key, int64_t fallback, Range range) const {
  used_.insert(key);
  return has(key) ? getInt(key, range) : fallback;
}

uint32_t Config::getCount(const std::string& key) const {
  return static_cast<uint32_t>(getInt(key, {0, 4294967295.0}));
}

int Config::getWhole(const std::string& key) const {
  return static_cast<int>(getInt(key, {-2147483648.0, 2147483647.0}));
}

bool Config::getBool(const std::string& key) const { return scalar<bool>(key, "boolean (true/false)"); }

bool Config::getBool(const std::string& key, bool fallback) const {
  used_.insert(key);
  return has(key) ? getBool(key) : fallback;
}

std::string Config::getString(const std::string& key) const { return scalar<std::string>(key, "string"); }

std::string Config::getString(const std::string& key, const std::string& fallback) const {
  used_.insert(key);
  return has(key) ? getString(key) : fallback;
}

std::string Config::getChoice(const std::string& key, const std::vector<std::string>& choices,
                              std::optional<std::string> fallback) const {
  used_.insert(key);
  if (!has(key) && fallback) return *fallback;
  const auto v = getString(key);
  for (const auto& c : choices)
    if (lower(v) == lower(c)) return c;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "must be one of " + list + " (got '" + v + "')");
}

std::vector<double> Config::getDoubles(const std::string& key, size_t count, Range range) const {
  used_.insert(key);
  const auto node = find(key);
  if (!node) fail(key, "missing (required)");
  if (!node->IsSequence() || node->size() != count)
    fail(key, "must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (const auto& item : *node) {
    double v = 0;
    try {
      v = item.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a list of numbers (got '" + item.Scalar() + "')");
    }
    if (!std::isfinite(v) || v < range.min || v > range.max)
      fail(key, "every element must be in " + formatRange(range) + " (got " + item.Scalar() + ")");
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> Config::getStrings(const std::string& key, const std::vector<std::string>& fallback) const {
  used_.insert(key);
  const auto node = find(key);
  if (!node || node->IsNull()) return fallback;
  if (!node->IsSequence()) fail(key, "must be a list of strings ([a, b])");
  std::vector<std::string> out;
  for (const auto& item : *node) {
    if (!item.IsScalar()) fail(key, "must be a list of strings ([a, b])");
    out.push_back(item.Scalar());
  }
  return out;
}

void Config::rejectUnknownKeys() const {
  std::vector<std::string> keys;
  collectLeafKeys(*root_, "", keys);
  for (const auto& k : keys) {
    if (k.empty()) continue;
    bool known = used_.count(k) > 0;
    // A key whose whole subtree was consumed as a list or a parent prefix counts as known.
    for (auto prefix = k; !known && prefix.find('.') != std::string::npos;) {
      prefix = prefix.substr(0, prefix.rfind('.'));
      known = used_.count(prefix) > 0;
    }
    if (!known) fail(k, "unknown key (misspelt, or not a parameter of this service)");
  }
}

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

std::string serviceShortName(const std::string& service_name) {
  return service_name.rfind("swap_", 0) == 0 ? service_name.substr(5) : service_name;
}

std::filesystem::path dataDir() {
  if (const auto env = envOr("SWAP_DATA_DIR", ""); !env.empty()) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "/usr/share/swap";
  return (exe.parent_path() / ".." / "share" / "swap").lexically_normal();
}

bool siteConfigApplies() {
  // A build tree's data dir is a link to the source tree's config/, and $SWAP_DATA_DIR is an
  // explicit choice: neither should pick up an installed package's /etc/swap.
  if (!envOr("SWAP_DATA_DIR", "").empty()) return false;
  std::error_code ec;
  return !std::filesystem::is_symlink(dataDir(), ec);
}

std::filesystem::path dataFile(const std::filesystem::path& relative) {
  const auto etc = std::filesystem::path("/etc/swap") / relative;
  if (siteConfigApplies() && std::filesystem::exists(etc)) return etc;
  return dataDir() / relative;
}

std::filesystem::path resolveDataPath(const std::filesystem::path& path) {
  if (path.is_absolute() || std::filesystem::exists(path)) return path;
  return dataFile(path);
}

std::filesystem::path resolveConfigPath(const std::string& service_name,
                                        const std::optional<std::filesystem::path>& explicit_path) {
  if (explicit_path) return *explicit_path;
  const auto short_name = serviceShortName(service_name);
  std::string env_name = "SWAP_";
  for (char c : short_name) env_name += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (const auto env = envOr((env_name + "_CONFIG").c_str(), ""); !env.empty()) return env;
  return dataFile(short_name + ".yaml");
}

}  // namespace swap::core
