#include "io/mesh_file.hpp"

#include "io/ply.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace swap::io {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) { throw MeshFileError(name + ": " + what); }

// Adds polygon `poly` as a triangle fan after range-checking its indices.
void addPolygon(TriangleMesh& mesh, const std::vector<int64_t>& poly, const std::string& name, const std::string& where) {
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

double parseNumber(const std::string& s, const std::string& name, const std::string& where) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    fail(name, where + ": '" + s + "' is not a number");
  }
}

int64_t parseInteger(const std::string& s, const std::string& name, const std::string& where) {
  try {
    size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    fail(name, where + ": '" + s + "' is not an integer");
  }
}

}  // namespace

TriangleMesh parseOff(const std::string& contents, const std::string& name) {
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
  const int64_t nv = parseInteger(counts[0], name, "counts");
  const int64_t nf = parseInteger(counts[1], name, "counts");
  if (nv < 0 || nf < 0) fail(name, "negative element count");
  if (lines.size() < li + static_cast<size_t>(nv) + static_cast<size_t>(nf))
    fail(name, "file ends before " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces");
  TriangleMesh mesh;
  mesh.vertices.reserve(static_cast<size_t>(nv));
  for (int64_t v = 0; v < nv; ++v, ++li) {
    const auto& [no, t] = lines[li];
    const std::string where = "line " + std::to_string(no);
    if (t.size() < 3) fail(name, where + ": vertex needs 3 coordinates");
    Eigen::Vector3d p(parseNumber(t[0], name, where), parseNumber(t[1], name, where), parseNumber(t[2], name, where));
    checkVertex(p, name, where);
    mesh.vertices.push_back(p);
  }
  for (int64_t f = 0; f < nf; ++f, ++li) {
    const auto& [no, t] = lines[li];
    const std::string where = "line " + std::to_string(no);
    const int64_t n = parseInteger(t[0], name, where);
    if (n < 3 || static_cast<size_t>(n) + 1 > t.size())
      fail(name, where + ": face vertex count " + std::to_string(n) + " does not match the line");
    std::vector<int64_t> poly;
    for (int64_t k = 1; k <= n; ++k) poly.push_back(parseInteger(t[static_cast<size_t>(k)], name, where));
    addPolygon(mesh, poly, name, where);
  }
  if (mesh.triangles.empty()) fail(name, "no faces");
  return mesh;
}

TriangleMesh parseObj(const std::string& contents, const std::string& name) {
  TriangleMesh mesh;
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
      Eigen::Vector3d p(parseNumber(t[1], name, where), parseNumber(t[2], name, where), parseNumber(t[3], name, where));
      checkVertex(p, name, where);
      mesh.vertices.push_back(p);
    } else if (t[0] == "f") {
      std::vector<int64_t> poly;
      for (size_t k = 1; k < t.size(); ++k) {
        // "a", "a/b", "a//c", "a/b/c": the vertex index is before the first slash; 1-based or negative.
        const int64_t idx = parseInteger(t[k].substr(0, t[k].find('/')), name, where);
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

TriangleMesh parsePlyMesh(const std::string& contents, const std::string& name) {
  PlyData data;
  try {
    data = parsePly(contents, name);
  } catch (const FormatError& e) {
    throw MeshFileError(e.what());
  }
  const PlyElement* vertex = data.element("vertex");
  const PlyElement* face = data.element("face");
  if (vertex == nullptr || face == nullptr) fail(name, "no vertex or no face element");
  const auto* x = vertex->scalar("x");
  const auto* y = vertex->scalar("y");
  const auto* z = vertex->scalar("z");
  if (x == nullptr || y == nullptr || z == nullptr) fail(name, "vertex element lacks x, y or z");
  const auto* indices = face->list("vertex_indices");
  if (indices == nullptr) indices = face->list("vertex_index");
  if (indices == nullptr) fail(name, "face element lacks vertex_indices");
  TriangleMesh mesh;
  mesh.vertices.reserve(vertex->count);
  for (std::size_t i = 0; i < vertex->count; ++i) {
    const Eigen::Vector3d p((*x)[i], (*y)[i], (*z)[i]);
    checkVertex(p, name, "vertex " + std::to_string(i));
    mesh.vertices.push_back(p);
  }
  for (std::size_t f = 0; f < indices->size(); ++f) addPolygon(mesh, (*indices)[f], name, "face " + std::to_string(f));
  if (mesh.triangles.empty()) fail(name, "no faces");
  return mesh;
}

TriangleMesh readMeshFile(const std::string& path) {
  std::string contents;
  try {
    contents = readFile(path, "mesh");
  } catch (const FormatError& e) {
    throw MeshFileError(e.what());
  }
  const std::string ext = lowerExtension(path);
  if (ext == "off") return parseOff(contents, path);
  if (ext == "ply") return parsePlyMesh(contents, path);
  if (ext == "obj") return parseObj(contents, path);
  fail(path, "unsupported mesh extension '." + ext + "' (use .off, .ply or .obj)");
}

}  // namespace swap::io
