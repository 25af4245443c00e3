// Reading persisted JSON state (checkpoints) strictly: every error names the file and the path
// of the first bad field (`checkpoint.mission.semantics[3].phase: unknown value 'x'`), sizes are
// bounded, numbers must be finite. Shared by every service that persists JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace swap::core {

/// A state file that cannot be read; the message names the file and the first bad field.
struct StateFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One value of a parsed document with its path, for typed reads that throw StateFileError.
class JsonField {
 public:
  static constexpr std::size_t kMaxEntries = 50'000'000;  ///< any one array

  JsonField(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {}
  /// The member `key` of an object; missing is an error.
  JsonField operator[](const char* key) const;
  JsonField at(std::size_t i) const { return JsonField(j_[i], path_ + "[" + std::to_string(i) + "]"); }
  /// Entries of an array (at most kMaxEntries; exactly `expected` unless 0).
  std::size_t size(std::size_t expected = 0) const;
  double number() const;  ///< finite
  uint64_t count(uint64_t max = UINT64_MAX) const;
  bool boolean() const;
  std::string text() const;
  /// An enum written as `name(value)`, one of the first `values` values.
  template <class E, class Name>
  E choice(int values, Name name) const {
    const auto t = text();
    for (int i = 0; i < values; ++i)
      if (name(static_cast<E>(i)) == t) return static_cast<E>(i);
    fail("unknown value '" + t + "'");
  }
  [[noreturn]] void fail(const std::string& what) const { throw StateFileError(path_ + ": " + what); }
  const std::string& path() const { return path_; }

 private:
  const nlohmann::json& j_;
  std::string path_;
};

/// Parses JSON text; StateFileError ("not JSON: ...") if it is not.
nlohmann::json parseJson(const std::string& text);
/// Checks `format` and `version` of a state document.
void checkFormat(const JsonField& root, const char* format, uint64_t version);
/// The contents of a state file, nullopt if there is none; StateFileError if it is larger than
/// `max_bytes` or unreadable.
std::optional<std::string> readStateFile(const std::string& path, std::size_t max_bytes);

/// `decode(contents)` of a state file, nullopt if there is none; a StateFileError of the decoder
/// gets the file's name in front.
template <class Decode>
auto loadStateFile(const std::string& path, std::size_t max_bytes, Decode decode)
    -> std::optional<decltype(decode(std::string()))> {
  const auto text = readStateFile(path, max_bytes);
  if (!text) return std::nullopt;
  try {
    return decode(*text);
  } catch (const StateFileError& e) {
    throw StateFileError(path + ": " + e.what());
  }
}

}  // namespace swap::core
