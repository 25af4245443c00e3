#include "meshing/ply_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace swap::meshing {
namespace {

enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

ScalarType parseType(const std::string& name, const std::string& path) {
  if (name == "char" || name == "int8") return ScalarType::kInt8;
  if (name == "uchar" || name == "uint8") return ScalarType::kUint8;
  if (name == "short" || name == "int16") return ScalarType::kInt16;
  if (name == "ushort" || name == "uint16") return ScalarType::kUint16;
  if (name == "int" || name == "int32") return ScalarType::kInt32;
  if (name == "uint" || name == "uint32") return ScalarType::kUint32;
  if (name == "float" || name == "float32") return ScalarType::kFloat32;
  if (name == "double" || name == "float64") return ScalarType::kFloat64;
  throw std::runtime_error("PLY '" + path + "': unknown property type '" + name + "'");
}

std::size_t typeSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kFloat64: return 8;
  }
  return 1;
}

struct PropertySpec {
  std::string name;
  ScalarType type = ScalarType::kFloat32;
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;
  std::size_t column = 0;  // index into scalars or lists of the element
};

struct ElementSpec {
  std::vector<PropertySpec> properties;
};

enum class Encoding { kAscii, kLittle, kBig };

class BinaryCursor {
 public:
  BinaryCursor(const std::string& data, std::size_t pos, bool swap, const std::string& path)
      : data_(data), pos_(pos), swap_(swap), path_(path) {}

  double read(ScalarType type) {
    const std::size_t size = typeSize(type);
    if (pos_ + size > data_.size()) throw std::runtime_error("PLY '" + path_ + "': truncated binary data");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(bytes, bytes + size);
    switch (type) {
      case ScalarType::kInt8: return static_cast<std::int8_t>(bytes[0]);
      case ScalarType::kUint8: return bytes[0];
      case ScalarType::kInt16: return load<std::int16_t>(bytes);
      case ScalarType::kUint16: return load<std::uint16_t>(bytes);
      case ScalarType::kInt32: return load<std::int32_t>(bytes);
      case ScalarType::kUint32: return load<std::uint32_t>(bytes);
      case ScalarType::kFloat32: return load<float>(bytes);
      case ScalarType::kFloat64: return load<double>(bytes);
    }
    return 0.0;
  }
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  template <typename T>
  static double load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }
  const std::string& data_;
  std::size_t pos_;
  bool swap_;
  const std::string& path_;
};

bool hostIsLittleEndian() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

std::int64_t toListItem(double value, const std::string& path) {
  if (!std::isfinite(value) || std::abs(value) > 9.0e15) {
    throw std::runtime_error("PLY '" + path + "': bad list value");
  }
  return static_cast<std::int64_t>(value);
}

}  // namespace

const std::vector<double>* PlyElement::scalar(const std::string& property) const {
  for (std::size_t i = 0; i < scalar_names.size(); ++i) {
    if (scalar_names[i] == property) return &scalars[i];
  }
  return nullptr;
}

const std::vector<std::vector<std::int64_t>>* PlyElement::list(const std::string& property) const {
  for (std::size_t i = 0; i < list_names.size(); ++i) {
    if (list_names[i] == property) return &lists[i];
  }
  return nullptr;
}

const PlyElement* PlyData::element(const std::string& name) const {
  for (const PlyElement& e : elements) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

PlyData readPly(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("cannot open PLY file '" + path + "'");
  const std::string data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());

  // Header: text lines up to "end_header".
  std::size_t pos = 0;
  auto nextLine = [&]() -> std::string {
    if (pos >= data.size()) throw std::runtime_error("PLY '" + path + "': header has no end_header");
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    std::string line = data.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  };
  if (nextLine() != "ply") throw std::runtime_error("'" + path + "' is not a PLY file (no 'ply' magic)");
  Encoding encoding = Encoding::kAscii;
  bool have_format = false;
  PlyData result;
  std::vector<ElementSpec> specs;
  while (true) {
    const std::string line = nextLine();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") break;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") {
        encoding = Encoding::kAscii;
      } else if (format == "binary_little_endian") {
        encoding = Encoding::kLittle;
      } else if (format == "binary_big_endian") {
        encoding = Encoding::kBig;
      } else {
        throw std::runtime_error("PLY '" + path + "': unknown format '" + format + "'");
      }
      have_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      long long count = -1;
      words >> element.name >> count;
      if (element.name.empty() || count < 0) throw std::runtime_error("PLY '" + path + "': bad element line '" + line + "'");
      element.count = static_cast<std::size_t>(count);
      result.elements.push_back(std::move(element));
      specs.emplace_back();
    } else if (keyword == "property") {
      if (result.elements.empty()) throw std::runtime_error("PLY '" + path + "': property before element");
      PropertySpec spec;
      std::string type;
      words >> type;
      PlyElement& element = result.elements.back();
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> spec.name;
        spec.is_list = true;
        spec.count_type = parseType(count_type, path);
        spec.type = parseType(item_type, path);
        spec.column = element.list_names.size();
        element.list_names.push_back(spec.name);
        element.lists.emplace_back();
      } else {
        spec.type = parseType(type, path);
        words >> spec.name;
        spec.column = element.scalar_names.size();
        element.scalar_names.push_back(spec.name);
        element.scalars.emplace_back();
      }
      if (spec.name.empty()) throw std::runtime_error("PLY '" + path + "': property without name");
      specs.back().properties.push_back(spec);
    } else {
      throw std::runtime_error("PLY '" + path + "': unexpected header line '" + line + "'");
    }
  }
  if (!have_format) throw std::runtime_error("PLY '" + path + "': missing format line");

  if (encoding == Encoding::kAscii) {
    std::istringstream body(data.substr(std::min(pos, data.size())));
    auto readValue = [&]() -> double {
      std::string token;
      if (!(body >> token)) throw std::runtime_error("PLY '" + path + "': truncated ascii data");
      try {
        return std::stod(token);
      } catch (const std::exception&) {
        // stod rejects "nan"/"inf" spellings on some inputs; treat anything unparsable as NaN so
        // callers count it as a non-finite point rather than aborting the whole file.
        return std::numeric_limits<double>::quiet_NaN();
      }
    };
    const std::size_t body_bytes = data.size() - std::min(pos, data.size());
    for (std::size_t e = 0; e < result.elements.size(); ++e) {
      PlyElement& element = result.elements[e];
      // An element without properties holds no data, however many rows it declares (a count of
      // 10^18 must not become a loop); otherwise every value takes at least 2 bytes ("0 ").
      if (specs[e].properties.empty()) continue;
      if (element.count > (body_bytes + 1) / (2 * specs[e].properties.size()))
        throw std::runtime_error("PLY '" + path + "': element '" + element.name + "' count exceeds the file size");
      for (std::size_t row = 0; row < element.count; ++row) {
        for (const PropertySpec& spec : specs[e].properties) {
          if (spec.is_list) {
            const double n = readValue();
            if (!(n >= 0.0 && n < 1e6)) throw std::runtime_error("PLY '" + path + "': bad list length");
            std::vector<std::int64_t> items(static_cast<std::size_t>(n));
            for (auto& item : items) item = toListItem(readValue(), path);
            element.lists[spec.column].push_back(std::move(items));
          } else {
            element.scalars[spec.column].push_back(readValue());
          }
        }
      }
    }
  } else {
    const bool swap = (encoding == Encoding::kLittle) != hostIsLittleEndian();
    BinaryCursor cursor(data, std::min(pos, data.size()), swap, path);
    for (std::size_t e = 0; e < result.elements.size(); ++e) {
      PlyElement& element = result.elements[e];
      std::size_t min_row_bytes = 0;
      for (const PropertySpec& spec : specs[e].properties) {
        min_row_bytes += spec.is_list ? typeSize(spec.count_type) : typeSize(spec.type);
      }
      if (min_row_bytes == 0) continue;  // no properties: no data, whatever the count says
      // Reject absurd counts before allocating for them.
      if (element.count > cursor.remaining() / min_row_bytes) {
        throw std::runtime_error("PLY '" + path + "': element '" + element.name + "' count exceeds the file size");
      }
      for (auto& column : element.scalars) column.reserve(element.count);
      for (std::size_t row = 0; row < element.count; ++row) {
        for (const PropertySpec& spec : specs[e].properties) {
          if (spec.is_list) {
            const double n = cursor.read(spec.count_type);
            if (!(n >= 0.0) || static_cast<std::size_t>(n) * typeSize(spec.type) > cursor.remaining()) {
              throw std::runtime_error("PLY '" + path + "': truncated list data");
            }
            std::vector<std::int64_t> items(static_cast<std::size_t>(n));
            for (auto& item : items) item = toListItem(cursor.read(spec.type), path);
            element.lists[spec.column].push_back(std::move(items));
          } else {
            element.scalars[spec.column].push_back(cursor.read(spec.type));
          }
        }
      }
    }
  }
  return result;
}

Rgb distanceColour(float distance_m, float max_distance_m) {
  if (!std::isfinite(distance_m) || !(max_distance_m > 0.0f)) return kUninspectedColour;
  const float t = std::clamp(distance_m / max_distance_m, 0.0f, 1.0f);
  auto channel = [](float x) {
    return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(1.5f - std::abs(x), 0.0f, 1.0f)));
  };
  return Rgb{channel(4.0f * t - 3.0f), channel(4.0f * t - 2.0f), channel(4.0f * t - 1.0f)};
}

void writeMeshPly(const std::string& path, const Mesh& mesh, const FaceCoverage* coverage, float colour_max_distance_m,
                  PlyEncoding encoding) {
  if (coverage != nullptr && coverage->size() != mesh.faces.size()) {
    throw std::invalid_argument("writeMeshPly: coverage size does not match the faces");
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write PLY file '" + path + "'");
  const bool binary = encoding == PlyEncoding::kBinaryLittleEndian;
  out.precision(std::numeric_limits<float>::max_digits10);  // ascii round trip is exact
  if (binary && !hostIsLittleEndian()) throw std::runtime_error("writeMeshPly: binary output needs a little-endian host");
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "comment swap_meshing semantic mesh; face colour = best camera viewing distance (grey: not inspected)\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.faces.size() << "\n"
      << "property list uchar int vertex_indices\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "property uchar inspected\nproperty float best_distance\n"
      << "end_header\n";
  auto put = [&out](const auto& value) { out.write(reinterpret_cast<const char*>(&value), sizeof(value)); };
  for (const Eigen::Vector3f& v : mesh.vertices) {
    if (binary) {
      put(v.x());
      put(v.y());
      put(v.z());
    } else {
      out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    }
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const bool inspected = coverage != nullptr && coverage->inspected[f] != 0;
    const float distance = inspected ? coverage->best_distance_m[f] : -1.0f;
    const Rgb colour = inspected ? distanceColour(distance, colour_max_distance_m) : kUninspectedColour;
    if (binary) {
      put(std::uint8_t{3});
      for (std::uint32_t v : mesh.faces[f]) put(static_cast<std::int32_t>(v));
      put(colour.r);
      put(colour.g);
      put(colour.b);
      put(static_cast<std::uint8_t>(inspected ? 1 : 0));
      put(distance);
    } else {
      out << "3 " << mesh.faces[f][0] << ' ' << mesh.faces[f][1] << ' ' << mesh.faces[f][2] << ' '
          << int{colour.r} << ' ' << int{colour.g} << ' ' << int{colour.b} << ' ' << (inspected ? 1 : 0) << ' '
          << distance << '\n';
    }
  }
  if (!out) throw std::runtime_error("error while writing PLY file '" + path + "'");
}

void writeCloudPly(const std::string& path, const OrientedCloud& cloud) {
  const bool with_dirs = !cloud.view_dirs.empty();
  if (with_dirs && cloud.view_dirs.size() != cloud.points.size()) {
    throw std::invalid_argument("writeCloudPly: view_dirs must be empty or match points");
  }
  if (!hostIsLittleEndian()) throw std::runtime_error("writeCloudPly: needs a little-endian host");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write PLY file '" + path + "'");
  out << "ply\nformat binary_little_endian 1.0\ncomment swap_meshing semantic cloud; n = unit direction toward the sensor\n"
      << "element vertex " << cloud.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_dirs) out << "property float nx\nproperty float ny\nproperty float nz\n";
  out << "end_header\n";
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out.write(reinterpret_cast<const char*>(cloud.points[i].data()), 3 * sizeof(float));
    if (with_dirs) out.write(reinterpret_cast<const char*>(cloud.view_dirs[i].data()), 3 * sizeof(float));
  }
  if (!out) throw std::runtime_error("error while writing PLY file '" + path + "'");
}

OrientedCloud readCloudPly(const std::string& path) {
  const PlyData data = readPly(path);
  const PlyElement* vertex = data.element("vertex");
  if (vertex == nullptr) throw std::runtime_error("PLY '" + path + "' has no vertex element");
  const auto* x = vertex->scalar("x");
  const auto* y = vertex->scalar("y");
  const auto* z = vertex->scalar("z");
  if (x == nullptr || y == nullptr || z == nullptr) throw std::runtime_error("PLY '" + path + "': vertex lacks x y z");
  const auto* nx = vertex->scalar("nx");
  const auto* ny = vertex->scalar("ny");
  const auto* nz = vertex->scalar("nz");
  const bool with_dirs = nx != nullptr && ny != nullptr && nz != nullptr;
  OrientedCloud cloud;
  for (std::size_t i = 0; i < vertex->count; ++i) {
    cloud.points.emplace_back(static_cast<float>((*x)[i]), static_cast<float>((*y)[i]), static_cast<float>((*z)[i]));
    if (with_dirs) {
      cloud.view_dirs.emplace_back(static_cast<float>((*nx)[i]), static_cast<float>((*ny)[i]), static_cast<float>((*nz)[i]));
    }
  }
  return cloud;
}

PlyMesh readMeshPly(const std::string& path) {
  const PlyData data = readPly(path);
  const PlyElement* vertex = data.element("vertex");
  const PlyElement* face = data.element("face");
  if (vertex == nullptr || face == nullptr) throw std::runtime_error("PLY '" + path + "' has no vertex or face element");
  const auto* x = vertex->scalar("x");
  const auto* y = vertex->scalar("y");
  const auto* z = vertex->scalar("z");
  if (x == nullptr || y == nullptr || z == nullptr) throw std::runtime_error("PLY '" + path + "': vertex lacks x y z");
  const auto* indices = face->list("vertex_indices");
  if (indices == nullptr) indices = face->list("vertex_index");
  if (indices == nullptr) throw std::runtime_error("PLY '" + path + "': face lacks vertex_indices");

  PlyMesh result;
  for (std::size_t i = 0; i < vertex->count; ++i) {
    result.mesh.vertices.emplace_back(static_cast<float>((*x)[i]), static_cast<float>((*y)[i]), static_cast<float>((*z)[i]));
  }
  for (const auto& polygon : *indices) {
    for (std::int64_t v : polygon) {
      if (v < 0 || static_cast<std::size_t>(v) >= vertex->count) {
        throw std::runtime_error("PLY '" + path + "': face index out of range");
      }
    }
    // Fan-triangulate polygons so quads from other tools read too.
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      result.mesh.faces.push_back({static_cast<std::uint32_t>(polygon[0]), static_cast<std::uint32_t>(polygon[k]),
                                   static_cast<std::uint32_t>(polygon[k + 1])});
    }
  }
  computeFaceNormals(result.mesh);
  const auto* red = face->scalar("red");
  const auto* green = face->scalar("green");
  const auto* blue = face->scalar("blue");
  const bool triangles_only = result.mesh.faces.size() == face->count;
  if (red != nullptr && green != nullptr && blue != nullptr && triangles_only) {
    for (std::size_t f = 0; f < face->count; ++f) {
      result.face_colours.push_back({static_cast<std::uint8_t>((*red)[f]), static_cast<std::uint8_t>((*green)[f]),
                                     static_cast<std::uint8_t>((*blue)[f])});
    }
  }
  const auto* inspected = face->scalar("inspected");
  const auto* distance = face->scalar("best_distance");
  if (inspected != nullptr && distance != nullptr && triangles_only) {
    result.coverage.reset(face->count);
    for (std::size_t f = 0; f < face->count; ++f) {
      if ((*inspected)[f] != 0.0) {
        result.coverage.inspected[f] = 1;
        result.coverage.best_distance_m[f] = static_cast<float>((*distance)[f]);
      }
    }
  }
  return result;
}

}  // namespace swap::meshing
