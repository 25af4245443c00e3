#include "sim/metrics.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace swap::sim {
std::string jsonQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

void MetricsLog::writeCsv(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "t,coverage_percent,distance_m,collisions\n" << std::fixed;
  for (const auto& s : samples_)
    out << std::setprecision(3) << s.t_s << ',' << std::setprecision(4) << 100.0 * s.coverage_fraction << ','
        << std::setprecision(3) << s.distance_m << ',' << s.collisions << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::string summaryJson(const RunSummary& s) {
  std::ostringstream js;
  js << std::setprecision(6);
  js << "{\n  \"world\": " << jsonQuote(s.world) << ",\n  \"path\": " << jsonQuote(s.path)
     << ",\n  \"mode\": " << jsonQuote(s.mode) << ",\n  \"completed\": " << (s.completed ? "true" : "false")
     << ",\n  \"duration_s\": " << s.duration_s << ",\n  \"distance_m\": " << s.distance_m
     << ",\n  \"collisions\": " << s.collisions
     << ",\n  \"start_in_collision\": " << (s.start_in_collision ? "true" : "false")
     << ",\n  \"coverage_percent\": " << 100.0 * s.coverage_fraction << ",\n  \"camera_frames\": " << s.camera_frames
     << ",\n  \"camera_rate_hz\": " << s.camera_rate_hz << ",\n  \"l_max_m\": " << s.l_max_m
     << ",\n  \"seed\": " << s.seed << ",\n  \"semantics\": [";
  for (size_t i = 0; i < s.semantics.size(); ++i) {
    const auto& sem = s.semantics[i];
    const auto it = s.per_semantic.find(sem.id);
    const double frac = it == s.per_semantic.end() ? 0.0 : it->second.fraction();
    js << (i ? "," : "") << "\n    {\"id\": " << sem.id << ", \"class\": " << jsonQuote(sem.semantic_class)
       << ", \"object\": " << jsonQuote(sem.object_name) << ", \"area_m2\": " << sem.area_m2
       << ", \"coverage_percent\": " << 100.0 * frac << "}";
  }
  js << "\n  ]\n}\n";
  return js.str();
}

void writeSummaryJson(const RunSummary& s, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << summaryJson(s);
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace swap::sim
