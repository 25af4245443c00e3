#include "sim/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace swap::sim {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) { throw MeshFileError(name + ": " + what); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Adds polygon `poly` as a triangle fan after range-checking its indices.
void addPolygon(IndexedMesh& mesh, const std::vector<int64_t>& poly, const std::string& name, const std::string& where) {
  if (poly.size() < 3) fail(name, where + ": face has fewer than 3 vertices");
  for (int64_t i : poly)
    if (i < 0 || i >= static_cast<int64_t>(mesh.vertices.size()))
      fail(name, where + ": vertex index " + std::to_string(i) + " out of range (" +
                     std::to_string(mesh.vertices.size()) + " vertices)");
  for (size_t k = 1; k + 1 < poly.size(); ++k)
    mesh.triangles.push_back({static_cast<uint32_t>(poly[0]), static_cast<uint32_t>(poly[k]),
                              static_cast<uint32_t>(poly[k + 1])});
}

void checkVertex(const Eigen::Vector3d& v, const std::string& name, const std::string& where) {
  if (!v.allFinite()) fail(name, where + ": vertex coordinate is not finite");
}

// Splits into whitespace tokens, dropping '#' comments (OFF and OBJ).
std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line.substr(0, line.find('#')));
  std::string t;
  while (in >> t) out.push_back(t);
  return out;
}

double toDouble(const std::string& s, const std::string& name, const std::string& where) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    fail(name, where + ": '" + s + "' is not a number");
  }
}

int64_t toInt(const std::string& s, const std::string& name, const std::string& where) {
  try {
    size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    fail(name, where + ": '" + s + "' is not an integer");
  }
}

// ---------------------------------------------------------------- PLY
enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

PlyType plyType(const std::string& t, const std::string& name) {
  if (t == "char" || t == "int8") return PlyType::Int8;
  if (t == "uchar" || t == "uint8") return PlyType::UInt8;
  if (t == "short" || t == "int16") return PlyType::Int16;
  if (t == "ushort" || t == "uint16") return PlyType::UInt16;
  if (t == "int" || t == "int32") return PlyType::Int32;
  if (t == "uint" || t == "uint32") return PlyType::UInt32;
  if (t == "float" || t == "float32") return PlyType::Float32;
  if (t == "double" || t == "float64") return PlyType::Float64;
  fail(name, "unknown PLY property type '" + t + "'");
}

size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
  PlyType value_type = PlyType::Float32;
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads PLY values either from ascii tokens or from binary bytes with the file's endianness.
class PlyReader {
 public:
  PlyReader(const std::string& data, size_t pos, int format, const std::string& name)
      : data_(data), pos_(pos), format_(format), name_(name), ascii_(format == 0 ? data.substr(pos) : std::string()) {}

  double read(PlyType t, const std::string& where) {
    if (format_ == 0) {
      std::string tok;
      if (!(ascii_ >> tok)) fail(name_, where + ": unexpected end of file");
      return toDouble(tok, name_, where);
    }
    const size_t n = plySize(t);
    if (pos_ + n > data_.size()) fail(name_, where + ": unexpected end of file");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool file_big_endian = format_ == 2;
    if (file_big_endian) std::reverse(b, b + n);  // this code assumes a little-endian host (x86/arm)
    switch (t) {
      case PlyType::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::UInt8: { uint8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::Float32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0.0;
  }

 private:
  const std::string& data_;
  size_t pos_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
  const std::string& name_;
  std::istringstream ascii_;
};

}  // namespace

IndexedMesh parseOff(const std::string& contents, const std::string& name) {
  // Line based: vertex and face lines may carry trailing colour values, which are ignored.
  std::istringstream in(contents);
  std::vector<std::pair<size_t, std::vector<std::string>>> lines;
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    auto t = tokens(line);
    if (!t.empty()) lines.emplace_back(line_no, std::move(t));
  }
  if (lines.empty() || lines[0].second[0] != "OFF") fail(name, "not an OFF file (expected 'OFF' header)");
  // Counts follow the header on the same line or on the next one.
  std::vector<std::string> counts(lines[0].second.begin() + 1, lines[0].second.end());
  size_t li = 1;
  if (counts.empty()) {
    if (lines.size() < 2) fail(name, "missing vertex/face counts");
    counts = lines[li++].second;
  }
  if (counts.size() < 2) fail(name, "counts line needs vertex and face counts");
  const int64_t nv = toInt(counts[0], name, "counts");
  const int64_t nf = toInt(counts[1], name, "counts");
  if (nv < 0 || nf < 0) fail(name, "negative element count");
  if (lines.size() < li + static_cast<size_t>(nv) + static_cast<size_t>(nf))
    fail(name, "file ends before " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces");
  IndexedMesh mesh;
  mesh.vertices.reserve(static_cast<size_t>(nv));
  for (int64_t v = 0; v < nv; ++v, ++li) {
    const auto& [no, t] = lines[li];
    const std::string where = "line " + std::to_string(no);
    if (t.size() < 3) fail(name, where + ": vertex needs 3 coordinates");
    Eigen::Vector3d p(toDouble(t[0], name, where), toDouble(t[1], name, where), toDouble(t[2], name, where));
    checkVertex(p, name, where);
    mesh.vertices.push_back(p);
  }
  for (int64_t f = 0; f < nf; ++f, ++li) {
    const auto& [no, t] = lines[li];
    const std::string where = "line " + std::to_string(no);
    const int64_t n = toInt(t[0], name, where);
    if (n < 3 || static_cast<size_t>(n) + 1 > t.size())
      fail(name, where + ": face vertex count " + std::to_string(n) + " does not match the line");
    std::vector<int64_t> poly;
    for (int64_t k = 1; k <= n; ++k) poly.push_back(toInt(t[static_cast<size_t>(k)], name, where));
    addPolygon(mesh, poly, name, where);
  }
  if (mesh.triangles.empty()) fail(name, "no faces");
  return mesh;
}

IndexedMesh parseObj(const std::string& contents, const std::string& name) {
  IndexedMesh mesh;
  std::istringstream in(contents);
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto t = tokens(line);
    if (t.empty()) continue;
    const std::string where = "line " + std::to_string(line_no);
    if (t[0] == "v") {
      if (t.size() < 4) fail(name, where + ": vertex needs 3 coordinates");
      Eigen::Vector3d p(toDouble(t[1], name, where), toDouble(t[2], name, where), toDouble(t[3], name, where));
      checkVertex(p, name, where);
      mesh.vertices.push_back(p);
    } else if (t[0] == "f") {
      std::vector<int64_t> poly;
      for (size_t k = 1; k < t.size(); ++k) {
        // "a", "a/b", "a//c", "a/b/c": the vertex index is before the first slash; 1-based or negative.
        const int64_t idx = toInt(t[k].substr(0, t[k].find('/')), name, where);
        if (idx == 0) fail(name, where + ": vertex index 0 (OBJ indices start at 1)");
        poly.push_back(idx > 0 ? idx - 1 : static_cast<int64_t>(mesh.vertices.size()) + idx);
      }
      addPolygon(mesh, poly, name, where);
    }
    // vt, vn, o, g, s, usemtl, mtllib, l, p: not geometry we need.
  }
  if (mesh.triangles.empty()) fail(name, "no faces");
  return mesh;
}

namespace {
// A list's length as read (any PLY number type): a whole number up to a million, or an error
// (a huge or negative double must not reach an integer cast).
int64_t listLength(double n, const std::string& name, const std::string& where) {
  if (!(n >= 0 && n <= 1000000) || n != std::floor(n)) fail(name, where + ": invalid list length");
  return static_cast<int64_t>(n);
}
}  // namespace

IndexedMesh parsePly(const std::string& contents, const std::string& name) {
  if (contents.compare(0, 3, "ply") != 0) fail(name, "not a PLY file (missing 'ply' magic)");
  size_t pos = 0;
  int format = -1;
  std::vector<PlyElement> elements;
  size_t line_no = 0;
  for (;;) {
    const size_t eol = contents.find('\n', pos);
    if (eol == std::string::npos) fail(name, "header not terminated by 'end_header'");
    std::string line = contents.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = eol + 1;
    ++line_no;
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    const std::string where = "header line " + std::to_string(line_no);
    if (kw == "end_header") break;
    if (kw == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii") format = 0;
      else if (f == "binary_little_endian") format = 1;
      else if (f == "binary_big_endian") format = 2;
      else fail(name, where + ": unknown format '" + f + "'");
    } else if (kw == "element") {
      PlyElement e;
      long long count = -1;
      ls >> e.name >> count;
      if (count < 0) fail(name, where + ": bad element count");
      e.count = static_cast<size_t>(count);
      elements.push_back(e);
    } else if (kw == "property") {
      if (elements.empty()) fail(name, where + ": property before any element");
      PlyProperty p;
      std::string type;
      ls >> type;
      if (type == "list") {
        std::string ct, vt;
        ls >> ct >> vt >> p.name;
        p.is_list = true;
        p.count_type = plyType(ct, name);
        p.value_type = plyType(vt, name);
      } else {
        p.value_type = plyType(type, name);
        ls >> p.name;
      }
      elements.back().properties.push_back(p);
    }
    // "ply", "comment", "obj_info": nothing to do.
  }
  if (format < 0) fail(name, "header has no 'format' line");

  // A row with properties takes at least one byte: a count beyond the data is a lie. Rows without
  // properties are nothing to read, however many are declared (found by tests/fuzz: 8.9e18 of
  // them kept the parser busy forever).
  const size_t data_bytes = contents.size() - std::min(pos, contents.size());
  for (const auto& e : elements)
    if (!e.properties.empty() && e.count > data_bytes)
      fail(name, "element '" + e.name + "' declares " + std::to_string(e.count) + " rows, more than its " +
                     std::to_string(data_bytes) + " bytes of data hold");
  PlyReader reader(contents, pos, format, name);
  IndexedMesh mesh;
  bool have_vertices = false;
  for (const auto& e : elements) {
    if (e.properties.empty()) continue;
    if (e.name == "vertex") {
      int ix = -1, iy = -1, iz = -1;
      for (size_t k = 0; k < e.properties.size(); ++k) {
        if (e.properties[k].name == "x") ix = static_cast<int>(k);
        if (e.properties[k].name == "y") iy = static_cast<int>(k);
        if (e.properties[k].name == "z") iz = static_cast<int>(k);
      }
      if (ix < 0 || iy < 0 || iz < 0) fail(name, "vertex element lacks x, y or z");
      mesh.vertices.reserve(std::min(e.count, contents.size()));  // a lying header cannot make us allocate
      for (size_t v = 0; v < e.count; ++v) {
        const std::string where = "vertex " + std::to_string(v);
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        for (size_t k = 0; k < e.properties.size(); ++k) {
          const auto& prop = e.properties[k];
          if (prop.is_list) {
            const auto n = listLength(reader.read(prop.count_type, where), name, where);
            for (int64_t j = 0; j < n; ++j) reader.read(prop.value_type, where);
            continue;
          }
          const double val = reader.read(prop.value_type, where);
          if (static_cast<int>(k) == ix) p.x() = val;
          if (static_cast<int>(k) == iy) p.y() = val;
          if (static_cast<int>(k) == iz) p.z() = val;
        }
        checkVertex(p, name, where);
        mesh.vertices.push_back(p);
      }
      have_vertices = true;
    } else if (e.name == "face") {
      if (!have_vertices) fail(name, "face element before vertex element");
      for (size_t f = 0; f < e.count; ++f) {
        const std::string where = "face " + std::to_string(f);
        for (const auto& prop : e.properties) {
          if (!prop.is_list) {
            reader.read(prop.value_type, where);
            continue;
          }
          const auto n = listLength(reader.read(prop.count_type, where), name, where);
          std::vector<int64_t> poly;
          for (int64_t j = 0; j < n; ++j) poly.push_back(static_cast<int64_t>(reader.read(prop.value_type, where)));
          if (prop.name == "vertex_indices" || prop.name == "vertex_index") addPolygon(mesh, poly, name, where);
        }
      }
    } else {
      // Skip other elements (edges, materials) value by value.
      for (size_t i = 0; i < e.count; ++i)
        for (const auto& prop : e.properties) {
          const std::string where = e.name + " " + std::to_string(i);
          if (prop.is_list) {
            const auto n = listLength(reader.read(prop.count_type, where), name, where);
            for (int64_t j = 0; j < n; ++j) reader.read(prop.value_type, where);
          } else {
            reader.read(prop.value_type, where);
          }
        }
    }
  }
  if (mesh.triangles.empty()) fail(name, "no faces");
  return mesh;
}

IndexedMesh loadMeshFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open mesh file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string contents = buf.str();
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
  if (ext == "off") return parseOff(contents, path);
  if (ext == "ply") return parsePly(contents, path);
  if (ext == "obj") return parseObj(contents, path);
  fail(path, "unsupported mesh extension '." + ext + "' (use .off, .ply or .obj)");
}

}  // namespace swap::sim
