#pragma once
// How the supervisor writes numbers and foreign text into its reasons and events.

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "supervisor/mission_types.hpp"

namespace swap::supervisor {

/// "12.3 s": three significant digits.
inline std::string seconds(double s) {
  std::ostringstream out;
  out.precision(3);
  out << s << " s";
  return out.str();
}

/// "97.9 %", floored: 97.99 % is not "98.0 %".
inline std::string percent(double share) {
  std::ostringstream out;
  out << std::fixed;
  out.precision(1);
  out << std::floor(1000.0 * share + 1e-9) / 10.0 << " %";
  return out.str();
}

/// Text from another process, for events and reasons: printable ASCII and bounded (a control
/// character or a UTF-8 sequence cut short would make the checkpoint's JSON invalid); each byte
/// of a multi-byte character becomes a '?'.
inline std::string boundedText(const std::string& text, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && out.size() < max; ++i)
    out += text[i] >= 0x20 && text[i] < 0x7f ? text[i] : '?';
  return out;
}

inline double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

inline bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace swap::supervisor
