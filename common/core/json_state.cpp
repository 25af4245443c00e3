#include "core/json_state.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace swap::core {

JsonField JsonField::operator[](const char* key) const {
  if (!j_.is_object()) fail("must be an object");
  const auto it = j_.find(key);
  if (it == j_.end()) throw StateFileError(path_ + "." + key + ": missing");
  return JsonField(*it, path_ + "." + key);
}

std::size_t JsonField::size(std::size_t expected) const {
  if (!j_.is_array()) fail("must be an array");
  if (j_.size() > kMaxEntries) fail("more than " + std::to_string(kMaxEntries) + " entries");
  if (expected && j_.size() != expected) fail("must have " + std::to_string(expected) + " entries");
  return j_.size();
}

double JsonField::number() const {
  if (!j_.is_number()) fail("must be a number");
  const double v = j_.get<double>();
  if (!std::isfinite(v)) fail("must be finite");
  return v;
}

uint64_t JsonField::count(uint64_t max) const {
  if (!j_.is_number_unsigned() && !(j_.is_number_integer() && j_.get<int64_t>() >= 0))
    fail("must be a whole number >= 0");
  const auto v = j_.get<uint64_t>();
  if (v > max) fail("must be <= " + std::to_string(max));
  return v;
}

bool JsonField::boolean() const {
  if (!j_.is_boolean()) fail("must be true or false");
  return j_.get<bool>();
}

std::string JsonField::text() const {
  if (!j_.is_string()) fail("must be a string");
  return j_.get<std::string>();
}

nlohmann::json parseJson(const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number beyond a double
    throw StateFileError(std::string("not JSON: ") + e.what());
  }
}

void checkFormat(const JsonField& root, const char* format, uint64_t version) {
  if (root["format"].text() != format) root["format"].fail(std::string("must be '") + format + "'");
  const auto v = root["version"].count();
  if (v != version) root["version"].fail(std::to_string(v) + " is not the supported " + std::to_string(version));
}

std::optional<std::string> readStateFile(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw StateFileError(path + ": " + ec.message());
  if (size > max_bytes) throw StateFileError(path + ": " + std::to_string(size) + " bytes is more than this file can be");
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw StateFileError(path + ": cannot read");
  return text.str();
}

}  // namespace swap::core
