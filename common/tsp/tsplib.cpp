#include "tsp/tsplib.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace swap::tsp {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
  return s;
}

std::vector<std::string> tokens(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  std::string tok;
  while (in >> tok) out.push_back(tok);
  return out;
}

enum class Section { kNone, kNodeCoords, kEdgeWeights, kSkipped };

bool isSectionKey(const std::string& key) { return key.size() > 8 && key.compare(key.size() - 8, 8, "_SECTION") == 0; }

/// Data lines start with a number; keyword lines start with a letter.
bool looksLikeData(const std::string& line) {
  const char ch = line[0];
  return std::isdigit(static_cast<unsigned char>(ch)) || ch == '-' || ch == '+' || ch == '.';
}

class Parser {
 public:
  Parser(const std::string& text, std::string source) : text_(text), source_(std::move(source)) {}

  TsplibInstance parse() {
    std::istringstream in(text_);
    std::string raw;
    Section section = Section::kNone;
    bool saw_eof = false;
    while (std::getline(in, raw)) {
      ++line_no_;
      const std::string line = trim(raw);
      if (line.empty()) continue;
      if (upper(line) == "EOF") {
        saw_eof = true;
        break;
      }
      if (looksLikeData(line)) {
        switch (section) {
          case Section::kNodeCoords:
            nodeLine(line);
            break;
          case Section::kEdgeWeights:
            weightLine(line);
            break;
          case Section::kSkipped:
            break;
          case Section::kNone:
            fail("number outside a data section: '" + line + "'");
        }
        continue;
      }
      const auto colon = line.find(':');
      key_ = upper(trim(colon == std::string::npos ? tokens(line).front() : line.substr(0, colon)));
      const std::string value = colon == std::string::npos ? "" : trim(line.substr(colon + 1));
      if (isSectionKey(key_)) {
        section = beginSection(key_);
      } else {
        section = Section::kNone;
        specification(key_, value);
      }
    }
    (void)saw_eof;  // EOF is optional in practice
    key_.clear();
    return finish();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    std::string where = source_;
    if (line_no_ > 0) where += ":" + std::to_string(line_no_);
    if (!key_.empty()) where += ": " + key_;
    throw TsplibError(where + ": " + what);
  }

  double number(const std::string& tok) const {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
      fail("'" + tok + "' is not a finite number");
    }
    return v;
  }

  void specification(const std::string& key, const std::string& value) {
    if (key == "NAME") {
      inst_.name = value;
    } else if (key == "COMMENT") {
      inst_.comment += (inst_.comment.empty() ? "" : "; ") + value;
    } else if (key == "TYPE") {
      const std::string type = upper(tokens(value).empty() ? "" : tokens(value).front());
      if (type == "ATSP") fail("asymmetric instances (ATSP) are not supported");
      if (type != "TSP") fail("unsupported problem type '" + value + "' (only TSP)");
    } else if (key == "DIMENSION") {
      const double v = number(value);
      if (v < 0 || v != std::floor(v)) fail("'" + value + "' is not a non-negative integer");
      if (v > static_cast<double>(DistanceMatrix::kMaxNodes)) {
        fail(value + " nodes exceed the limit of " + std::to_string(DistanceMatrix::kMaxNodes));
      }
      inst_.dimension = static_cast<std::size_t>(v);
      have_dimension_ = true;
    } else if (key == "EDGE_WEIGHT_TYPE") {
      inst_.edge_weight_type = upper(value);
      static const char* kSupported[] = {"EUC_2D", "EUC_3D", "CEIL_2D", "MAN_2D", "MAX_2D", "ATT", "GEO", "EXPLICIT"};
      if (std::find(std::begin(kSupported), std::end(kSupported), inst_.edge_weight_type) == std::end(kSupported)) {
        fail("unsupported edge weight type '" + value + "'");
      }
    } else if (key == "EDGE_WEIGHT_FORMAT") {
      inst_.edge_weight_format = upper(value);
      if (inst_.edge_weight_format == "FUNCTION") return;  // implied by the coordinate types
      if (expectedWeights(inst_.edge_weight_format, 1) < 0) fail("unsupported edge weight format '" + value + "'");
    } else if (key == "NODE_COORD_TYPE") {
      const std::string t = upper(value);
      if (t != "TWOD_COORDS" && t != "THREED_COORDS" && t != "NO_COORDS")
        fail("unknown node coordinate type '" + value + "'");
    } else if (key == "DISPLAY_DATA_TYPE" || key == "CAPACITY") {
      // Irrelevant for distances.
    } else {
      fail("unknown keyword");
    }
  }

  Section beginSection(const std::string& key) {
    if (key == "NODE_COORD_SECTION") {
      requireDimension();
      if (!inst_.coords.empty() || !coord_seen_.empty()) fail("section appears twice");
      inst_.coords.assign(inst_.dimension, {0.0, 0.0, 0.0});
      coord_seen_.assign(inst_.dimension, 0);
      coords_read_ = 0;
      return Section::kNodeCoords;
    }
    if (key == "EDGE_WEIGHT_SECTION") {
      requireDimension();
      if (inst_.edge_weight_type != "EXPLICIT") fail("EDGE_WEIGHT_TYPE must be EXPLICIT before this section");
      if (inst_.edge_weight_format.empty()) fail("EDGE_WEIGHT_FORMAT must be given before this section");
      if (weights_started_) fail("section appears twice");
      weights_started_ = true;
      expected_weights_ = expectedWeights(inst_.edge_weight_format, inst_.dimension);
      return Section::kEdgeWeights;
    }
    if (key == "DISPLAY_DATA_SECTION" || key == "FIXED_EDGES_SECTION" || key == "TOUR_SECTION") {
      return Section::kSkipped;
    }
    fail("unsupported section");
  }

  void requireDimension() const {
    if (!have_dimension_) fail("DIMENSION must be given before this section");
  }

  /// Number of weights for a format, or -1 if unknown. Column-wise formats of a symmetric
  /// matrix list the same numbers as the opposite row-wise format.
  static long long expectedWeights(const std::string& fmt, std::size_t n) {
    const auto nn = static_cast<long long>(n);
    if (fmt == "FULL_MATRIX") return nn * nn;
    if (fmt == "UPPER_ROW" || fmt == "LOWER_ROW" || fmt == "UPPER_COL" || fmt == "LOWER_COL") return nn * (nn - 1) / 2;
    if (fmt == "UPPER_DIAG_ROW" || fmt == "LOWER_DIAG_ROW" || fmt == "UPPER_DIAG_COL" || fmt == "LOWER_DIAG_COL") {
      return nn * (nn + 1) / 2;
    }
    return -1;
  }

  void nodeLine(const std::string& line) {
    const auto tok = tokens(line);
    const std::size_t dims = inst_.edge_weight_type == "EUC_3D" ? 3 : 2;
    if (tok.size() != dims + 1) {
      fail("expected 'index x y" + std::string(dims == 3 ? " z" : "") + "', got '" + line + "'");
    }
    const double idx = number(tok[0]);
    if (idx != std::floor(idx) || idx < 1 || idx > static_cast<double>(inst_.dimension)) {
      fail("node index " + tok[0] + " is not in 1.." + std::to_string(inst_.dimension));
    }
    const auto i = static_cast<std::size_t>(idx) - 1;
    if (coord_seen_[i]) fail("node " + tok[0] + " given twice");
    coord_seen_[i] = 1;
    ++coords_read_;
    for (std::size_t k = 0; k < dims; ++k) inst_.coords[i][k] = number(tok[k + 1]);
  }

  void weightLine(const std::string& line) {
    for (const auto& tok : tokens(line)) {
      const double w = number(tok);
      if (static_cast<long long>(weights_.size()) >= expected_weights_) {
        fail("more than the " + std::to_string(expected_weights_) + " weights that " + inst_.edge_weight_format +
             " with DIMENSION " + std::to_string(inst_.dimension) + " needs");
      }
      weights_.push_back(w);
    }
  }

  DistanceMatrix explicitMatrix() {
    const std::size_t n = inst_.dimension;
    const std::string& fmt = inst_.edge_weight_format;
    if (!weights_started_) fail("EDGE_WEIGHT_SECTION is missing");
    if (static_cast<long long>(weights_.size()) != expected_weights_) {
      fail("EDGE_WEIGHT_SECTION has " + std::to_string(weights_.size()) + " weights, " + fmt + " with DIMENSION " +
           std::to_string(n) + " needs " + std::to_string(expected_weights_));
    }
    std::vector<double> m(n * n, 0.0);
    std::size_t next = 0;
    if (fmt == "FULL_MATRIX") {
      m = weights_;
    } else {
      const bool lower = fmt == "LOWER_ROW" || fmt == "LOWER_DIAG_ROW" || fmt == "UPPER_COL" || fmt == "UPPER_DIAG_COL";
      const bool diag = fmt.find("DIAG") != std::string::npos;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t from = lower ? 0 : (diag ? i : i + 1);
        const std::size_t to = lower ? (diag ? i + 1 : i) : n;
        for (std::size_t j = from; j < to; ++j) m[i * n + j] = m[j * n + i] = weights_[next++];
      }
    }
    try {
      return DistanceMatrix(n, std::move(m), 0.0);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }

  DistanceMatrix coordinateMatrix() {
    const std::size_t n = inst_.dimension;
    if (coord_seen_.empty()) fail("NODE_COORD_SECTION is missing");
    if (coords_read_ != n) {
      fail("NODE_COORD_SECTION has " + std::to_string(coords_read_) + " nodes, DIMENSION is " + std::to_string(n));
    }
    const auto& c = inst_.coords;
    const std::string& t = inst_.edge_weight_type;
    std::vector<std::array<double, 2>> geo;  // (latitude, longitude) in radians
    if (t == "GEO") {
      // TSPLIB: coordinates are DDD.MM (degrees, minutes); PI as the spec prints it. The
      // degrees are truncated, as the reference code (and Concorde, LKH) does.
      const double pi = 3.141592;
      auto rad = [pi](double x) {
        const double deg = std::trunc(x);
        const double min = x - deg;
        return pi * (deg + 5.0 * min / 3.0) / 180.0;
      };
      for (const auto& p : c) geo.push_back({rad(p[0]), rad(p[1])});
    }
    auto dist = [&](std::size_t i, std::size_t j) -> double {
      const double dx = c[i][0] - c[j][0];
      const double dy = c[i][1] - c[j][1];
      const double dz = c[i][2] - c[j][2];
      if (t == "EUC_2D") return static_cast<double>(tsplibNint(std::sqrt(dx * dx + dy * dy)));
      if (t == "EUC_3D") return static_cast<double>(tsplibNint(std::sqrt(dx * dx + dy * dy + dz * dz)));
      if (t == "CEIL_2D") return std::ceil(std::sqrt(dx * dx + dy * dy));
      if (t == "MAN_2D") return static_cast<double>(tsplibNint(std::abs(dx) + std::abs(dy)));
      if (t == "MAX_2D") {
        return static_cast<double>(std::max(tsplibNint(std::abs(dx)), tsplibNint(std::abs(dy))));
      }
      if (t == "ATT") {
        const double r = std::sqrt((dx * dx + dy * dy) / 10.0);
        const auto tij = static_cast<double>(tsplibNint(r));
        return tij < r ? tij + 1.0 : tij;
      }
      // GEO
      const double rrr = 6378.388;
      const double q1 = std::cos(geo[i][1] - geo[j][1]);
      const double q2 = std::cos(geo[i][0] - geo[j][0]);
      const double q3 = std::cos(geo[i][0] + geo[j][0]);
      const double arg = std::clamp(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0);
      return std::floor(rrr * std::acos(arg) + 1.0);
    };
    std::vector<double> m(n * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) m[i * n + j] = m[j * n + i] = dist(i, j);
    }
    try {
      return DistanceMatrix(n, std::move(m), 0.0);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }

  TsplibInstance finish() {
    line_no_ = 0;
    if (!have_dimension_) fail("DIMENSION is missing");
    if (inst_.edge_weight_type.empty()) fail("EDGE_WEIGHT_TYPE is missing");
    if (inst_.edge_weight_type == "EXPLICIT") {
      if (inst_.edge_weight_format.empty() || inst_.edge_weight_format == "FUNCTION") {
        fail("EXPLICIT weights need an EDGE_WEIGHT_FORMAT matrix layout");
      }
      inst_.distances = explicitMatrix();
      inst_.coords.clear();  // display coordinates, if any, are not part of the distances
    } else {
      if (weights_started_) fail("EDGE_WEIGHT_SECTION given but EDGE_WEIGHT_TYPE is " + inst_.edge_weight_type);
      inst_.distances = coordinateMatrix();
    }
    return std::move(inst_);
  }

  const std::string& text_;
  std::string source_;
  std::size_t line_no_ = 0;
  std::string key_;
  TsplibInstance inst_;
  bool have_dimension_ = false;
  std::vector<char> coord_seen_;
  std::size_t coords_read_ = 0;
  bool weights_started_ = false;
  long long expected_weights_ = 0;
  std::vector<double> weights_;
};

}  // namespace

long long tsplibNint(double x) { return static_cast<long long>(x + 0.5); }

TsplibInstance parseTsplib(const std::string& text, const std::string& source) { return Parser(text, source).parse(); }

TsplibInstance readTsplib(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TsplibError(path + ": cannot open file");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw TsplibError(path + ": read error");
  return parseTsplib(buf.str(), path);
}

}  // namespace swap::tsp
